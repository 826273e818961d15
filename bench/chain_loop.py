"""The 6-DOF closed loop (puma560-fig4: two PUMA 560 arms, pose task): compiled, against the
same loop with the plant stepped from Python by Pinocchio's ``aba`` and by MuJoCo's
``mj_step``.

Three loops, each timed over the same ticks of ``puma560-fig4``:

``compiled``
    ``bilateral.simulate``: the dimension-generic loop, everything compiled (median whole
    call's loop time by the wall clock), and the compiled loop alone timed by its thread's
    CPU time (median of ``repeat`` calls).
``pinocchio``
    A Python loop per tick: the compiled measurement and controllers (the loop's own kernels:
    the tick of :func:`bilateral.loop.nd.run.run_nd_loop` with its integration left out), then
    one classical RK4 step of each arm in Python with ``pinocchio.aba`` at each stage.
``mujoco``
    The same with each arm stepped by ``mujoco.mj_step`` (MuJoCo's RK4, ``timestep = dt``),
    the joint torques in ``qfrc_applied``.

The Python-driven loops hold the operator's and environment's forces over the tick (sampled
at it) where the compiled loop evaluates them at every RK4 stage: their plants do less work.
Both models get the built-in PUMA 560's armature and no gravity, as the scenario. Each loop's
plant-only cost (the time in ``aba`` or ``mj_step`` per tick) is reported too. Every loop is
timed by the wall clock and by its thread's CPU time (``time.thread_time``: on a shared
machine the figure that other processes' load inflates least); the ratios "compiled is x
faster" are given for both, CPU against CPU (the compiled loop alone) and wall against wall.

With ``--baseline DIR`` (a source tree of another commit, e.g. from ``git archive``), the
compiled loop of ``DIR`` and of this tree are timed too, in fresh processes alternated round
by round (each tree with its own warm cache): the before/after figures of one run, medians.

``make bench`` (``bench/run_all.py``) runs :func:`main` and writes :func:`section` into
docs/performance.md: the table and the verdict on the goal (:data:`GOAL_TICKS_PER_S`,
:data:`GOAL_SPEEDUP`), computed from the run's numbers.

Run: ``.venv/bin/python bench/chain_loop.py [--ticks N] [--baseline DIR]`` (prints the table
and the verdict; ``--json`` the numbers, ``--markdown`` the page's section).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from bilateral import load_scenario, simulate
from bilateral.loop.nd import loop_args, pack_nd
from bilateral.loop.nd import assembly as _asm
from bilateral.loop.nd import run as _run
from bilateral.robots.chain import builtin_path

SCENARIO = "puma560-fig4"
GOAL_TICKS_PER_S = 100_000
"""The goal for the compiled 6-DOF pair: control ticks per second of CPU time on one core."""
GOAL_SPEEDUP = 10.0
"""The goal against each Python-driven loop: the compiled loop this many times faster, CPU
against CPU."""
ROOT = Path(__file__).resolve().parent.parent

_CHILD = """
import json, statistics, time, numpy as np, bilateral
from bilateral.loop.nd import loop_args, loop_of, pack_nd
s = bilateral.load_scenario({scenario!r}, {{"simulation.duration": {duration!r}}})
bilateral.simulate(s)
walls, cpus, loops = [], [], []
for _ in range({reps}):
    c0 = time.process_time()
    walls.append(bilateral.simulate(s).wall_time_s)
    cpus.append(time.process_time() - c0)
run = pack_nd(s)
loop = loop_of(run)
for _ in range({reps}):
    grid, plant, forces, ctrl, chan, work = loop_args(run)
    log = np.empty((run.n_rows, len(run.columns)))
    c0 = time.thread_time()
    loop(grid, plant, forces, ctrl, chan, log, (0, run.n_steps), work)
    loops.append(time.thread_time() - c0)
n = s.simulation.n_steps
print(json.dumps({{"file": bilateral.__file__, "rate": n / statistics.median(walls),
                  "cpu_rate": n / statistics.median(cpus),
                  "loop_cpu_rate": n / statistics.median(loops)}}))
