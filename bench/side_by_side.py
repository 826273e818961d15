"""The same closed loop three ways, timed alternately in one process, and their accuracy.

1. ``bilateral.simulate`` (compiled);
2. a ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6) right-hand side of the continuous-time
   closed loop in plain numpy (:mod:`closed_loop_numpy`), capped in wall time;
3. the same controllers in Python driving two MuJoCo arms stepped with ``mj_step``
   (:mod:`mujoco_loop`).

Speed on the paper's Fig. 4 scenario (``sign`` switching). Accuracy on its smooth variant
(``controllers.slave.switching = "saturation"``), against tight-tolerance references:
``bilateral`` and MuJoCo are sampled-data loops (controllers at 1 kHz, zero-order hold), so
their reference is that sampled-data loop with the plant integrated by DOP853 at
rtol = atol = 1e-12 over each tick; ``solve_ivp`` integrates the continuous-time loop, so its
reference is that loop by DOP853 at rtol = atol = 1e-12. The gap between the two references
(the effect of sampling at 1 kHz) is reported too.

    python bench/side_by_side.py [--quick]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import closed_loop_numpy as cl  # noqa: E402


def _scenario(**overrides):
    import bilateral

    return bilateral.load_scenario("paper-fig4", overrides or None)


# ------------------------------------------------------------------------------ speed


def time_bilateral(scenario, reps: int = 5) -> dict:
    import bilateral

    bilateral.simulate(scenario)  # compiled (or loaded from the cache) before timing
    calls, loops = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        trace = bilateral.simulate(scenario)
        calls.append(time.perf_counter() - t0)
        loops.append(trace.wall_time_s)
    n = scenario.simulation.n_steps
    return {"ticks": n, "call_s": statistics.median(calls), "loop_s": statistics.median(loops),
            "ticks_per_s": n / statistics.median(calls),
            "loop_ticks_per_s": n / statistics.median(loops),
            "best_ticks_per_s": n / min(calls), "best_loop_ticks_per_s": n / min(loops)}


def time_solve_ivp(scenario, cap_s: float) -> dict:
    """RK45 (rtol 1e-6, solve_ivp's default atol 1e-6) stepped until done or ``cap_s`` wall."""
    from scipy.integrate import RK45

    md = cl.model_of(scenario)
    t_end = scenario.simulation.duration
    solver = RK45(cl.continuous_rhs(md), 0.0, cl.continuous_initial_state(md), t_end,
                  rtol=1e-6, atol=1e-6)
    t0 = time.perf_counter()
    steps = 0
    while solver.status == "running" and time.perf_counter() - t0 < cap_s:
        solver.step()
        steps += 1
    wall = time.perf_counter() - t0
    ticks = solver.t / md.dt  # control periods of simulated time covered
    return {"simulated_s": float(solver.t), "wall_s": wall, "steps": steps,
            "nfev": int(solver.nfev), "finished": solver.status == "finished",
            "ticks_per_s": ticks / wall}


def time_mujoco(scenario, ticks: int) -> dict:
    from mujoco_loop import MujocoLoop

    loop = MujocoLoop(scenario)
    loop.run(10)
    t0 = time.perf_counter()
    loop.run(ticks)
    wall = time.perf_counter() - t0
    return {"ticks": ticks, "wall_s": wall, "ticks_per_s": ticks / wall}


def speed(rounds: int, ivp_cap_s: float, mj_ticks: int) -> dict:
    """Alternate the three, ``rounds`` times; medians of the rates."""
    sc = _scenario()
    runs = {"bilateral": [], "solve_ivp": [], "mujoco": []}
    for _ in range(rounds):
        runs["bilateral"].append(time_bilateral(sc, reps=9))
        runs["solve_ivp"].append(time_solve_ivp(sc, ivp_cap_s))
        runs["mujoco"].append(time_mujoco(sc, mj_ticks))
    out = {k: {"runs": v, "ticks_per_s": statistics.median(r["ticks_per_s"] for r in v)}
           for k, v in runs.items()}
    out["bilateral"]["loop_ticks_per_s"] = statistics.median(
        r["loop_ticks_per_s"] for r in runs["bilateral"])
    out["bilateral"]["best_ticks_per_s"] = max(r["best_ticks_per_s"] for r in runs["bilateral"])
    out["bilateral"]["best_loop_ticks_per_s"] = max(
        r["best_loop_ticks_per_s"] for r in runs["bilateral"])
    # the same closed loop with boundary-layer switching: solve_ivp's rate without chattering
    smooth = _scenario(**{"controllers.slave.switching": "saturation"})
    out["solve_ivp_smooth"] = time_solve_ivp(smooth, ivp_cap_s)
    return out


# --------------------------------------------------------------------------- accuracy


def sampled_reference(scenario, rtol: float = 1e-12) -> np.ndarray:
    """Plant states at every tick of the sampled-data loop, plant by DOP853 over each tick."""
    from scipy.integrate import solve_ivp

    md = cl.model_of(scenario)
    n = scenario.simulation.n_steps
    ctl = cl.SampledController(md)
    y = md.q0.copy()
    out = np.empty((n + 1, 12))
    for k in range(n):
        out[k] = y
        t = k * md.dt
        tau_m, tau_s = ctl(t, y)
        sol = solve_ivp(lambda tt, yy: cl.plant_rhs(md, tt, yy, tau_m, tau_s), (t, t + md.dt),
                        y, method="DOP853", rtol=rtol, atol=rtol)
        y = sol.y[:, -1]
    out[n] = y
    return out


def continuous_run(scenario, method: str, rtol: float, atol: float) -> tuple[np.ndarray, dict]:
    """Plant states of the continuous-time loop at the tick times, and solver statistics."""
    from scipy.integrate import solve_ivp

    md = cl.model_of(scenario)
    n = scenario.simulation.n_steps
    times = np.arange(n + 1) * md.dt
    t0 = time.perf_counter()
    sol = solve_ivp(cl.continuous_rhs(md), (0.0, times[-1]), cl.continuous_initial_state(md),
                    method=method, rtol=rtol, atol=atol, t_eval=times)
    wall = time.perf_counter() - t0
    theta = sol.y[12:18]
    # the continuous-time law has no projection: check that it would not have acted (1e-12:
    # the solver's own tolerance, far below the box margins, which are 0.1x and 10x theta0)
    inside = bool(np.all(theta.T >= md.tmin - 1e-12) and np.all(theta.T <= md.tmax + 1e-12))
    return sol.y[:12].T, {"nfev": int(sol.nfev), "wall_s": wall, "theta_in_box": inside,
                          "ticks_per_s": n / wall}


def _max_err(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b)[:, [0, 1, 2, 6, 7, 8]].max())


