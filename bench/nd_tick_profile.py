"""Where a tick of the dimension-generic loop goes: the cost of each of its pieces.

    python bench/nd_tick_profile.py [--scenario puma560-fig4] [--calls N] [--json]

Each piece of the tick of :func:`bilateral.loop.nd.run.run_nd_loop` is called ``N`` times from
a compiled loop on the scenario's arms after one real tick (so the measurement, the
controllers' state and the buffers hold the numbers of a running loop), with the kernels the
scenario's compiled loop was built with. Pieces: the measurement of each arm (kinematics,
``Jdot qd``, LU of ``J``), the exchange (channel and both controllers, regressors included),
one evaluation of the plant's derivative (both arms: kinematics and forward dynamics), the
integration of a tick (``substeps`` RK4 steps), the trace row, and the chain kernels the
pieces are made of. The whole tick is the median of ``simulate`` calls over the scenario's
first ``--ticks`` ticks (the loop's own time, ``Trace.wall_time_s``: the set-up of a run, its
base parameters found by QR among it, left out). The pieces: CPU time per call [us], median of
``--repeat`` batches, one run. The calling loops are compiled as the tick's kernels are
(``KERNEL_OPTIONS``, without numba's reference counting), so that a piece's figure is not
inflated by the counting of the arrays a loop with the runtime would take out of the arms.
The plant's derivative and the integration are called with the slim views of the arms and
buffers that the loop passes them (:mod:`bilateral.loop.nd.plant_view`). The tick's chain
kernels are inlined into their callers (``inline="always"``); two rows call a copy of the task
kinematics compiled as a function of its own, with a whole ``NdArm`` and with its view, to
show what a call costs on top of the work.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bilateral import load_scenario, simulate  # noqa: E402
from bilateral.controllers.nd.arm import kinematics_into, measure_into  # noqa: E402
from bilateral.loop.nd import loop_args, loop_of, pack_nd  # noqa: E402
from bilateral._specialise import respecialise  # noqa: E402
from bilateral.loop.nd.plant_view import (  # noqa: E402
    PlantArm, PlantWork, plant_view, stage_view,
)
from bilateral.robots.chain.aba import aba_forward_dynamics_into  # noqa: E402
from bilateral.robots.chain.base_dynamics import (  # noqa: E402
    base_regressor_t_into, base_torque_into,
)
from bilateral.robots.chain.jit import kernel  # noqa: E402
from bilateral.robots.chain.kernels import forward_dynamics_into  # noqa: E402
from bilateral.robots.chain.regressor import base_regressor_into  # noqa: E402


@kernel
def _measure(count, y, n, arm):
    for _ in range(count):
        measure_into(y[0:n], y[n:2 * n], arm)


@kernel
def _kinematics(count, y, n, arm):
    for _ in range(count):
        kinematics_into(y[0:n], y[n:2 * n], arm)


# the same kinematics compiled as a function of its own (not inlined into its caller): the
# cost of a call whose argument is a whole NdArm, or its slim view, on top of the work
_kinematics_kernel = kernel(respecialise(kinematics_into, "kinematics_into_called"))


@kernel
def _kinematics_called(count, y, n, arm, kin):
    for _ in range(count):
        kin(y[0:n], y[n:2 * n], arm)


def _python_view(arm) -> PlantArm:
    """The PlantArm of an NdArm built in Python (what plant_view returns in the loop)."""
    work = PlantWork(*(getattr(arm.work, f) for f in PlantWork._fields))
    return PlantArm(arm.ch, work, *(getattr(arm, f) for f in PlantArm._fields[2:]))


@kernel
def _forward_dynamics(count, y, n, arm):
    for _ in range(count):
        forward_dynamics_into(y[0:n], y[n:2 * n], arm.fq, arm.ch, arm.work, arm.qdd)


@kernel
def _aba(count, y, n, arm):
    for _ in range(count):
        aba_forward_dynamics_into(y[0:n], y[n:2 * n], arm.fq, arm.ch, arm.work, arm.qdd)


@kernel
def _base_torque(count, y, n, theta, arm):
    for _ in range(count):
        base_torque_into(y[0:n], y[n:2 * n], arm.qr, theta, arm.cols, arm.ch_theta,
                         arm.work_nom, arm.tq)


@kernel
def _base_regressor_t(count, arm):
    for _ in range(count):
        base_regressor_t_into(arm.ch_nom, arm.cols, arm.work_nom, arm.qr, arm.gb)


@kernel
def _base_regressor(count, y, n, arm):
    for _ in range(count):
        base_regressor_into(y[0:n], y[n:2 * n], arm.qr, arm.ch_nom, arm.cols, arm.work_nom,
                            arm.Yb)


@kernel
def _exchange(count, exchange, dt, plant, ctrl, chan, w):
    for k in range(count):
        exchange(1, dt, dt, plant, ctrl, chan, w)


@kernel
def _deriv(count, deriv, dt, plant, forces, w):
    slim, sw = (plant_view(plant[0]), plant_view(plant[1])), stage_view(w)  # as the loop
    for _ in range(count):
        deriv(dt, w.y, slim, forces, sw, w.k2)


@kernel
def _integrate(count, integrate, dt, substeps, plant, forces, w):
    slim, sw = (plant_view(plant[0]), plant_view(plant[1])), stage_view(w)  # as the loop
    for _ in range(count):
        for i in range(w.y.shape[0]):
            w.y[i] = w.y_prev[i]
        integrate(dt, dt / substeps, substeps, slim, forces, sw)


@kernel
def _log(count, log_row, flat, dt, plant, mstate, w):
    for _ in range(count):
        log_row(flat, 0, dt, plant, mstate, w)


def _cpu(fn, count: int, repeat: int) -> float:
    """Median CPU time per call [us] over ``repeat`` batches of ``count`` calls."""
    fn(1)
    out = []
    for _ in range(repeat):
        c = time.process_time()
        fn(count)
        out.append((time.process_time() - c) / count * 1e6)
    return statistics.median(out)


def profile(name: str = "puma560-fig4", calls: int = 20000, repeat: int = 5,
            ticks: int = 5000) -> dict:
    """Per-call CPU time [us] of each piece of a tick of scenario ``name``."""
    scenario = load_scenario(name, {"simulation.duration": ticks * 1e-3})
    run = pack_nd(scenario)
    loop = loop_of(run)
    grid, plant, forces, ctrl, chan, work = loop_args(run)
    log = np.empty((run.n_rows, len(run.columns)))
    loop(grid, plant, forces, ctrl, chan, log, (0, 2), work)  # two ticks: every buffer set
    g = loop.py_func.__globals__
    exchange, integrate, log_row = g["exchange"], g["integrate_tick"], g["log_row"]
    deriv = integrate.py_func.__globals__["plant_deriv"]
    arm_m, arm_s = plant
    nm, ns = run.dims.n_m, run.dims.n_s
    ym, ys = work.y[:2 * nm].copy(), work.y[2 * nm:].copy()
    work.y_prev[:] = work.y
    dt, sub = run.dt, run.substeps
    flat = log.reshape(log.size)
    view_m = _python_view(arm_m)
    theta_m = np.ones(arm_m.gb.shape[0])  # base parameters: the cost is that of any values
    res = {
        "measure (master)": _cpu(lambda c: _measure(c, ym, nm, arm_m), calls, repeat),
        "measure (slave)": _cpu(lambda c: _measure(c, ys, ns, arm_s), calls, repeat),
        "exchange (channel, both controllers)": _cpu(
            lambda c: _exchange(c, exchange, dt, plant, ctrl, chan, work), calls, repeat),
        "plant derivative (both arms)": _cpu(
            lambda c: _deriv(c, deriv, dt, plant, forces, work), calls, repeat),
        "integration of a tick": _cpu(
            lambda c: _integrate(c, integrate, dt, sub, plant, forces, work), calls, repeat),
        "trace row": _cpu(lambda c: _log(c, log_row, flat, dt, plant, ctrl[1], work), calls,
                          repeat),
        "kernel: task kinematics (x, J, xd), master": _cpu(
            lambda c: _kinematics(c, ym, nm, arm_m), calls, repeat),
        "kernel: task kinematics called with the whole NdArm (not inlined), master": _cpu(
            lambda c: _kinematics_called(c, ym, nm, arm_m, _kinematics_kernel), calls, repeat),
        "kernel: task kinematics called with its PlantArm view (not inlined), master": _cpu(
            lambda c: _kinematics_called(c, ym, nm, view_m, _kinematics_kernel), calls, repeat),
        "kernel: forward dynamics (CRBA, Cholesky), master": _cpu(
            lambda c: _forward_dynamics(c, ym, nm, arm_m), calls, repeat),
        "kernel: forward dynamics (ABA, the loop's), master": _cpu(
            lambda c: _aba(c, ym, nm, arm_m), calls, repeat),
        "kernel: base regressor Y_b (formed), master": _cpu(
            lambda c: _base_regressor(c, ym, nm, arm_m), calls, repeat),
        "kernel: Y_b theta by one RNEA (the loop's), master": _cpu(
            lambda c: _base_torque(c, ym, nm, theta_m, arm_m), calls, repeat),
        "kernel: Y_b^T z by one outward pass (the loop's), master": _cpu(
            lambda c: _base_regressor_t(c, arm_m), calls, repeat),
    }
    simulate(scenario)
    walls = [simulate(scenario).wall_time_s for _ in range(repeat)]
    res["whole tick (the loop of simulate, wall / ticks)"] = (statistics.median(walls)
                                                              / run.n_steps * 1e6)
    res["ticks/s (the loop of simulate, wall)"] = run.n_steps / statistics.median(walls)
    return res


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="puma560-fig4")
    ap.add_argument("--calls", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--ticks", type=int, default=5000)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    res = profile(a.scenario, a.calls, a.repeat, a.ticks)
    if a.json:
        print(json.dumps(res, indent=1))
    else:
        print(f"| piece of a tick ({a.scenario}) | CPU per call [us] |")
        print("| --- | ---: |")
        for k, v in res.items():
            print(f"| {k} | {v:,.2f} |" if "ticks/s" not in k else f"| {k} | {v:,.0f} |")
    return res


if __name__ == "__main__":
    main()
