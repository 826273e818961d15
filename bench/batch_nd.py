"""Batches of chain-arm runs: the thread pool of ``simulate_batch`` against one run after another.

The dimension-generic loop is compiled with ``nogil=True`` and ``simulate_batch`` runs chain-arm
scenarios on a pool of threads (``bilateral/batch_nd.py``). This measures, alternated round by
round in one process, the wall time of the same runs

* one ``simulate`` after another,
* ``simulate_batch(..., workers=1)``,
* ``simulate_batch(..., workers=2)`` (every core of the project's machines),

and prints medians, ticks per second and the ratios as JSON.

    python bench/batch_nd.py [--quick] [--scenario NAME] [--runs N] [--duration S]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time


def _runs(name: str, n: int, duration: float):
    import bilateral

    # distinct runs of equal cost: the operator's damping varies
    return [bilateral.load_scenario(name, {"simulation.duration": duration,
                                           "interaction.alpha_m": 1.0 + 0.01 * i})
            for i in range(n)]


def _time(fn) -> float:
    t0 = time.perf_counter()
    traces = fn()
    wall = time.perf_counter() - t0
    assert all(t.status == "ok" for t in traces), [t.cause for t in traces]
    return wall


def main(quick: bool = False, scenario: str = "puma560-fig4", runs: int = 4,
         duration: float = 4.0) -> dict:
    import bilateral

    if quick:
        duration = min(duration, 1.0)
    batch = _runs(scenario, runs, duration)
    ticks = sum(s.simulation.n_steps for s in batch)
    bilateral.simulate_batch(batch[:1], workers=1)  # compiled (or read from the cache) first
    ways = {
        "sequential": lambda: [bilateral.simulate(s) for s in batch],
        "batch_1": lambda: bilateral.simulate_batch(batch, workers=1),
        "batch_2": lambda: bilateral.simulate_batch(batch, workers=2),
    }
    walls = {k: [] for k in ways}
    for _ in range(3 if quick else 5):
        for k, fn in ways.items():
            walls[k].append(_time(fn))
    med = {k: statistics.median(v) for k, v in walls.items()}
    return {
        "scenario": scenario, "runs": runs, "duration_s": duration, "ticks": ticks,
        "median_wall_s": med,
        "ticks_per_s": {k: ticks / v for k, v in med.items()},
        "speedup_batch_2_vs_sequential": med["sequential"] / med["batch_2"],
        "speedup_batch_2_vs_batch_1": med["batch_1"] / med["batch_2"],
    }


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--scenario", default="puma560-fig4")
    ap.add_argument("--runs", type=int, default=4)
    ap.add_argument("--duration", type=float, default=4.0)
    a = ap.parse_args()
    print(json.dumps(main(a.quick, a.scenario, a.runs, a.duration), indent=2))