def accuracy(duration: float) -> dict:
    import bilateral
    from mujoco_loop import MujocoLoop

    sc = _scenario(**{"controllers.slave.switching": "saturation",
                      "simulation.duration": duration})
    n = sc.simulation.n_steps
    ref_s = sampled_reference(sc)
    ref_c, ref_c_stats = continuous_run(sc, "DOP853", 1e-12, 1e-12)
    trace = bilateral.simulate(sc)
    q_b = trace.data[:, 1:13]  # t_0 ... t_N: the last row is the state at the end of the run
    q_mj = MujocoLoop(sc).run(n)
    q_ivp, ivp_stats = continuous_run(sc, "RK45", 1e-6, 1e-6)
    return {
        "duration_s": duration,
        "bilateral_vs_sampled_ref": _max_err(q_b, ref_s),
        "mujoco_vs_sampled_ref": _max_err(q_mj, ref_s),
        "solve_ivp_vs_continuous_ref": _max_err(q_ivp, ref_c),
        "sampled_vs_continuous_ref": _max_err(ref_s, ref_c),
        "bilateral_vs_mujoco": _max_err(q_b, q_mj),
        "solve_ivp_rk45": ivp_stats,
        "continuous_ref": ref_c_stats,
    }


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="short caps, for a smoke run")
    args = p.parse_args(argv)
    if args.quick:
        res = {"speed": speed(1, 3.0, 300), "accuracy": accuracy(0.5)}
    else:
        res = {"speed": speed(3, 30.0, 3000), "accuracy": accuracy(5.0)}
    print(json.dumps(res, indent=1, default=float))
    return res


if __name__ == "__main__":
    main()
