"""Serial-arm kernels on the 6-DOF PUMA 560: the compiled kernels against Pinocchio and MuJoCo.

    python bench/chain_kernels.py [--quick] [--markdown]

Per-call cost of the mass matrix, forward dynamics (CRBA and Cholesky, and the
articulated-body algorithm of ``bilateral/robots/chain/aba.py``), inverse dynamics and the
regressor:
``compiled`` calls the kernel from a compiled loop (what a compiled control loop pays),
``from Python`` calls the same kernel from the interpreter (numba's dispatch included),
Pinocchio (``crba``, ``aba``, ``rnea``, ``computeJointTorqueRegressor``) and MuJoCo
(``mj_fwdPosition`` + ``mj_fullM``, ``mj_forward``, ``mj_inverse``) are called from Python, as a
Python control loop would. Each figure is the median of ``REPEATS`` timings of a batch of
calls, all measured in one run, alternating the implementations; states are random and fixed.
The ticks/s figures are for an RK4 control tick (four forward dynamics per arm, one step per
tick): measured with the compiled rollout, and derived for the pair (two arms).
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bilateral.robots.chain import builtin_arm, builtin_path  # noqa: E402
from bilateral.robots.chain import kernels as K  # noqa: E402
from bilateral.robots.chain import regressor as R  # noqa: E402
from bilateral.robots.chain.aba import aba_forward_dynamics_into  # noqa: E402
from bilateral.robots.chain.rollout import rk4_rollout_into  # noqa: E402

REPEATS = 7


@njit
def _loop_mass(count, q, ch, work, M):
    for i in range(count):
        q[0] += 1e-9
        K.mass_matrix_into(q, ch, work, M)


@njit
def _loop_fd(count, q, qd, tau, ch, work, out):
    for i in range(count):
        q[0] += 1e-9
        K.forward_dynamics_into(q, qd, tau, ch, work, out)


@njit
def _loop_aba(count, q, qd, tau, ch, work, out):
    for i in range(count):
        q[0] += 1e-9
        aba_forward_dynamics_into(q, qd, tau, ch, work, out)


@njit
def _loop_id(count, q, qd, qdd, ch, work, out):
    for i in range(count):
        q[0] += 1e-9
        K.inverse_dynamics_into(q, qd, qdd, ch, work, out)


@njit
def _loop_reg(count, q, qd, qdd, ch, work, Y):
    for i in range(count):
        q[0] += 1e-9
        R.regressor_into(q, qd, qdd, ch, work, Y)


def _time(fn, count) -> tuple[float, float]:
    """(CPU, wall) seconds per call of ``fn(count)`` (which makes ``count`` calls).

    CPU time (``time.process_time``) is the process's own time, so it stays meaningful on a
    shared machine where the wall clock also counts the time other processes had the core.
    """
    c, t = time.process_time(), time.perf_counter()
    fn(count)
    return (time.process_time() - c) / count, (time.perf_counter() - t) / count


def main(argv=()) -> dict:
    import mujoco
    import pinocchio as pin

    quick = "--quick" in argv
    n_compiled, n_python = (20_000, 2_000) if quick else (200_000, 20_000)
    arm = builtin_arm("puma560")
    ch, work, n = arm.arrays, arm.work, arm.dof
    rng = np.random.default_rng(0)
    q, qd, qdd = np.array(arm.home) + 0.1 * rng.standard_normal(6), rng.standard_normal(6), \
        rng.standard_normal(6)
    tau = arm.inverse_dynamics(q, qd, qdd)
    M, out, Y = np.empty((n, n)), np.empty(n), np.empty((n, 10 * n))
    pm = pin.buildModelFromMJCF(builtin_path("puma560"))
    pm.gravity.linear[:] = arm.model.gravity
    pd = pm.createData()
    mm = mujoco.MjModel.from_xml_path(builtin_path("puma560"))
    md = mujoco.MjData(mm)
    md.qpos[:], md.qvel[:], md.qfrc_applied[:] = q, qd, tau
    Mm = np.zeros((n, n))
    md.qacc[:] = qdd

    def python_loop(call):
        def run(count):
            for _ in range(count):
                call()
        return run

    def mj_mass():
        mujoco.mj_fwdPosition(mm, md)
        mujoco.mj_fullM(mm, md, Mm)

    cases = {
        "mass matrix": {
            "compiled": lambda c: _loop_mass(c, q.copy(), ch, work, M),
            "from Python": python_loop(lambda: K.mass_matrix_into(q, ch, work, M)),
            "Pinocchio": python_loop(lambda: pin.crba(pm, pd, q)),
            "MuJoCo": python_loop(mj_mass),
        },
        "forward dynamics": {
            "compiled": lambda c: _loop_fd(c, q.copy(), qd, tau, ch, work, out),
            "from Python": python_loop(lambda: K.forward_dynamics_into(q, qd, tau, ch, work, out)),
            "Pinocchio": python_loop(lambda: pin.aba(pm, pd, q, qd, tau)),
            "MuJoCo": python_loop(lambda: mujoco.mj_forward(mm, md)),
        },
        "forward dynamics (ABA)": {
            "compiled": lambda c: _loop_aba(c, q.copy(), qd, tau, ch, work, out),
            "from Python": python_loop(lambda: aba_forward_dynamics_into(q, qd, tau, ch, work,
                                                                         out)),
            "Pinocchio": python_loop(lambda: pin.aba(pm, pd, q, qd, tau)),
            "MuJoCo": python_loop(lambda: mujoco.mj_forward(mm, md)),
        },
        "inverse dynamics": {
            "compiled": lambda c: _loop_id(c, q.copy(), qd, qdd, ch, work, out),
            "from Python": python_loop(lambda: K.inverse_dynamics_into(q, qd, qdd, ch, work, out)),
            "Pinocchio": python_loop(lambda: pin.rnea(pm, pd, q, qd, qdd)),
            "MuJoCo": python_loop(lambda: mujoco.mj_inverse(mm, md)),
        },
        "regressor": {
            "compiled": lambda c: _loop_reg(c, q.copy(), qd, qdd, ch, work, Y),
            "from Python": python_loop(lambda: R.regressor_into(q, qd, qdd, ch, work, Y)),
            "Pinocchio": python_loop(lambda: pin.computeJointTorqueRegressor(pm, pd, q, qd, qdd)),
        },
    }
    for impls in cases.values():  # warm up (compiles the loops)
        for name, fn in impls.items():
            fn(10)
    samples = {k: {name: [] for name in impls} for k, impls in cases.items()}
    for _ in range(REPEATS):  # alternate the implementations within each repeat
        for kernel, impls in cases.items():
            for name, fn in impls.items():
                count = n_compiled if name == "compiled" else n_python
                samples[kernel][name].append(_time(fn, count))
    per_call = {k: {name: statistics.median(c for c, _ in v) for name, v in d.items()}
                for k, d in samples.items()}
    per_call_wall = {k: {name: statistics.median(w for _, w in v) for name, v in d.items()}
                     for k, d in samples.items()}
    # one PUMA under RK4, one step per control tick, compiled
    steps = 20_000 if quick else 200_000
    taus = np.tile(arm.gravity_forces(arm.home), (steps, 1))
    states = np.zeros((steps + 1, 2 * n))
    q0, qd0 = np.array(arm.home), np.zeros(n)
    rk4_rollout_into(q0, qd0, taus[:10], 1e-3, 1, ch, work, states[:11])
    roll = []
    for _ in range(REPEATS):
        roll.append(_time(lambda c: rk4_rollout_into(q0, qd0, taus[:c], 1e-3, 1, ch, work,
                                                     states), steps))
    tick_one = statistics.median(c for c, _ in roll)
    cpu_share = sum(c for k in samples.values() for v in k.values() for c, _ in v) / \
        sum(w for k in samples.values() for v in k.values() for _, w in v)
    return {
        "robot": "puma560", "dof": n, "repeats": REPEATS,
        "calls": {"compiled": n_compiled, "python": n_python},
        "per_call_s": per_call, "per_call_wall_s": per_call_wall,
        "cpu_share": cpu_share, "load_average": list(__import__("os").getloadavg()),
        "rk4_tick_one_arm_s": tick_one,
        "ticks_per_s_one_arm": 1.0 / tick_one,
        "ticks_per_s_pair": 0.5 / tick_one,
        "ticks_per_s_pair_from_fd": 1.0 / (8 * per_call["forward dynamics"]["compiled"]),
    }


def render(r: dict) -> list[str]:
    """The section of docs/performance.md for these results."""
    names = ["compiled", "from Python", "Pinocchio", "MuJoCo"]
    lines = ["## Serial-arm kernels (6-DOF PUMA 560)", "",
             "Per-call CPU time [µs] (`time.process_time`: the process's own time; this run "
             f"had {r['cpu_share']:.0%} of a core by the wall clock, load average "
             f"{r['load_average'][0]:.1f} on {__import__('os').cpu_count()} cores), median of "
             f"{r['repeats']} batches ({r['calls']['compiled']:,} compiled calls, "
             f"{r['calls']['python']:,} Python calls per batch), `bench/chain_kernels.py` "
             "(docs/arms.md describes the kernels). *compiled*: the kernel called from a "
             "compiled loop, what the closed loop pays; *from Python*: the same kernel called "
             "from the interpreter; Pinocchio and MuJoCo called from Python, as a Python loop "
             "would call them.", "",
             "| kernel | " + " | ".join(names) + " | Pinocchio / compiled | MuJoCo / compiled |",
             "| --- | " + " | ".join("---:" for _ in names) + " | ---: | ---: |"]
    for kernel, d in r["per_call_s"].items():
        cells = [f"{d[n] * 1e6:.3g}" if n in d else "-" for n in names]
        ratio = [f"{d[n] / d['compiled']:.1f}x" if n in d else "-" for n in ("Pinocchio", "MuJoCo")]
        lines.append(f"| {kernel} | " + " | ".join(cells) + " | " + " | ".join(ratio) + " |")
    fd = r["per_call_s"]["forward dynamics"]["compiled"]
    lines += ["",
              f"Control ticks with RK4 (four forward dynamics per arm per tick, one step per "
              f"tick): one PUMA 560 runs {r['ticks_per_s_one_arm']:,.0f} ticks/s in the "
              f"compiled rollout (`rk4_rollout_into`), so a pair of them "
              f"{r['ticks_per_s_pair']:,.0f} ticks/s of plant work "
              f"({r['ticks_per_s_pair_from_fd']:,.0f} from the forward-dynamics cost alone, "
              f"{fd * 1e6:.3g} µs x 8); the issue's goal is 100,000 ticks/s for the pair. All "
              f"in CPU time; by the wall clock of this shared machine the compiled forward "
              f"dynamics took {r['per_call_wall_s']['forward dynamics']['compiled'] * 1e6:.3g} "
              f"µs. The controllers' own cost in an n-DOF closed loop is not in these "
              f"figures.", ""]
    return lines


if __name__ == "__main__":
    res = main(sys.argv[1:])
    if "--markdown" in sys.argv:
        print("\n".join(render(res)))
    else:
        print(json.dumps(res, indent=1))
