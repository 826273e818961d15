"""Batches on every core: threads (``simulate_batch``) against processes, and linearity.

* the one-core rate (``workers=1``) and the all-core rate of the same batch, the same runs
  through a ``ProcessPoolExecutor`` calling ``bilateral.simulate`` (each worker imports the
  package and loads the compiled code from the cache once), and one ``simulate`` after
  another, alternated round by round;
* cost against the number of runs and against the duration.

    python bench/batch_scaling.py [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from concurrent.futures import ProcessPoolExecutor


def _runs(n: int, duration: float = 20.0, log_every: int = 1):
    import bilateral

    # distinct runs of equal cost: the operator's damping varies
    return [bilateral.load_scenario("paper-fig4", {"simulation.duration": duration,
                                                   "simulation.log_every": log_every,
                                                   "interaction.alpha_m": 2.0 + 0.01 * i})
            for i in range(n)]


def _ticks(runs) -> int:
    return sum(r.simulation.n_steps for r in runs)


def _time_batch(runs, workers: int) -> float:
    from bilateral.batch import simulate_batch

    t0 = time.perf_counter()
    traces = simulate_batch(runs, workers=workers)
    wall = time.perf_counter() - t0
    assert all(t.status == "ok" for t in traces)
    return wall


def _simulate_one(scenario):
    """One run in a pool worker; its trace comes back (pickled), as the batch's do."""
    import bilateral

    trace = bilateral.simulate(scenario)
    return trace.status, trace.data


def _time_pool(pool, runs, workers: int) -> float:
    t0 = time.perf_counter()
    out = list(pool.map(_simulate_one, runs, chunksize=max(1, len(runs) // workers)))
    wall = time.perf_counter() - t0
    assert all(status == "ok" for status, _ in out)
    return wall


def _time_serial(runs) -> float:
    """One ``simulate`` after another, keeping every trace (as a batch returns them all)."""
    import bilateral

    t0 = time.perf_counter()
    traces = [bilateral.simulate(r) for r in runs]
    wall = time.perf_counter() - t0
    assert all(t.status == "ok" for t in traces)
    return wall


def main(argv=None) -> dict:
    import numba

    from bilateral.batch import default_workers

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true")
    args = p.parse_args(argv)
    cores = default_workers()
    n_runs = 4 if args.quick else 16
    rounds = 1 if args.quick else 7
    runs = _runs(n_runs)
    _time_batch(runs[:2], cores)  # compile or load
    _time_batch(runs[:2], 1)
    _time_serial(runs[:2])
    t0 = time.perf_counter()
    pool = ProcessPoolExecutor(max_workers=cores)
    list(pool.map(_simulate_one, runs[:cores]))  # start-up: import, load compiled code
    pool_start = time.perf_counter() - t0
    # the four measurements alternate within each round: the machine is shared, and its
    # load changes from one second to the next; ratios are taken within a round
    rec = {"one": [], "all": [], "processes": [], "serial": [], "one_dec": [], "all_dec": []}
    # the same runs logging every 1000th tick: the batch's compute alone, without writing
    # (and first touching) 416 bytes of fresh trace per tick
    decimated = _runs(n_runs, log_every=1000)
    _time_batch(decimated[:2], cores)
    try:
        for _ in range(rounds):
            rec["one"].append(_time_batch(runs, 1))
            rec["all"].append(_time_batch(runs, cores))
            rec["processes"].append(_time_pool(pool, runs, cores))
            rec["serial"].append(_time_serial(runs))
            rec["one_dec"].append(_time_batch(decimated, 1))
            rec["all_dec"].append(_time_batch(decimated, cores))
    finally:
        pool.shutdown()
    ticks = _ticks(runs)
    med = {k: statistics.median(v) for k, v in rec.items()}
    res = {
        "cores": cores, "threading_layer": numba.threading_layer(), "runs": n_runs,
        "rounds": rounds, "ticks": ticks,
        "one_worker_ticks_per_s": ticks / med["one"],
        "all_workers_ticks_per_s": ticks / med["all"],
        "serial_simulate_ticks_per_s": ticks / med["serial"],
        "processes_ticks_per_s": ticks / med["processes"],
        "processes_with_startup_ticks_per_s": ticks / (med["processes"] + pool_start),
        # the one-core rate of a round: the faster of one worker and one run after another
        "speedup_per_round": [min(a, c) / b for a, b, c in
                              zip(rec["one"], rec["all"], rec["serial"])],
        "load_average": os.getloadavg(),
    }
    res["speedup"] = statistics.median(res["speedup_per_round"])
    res["decimated_one_worker_ticks_per_s"] = ticks / med["one_dec"]
    res["decimated_all_workers_ticks_per_s"] = ticks / med["all_dec"]
    res["decimated_speedup"] = statistics.median(
        a / b for a, b in zip(rec["one_dec"], rec["all_dec"]))
    res["process_speedup"] = statistics.median(
        min(a, c) / b for a, b, c in zip(rec["one"], rec["processes"], rec["serial"]))
    # linearity: per-run cost against the number of runs, per-tick cost against the duration
    res["per_run_s"] = {}
    for n in ((2, 4) if args.quick else (2, 4, 8, 16, 32)):
        rs = _runs(n)
        res["per_run_s"][n] = statistics.median(_time_batch(rs, cores) for _ in range(3)) / n
    res["per_tick_us"] = {}
    for d in ((2.0, 5.0) if args.quick else (5.0, 10.0, 20.0, 40.0)):
        rs = _runs(2 * cores, d)
        res["per_tick_us"][d] = (statistics.median(_time_batch(rs, cores) for _ in range(3))
                                 / _ticks(rs) * 1e6)
    print(json.dumps(res, indent=1, default=float))
    return res


if __name__ == "__main__":
    main()