"""


def before_after(baseline: Path, ticks: int, rounds: int = 3, reps: int = 3) -> dict:
    """Compiled-loop rates [ticks/s] of ``baseline`` and this tree: ``rounds`` alternated
    fresh processes each, ``reps`` timed ``simulate`` calls per process (loop time by the
    wall clock, and the whole call's CPU time) and ``reps`` calls of the compiled loop alone
    (its thread's CPU time: on a loaded machine the figure that load inflates least);
    medians over the rounds."""
    out = {"baseline": [], "this tree": [], "baseline cpu": [], "this tree cpu": [],
           "baseline loop cpu": [], "this tree loop cpu": []}
    code = _CHILD.format(scenario=SCENARIO, duration=ticks * 1e-3, reps=reps)
    for _ in range(rounds):
        for label, tree in (("baseline", baseline), ("this tree", ROOT)):
            env = dict(os.environ, PYTHONPATH=str(tree),
                       NUMBA_CACHE_DIR=str(tree / ".numba_cache"))
            res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                 text=True, check=True, cwd=tree)
            data = json.loads(res.stdout.strip().splitlines()[-1])
            assert Path(data["file"]).resolve().is_relative_to(tree.resolve()), data
            out[label].append(data["rate"])
            out[label + " cpu"].append(data["cpu_rate"])
            out[label + " loop cpu"].append(data["loop_cpu_rate"])
    med = {k: statistics.median(v) for k, v in out.items()}
    return {"rounds": out, "median": med,
            "speedup": med["this tree"] / med["baseline"],
            "speedup_cpu": med["this tree cpu"] / med["baseline cpu"],
            "speedup_loop_cpu": med["this tree loop cpu"] / med["baseline loop cpu"]}


def _no_integration(t, h, substeps, plant, forces, w):
    """The tick's integration left out (the Python loops integrate)."""


def _tick_loop(run):
    """The compiled loop of ``run`` with its integration replaced by nothing: one call per
    tick measures, runs both controllers and logs."""
    k = _asm.loop_constants(run.dims)
    full = _asm.compiled_nd_loop(run.pair, run.channel, run.force_parts, run.dims, run.built)
    # the kernels the full loop was built with, but integrate_tick a no-op
    py = full.py_func
    g = py.__globals__
    nothing = _asm._compile(_no_integration, "no_integration_bench")
    return _asm._compile(_run.run_nd_loop, f"{py.__name__}__bench", **k,
                         nd_operator_force=g["nd_operator_force"],
                         nd_environment_force=g["nd_environment_force"],
                         exchange=g["exchange"], log_row=g["log_row"], integrate_tick=nothing)


def compiled(scenario, repeat: int) -> dict:
    simulate(scenario)  # compile and warm
    walls = [simulate(scenario).wall_time_s for _ in range(repeat)]
    n = scenario.simulation.n_steps
    run = pack_nd(scenario)
    loop = _asm.compiled_nd_loop(run.pair, run.channel, run.force_parts, run.dims, run.built)
    cpus = []
    for _ in range(repeat):
        grid, plant, forces, ctrl, chan, work = loop_args(run)
        log = np.empty((run.n_rows, len(run.columns)))
        c0 = time.thread_time()
        loop(grid, plant, forces, ctrl, chan, log, (0, run.n_steps), work)
        cpus.append(time.thread_time() - c0)
    return {"ticks": n, "median_s": statistics.median(walls),
            "ticks_per_s": n / statistics.median(walls),
            "loop_cpu_s": statistics.median(cpus),
            "cpu_ticks_per_s": n / statistics.median(cpus), "cpu_rounds": cpus}


def _python_loop(scenario, step_plants) -> dict:
    run = pack_nd(scenario)
    loop = _tick_loop(run)
    grid, plant, forces, ctrl, chan, work = loop_args(run)
    log = np.empty((run.n_rows, len(run.columns)))
    nm, ns = run.dims.n_m, run.dims.n_s
    loop(grid, plant, forces, ctrl, chan, log, (0, 1), work)  # compile
    grid, plant, forces, ctrl, chan, work = loop_args(run)
    y = work.y
    plant_time = plant_cpu = 0.0
    t0, c0 = time.perf_counter(), time.thread_time()
    for k in range(run.n_steps):
        loop(grid, plant, forces, ctrl, chan, log, (k, k + 1), work)
        arm_m, arm_s = plant
        tau_m = work.tau_m + arm_m.J.T @ work.fh   # held over the tick
        tau_s = work.tau_s - arm_s.J.T @ work.fe
        p0, pc0 = time.perf_counter(), time.thread_time()
        step_plants(y, nm, ns, tau_m, tau_s, run.dt)
        plant_time += time.perf_counter() - p0
        plant_cpu += time.thread_time() - pc0
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    return {"ticks": run.n_steps, "wall_s": wall, "ticks_per_s": run.n_steps / wall,
            "cpu_s": cpu, "cpu_ticks_per_s": run.n_steps / cpu,
            "plant_s_per_tick": plant_time / run.n_steps,
            "plant_cpu_s_per_tick": plant_cpu / run.n_steps}


def pinocchio_loop(scenario) -> dict:
    import pinocchio as pin

    arms = (scenario.master.arms(), scenario.slave.arms())
    models = []
    for arms_i in arms:
        model = pin.buildModelFromUrdf(builtin_path("puma560-urdf"))
        model.gravity.linear = np.zeros(3)
        model.armature = np.array(arms_i.true.model.armature)
        for i, m in enumerate(arms_i.true.model.mass):  # the true plant's masses (mass_error)
            inertia = model.inertias[i + 1]
            scale = m / inertia.mass
            model.inertias[i + 1] = pin.Inertia(inertia.mass * scale, inertia.lever,
                                                inertia.inertia * scale)
        models.append((model, model.createData()))

    def step(y, nm, ns, tau_m, tau_s, dt):
        for (model, data), q0, tau in ((models[0], 0, tau_m), (models[1], 2 * nm, tau_s)):
            n = nm if q0 == 0 else ns
            q, v = y[q0:q0 + n].copy(), y[q0 + n:q0 + 2 * n].copy()
            k1v, k1a = v, pin.aba(model, data, q, v, tau).copy()
            k2v = v + 0.5 * dt * k1a
            k2a = pin.aba(model, data, q + 0.5 * dt * k1v, k2v, tau).copy()
            k3v = v + 0.5 * dt * k2a
            k3a = pin.aba(model, data, q + 0.5 * dt * k2v, k3v, tau).copy()
            k4v = v + dt * k3a
            k4a = pin.aba(model, data, q + dt * k3v, k4v, tau).copy()
            y[q0:q0 + n] = q + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
            y[q0 + n:q0 + 2 * n] = v + dt / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a)

    return _python_loop(scenario, step)


def mujoco_loop(scenario) -> dict:
    import mujoco

    sims = []
    for arms_i in (scenario.master.arms(), scenario.slave.arms()):
        m = mujoco.MjModel.from_xml_path(builtin_path("puma560"))
        m.opt.gravity[:] = 0.0
        m.opt.timestep = scenario.simulation.dt
        m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        m.dof_armature[:] = arms_i.true.model.armature
        m.body_mass[1:] = arms_i.true.model.mass
        m.body_inertia[1:] *= (arms_i.true.model.mass / arms_i.nominal.model.mass)[:, None]
        sims.append((m, mujoco.MjData(m)))

    def step(y, nm, ns, tau_m, tau_s, dt):
        for (m, d), q0, tau, n in ((sims[0], 0, tau_m, nm), (sims[1], 2 * nm, tau_s, ns)):
            d.qpos[:] = y[q0:q0 + n]
            d.qvel[:] = y[q0 + n:q0 + 2 * n]
            d.qfrc_applied[:] = tau
            mujoco.mj_step(m, d)
            y[q0:q0 + n] = d.qpos
            y[q0 + n:q0 + 2 * n] = d.qvel

    return _python_loop(scenario, step)


def main(ticks: int = 5000, repeat: int = 3, baseline: Path | None = None) -> dict:
    scenario = load_scenario(SCENARIO, {"simulation.duration": ticks * 1e-3})
    load = os.getloadavg()
    res = {"compiled": compiled(scenario, repeat), "pinocchio": pinocchio_loop(scenario),
           "mujoco": mujoco_loop(scenario)}
    res["load_average"] = [load[0], os.getloadavg()[0]]  # 1-minute, before and after
    if baseline is not None:
        res["before_after"] = before_after(baseline, ticks, max(3, repeat))
    for key in ("pinocchio", "mujoco"):
        res[key]["compiled_speedup"] = (res["compiled"]["ticks_per_s"]
                                        / res[key]["ticks_per_s"])
        res[key]["compiled_speedup_cpu"] = (res["compiled"]["cpu_ticks_per_s"]
                                            / res[key]["cpu_ticks_per_s"])
    return res


def render(res: dict) -> list[str]:
    c = res["compiled"]
    lines = ["| loop (puma560-fig4, 6-DOF pair) | ticks/s (CPU) | compiled is x faster (CPU) | "
             "ticks/s (wall) | compiled is x faster (wall) | plant per tick (CPU) |",
             "| --- | ---: | ---: | ---: | ---: | ---: |",
             f"| compiled (loop alone by CPU; `bilateral.simulate` by wall) | "
             f"{c['cpu_ticks_per_s']:,.0f} | 1 | {c['ticks_per_s']:,.0f} | 1 | (inside) |"]
    for key, label in (("pinocchio", "Python loop, Pinocchio `aba` RK4"),
                       ("mujoco", "Python loop, MuJoCo `mj_step` RK4")):
        r = res[key]
        lines.append(f"| {label} | {r['cpu_ticks_per_s']:,.0f} | "
                     f"{r['compiled_speedup_cpu']:.1f} | {r['ticks_per_s']:,.0f} | "
                     f"{r['compiled_speedup']:.1f} | {r['plant_cpu_s_per_tick'] * 1e6:.1f} us |")
    ba = res.get("before_after")
    if ba is not None:
        m, r = ba["median"], ba["rounds"]
        lines += ["", "| compiled loop, alternated processes | ticks/s (loop, wall) | "
                  "ticks/s (call, CPU) | ticks/s (loop alone, CPU) | rounds (loop alone, CPU) |",
                  "| --- | ---: | ---: | ---: | --- |"]
        for key in ("baseline", "this tree"):
            lines.append(f"| {key} | {m[key]:,.0f} | {m[key + ' cpu']:,.0f} | "
                         f"{m[key + ' loop cpu']:,.0f} | "
                         f"{', '.join(f'{v:,.0f}' for v in r[key + ' loop cpu'])} |")
        lines.append(f"| this tree / baseline | {ba['speedup']:.2f}x | "
                     f"{ba['speedup_cpu']:.2f}x | {ba['speedup_loop_cpu']:.2f}x | |")
    return lines


def verdict(res: dict) -> str:
    """Whether the run meets the goals (:data:`GOAL_TICKS_PER_S` and :data:`GOAL_SPEEDUP`
    against both Python-driven loops, all by CPU time), with the numbers it was judged on."""
    rate = res["compiled"]["cpu_ticks_per_s"]
    ratios = [res[k]["compiled_speedup_cpu"] for k in ("pinocchio", "mujoco")]
    parts = [f"{rate:,.0f} ticks/s against {GOAL_TICKS_PER_S:,}: "
             f"{'met' if rate >= GOAL_TICKS_PER_S else 'not met'}",
             f"{ratios[0]:.1f}x and {ratios[1]:.1f}x the Pinocchio- and MuJoCo-driven loops "
             f"against {GOAL_SPEEDUP:.0f}x: "
             f"{'met' if min(ratios) >= GOAL_SPEEDUP else 'not met'}"]
    return f"Goal, by CPU time: {parts[0]}; {parts[1]}."


def section(res: dict) -> list[str]:
    """The section of docs/performance.md that ``make bench`` writes from :func:`main`'s
    result: what is timed, the table and the verdict."""
    c, load = res["compiled"], res["load_average"]
    return ["## Chain arms: the 6-DOF pair", "",
            f"`bench/chain_loop.py` times `{SCENARIO}` (two PUMA 560 arms, pose task, the "
            "dimension-generic loop, `docs/chain-loop.md`) three ways in one run: compiled "
            "(`bilateral.simulate`), and the same closed loop with the plant stepped from "
            "Python by Pinocchio's `aba` (classical RK4, four calls per arm per tick) and by "
            "MuJoCo's `mj_step` (its RK4), the measurement and controllers being the compiled "
            "loop's own tick in both. The Python-driven loops hold the operator's and "
            "environment's forces over a tick; the compiled loop evaluates them at every RK4 "
            "stage. Each loop is timed by the wall clock and by its own thread's CPU time; the "
            f"compiled one by the loop alone, the median of {len(c['cpu_rounds'])} "
            f"call{'s' if len(c['cpu_rounds']) != 1 else ''} of "
            f"{c['ticks']:,} ticks. Load average (1 minute) {load[0]:.1f} before and "
            f"{load[1]:.1f} after.", "", *render(res), "", verdict(res), "",
            "Where the tick's time goes and what was done about it: `docs/nd-loop-speed.md`; "
            "earlier measurements: the next section.", ""]


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=5000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--baseline", type=Path, default=None,
                    help="source tree of another commit: its compiled loop timed too")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--markdown", action="store_true",
                    help="print the section of docs/performance.md that make bench writes")
    a = ap.parse_args()
    out = main(a.ticks, a.repeat, a.baseline)
    if a.json:
        print(json.dumps(out, indent=2))
    elif a.markdown:
        print("\n".join(section(out)))
    else:
        print("\n".join([*render(out), "", verdict(out)]))
