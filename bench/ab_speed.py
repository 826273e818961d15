"""Two source trees of the package, timed alternately in one run: the speed of a change.

    python bench/ab_speed.py --a /path/to/before --b . [--rounds 7] [--reps 5]
                             [--scenario paper-fig4] [--json out.json]

Each tree runs in fresh processes with its own ``PYTHONPATH`` and numba cache
(``<tree>/.numba_cache``): first one process per tree that compiles (or loads) its loop, then
``--rounds`` rounds, each one process for ``a`` and one for ``b`` (their order alternating),
each timing ``--reps`` whole ``bilateral.simulate`` calls of the scenario after a warm-up
call. Both trees thus share the machine's load of the moment, round by round. Reported: the
median call [s] and control ticks per second of each tree over all its calls, the ratio
``b / a`` of the medians (below 1: ``b`` is faster), and the ratio of each round's medians
(its spread says how much of the difference is noise). A benchmark, not a test.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

_CHILD = r"""
import json, sys, time
import bilateral
scenario = bilateral.load_scenario(sys.argv[1])
reps = int(sys.argv[2])
bilateral.simulate(scenario)
calls = []
for _ in range(reps):
    t0 = time.perf_counter()
    trace = bilateral.simulate(scenario)
    calls.append(time.perf_counter() - t0)
print(json.dumps({"package": bilateral.__file__, "ticks": scenario.simulation.n_steps,
                  "status": trace.status, "calls": calls}))
"""


def _run(tree: Path, scenario: str, reps: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=str(tree / ".numba_cache"),
               MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, "-c", _CHILD, scenario, str(reps)], env=env,
                         capture_output=True, text=True, check=True, cwd=tree)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    if not Path(res["package"]).resolve().is_relative_to(tree):
        raise SystemExit(f"{tree}: imported {res['package']}; expected the tree's own package")
    return res


def compare(a: Path, b: Path, scenario: str, rounds: int, reps: int) -> dict:
    """The measurements of trees ``a`` and ``b`` (see the module doc)."""
    for tree in (a, b):
        _run(tree, scenario, 1)      # compiles, or loads the cache, before any timing
    calls = {"a": [], "b": []}
    per_round = []
    ticks = None
    for r in range(rounds):
        medians = {}
        for key in (("a", "b") if r % 2 == 0 else ("b", "a")):
            res = _run(a if key == "a" else b, scenario, reps)
            ticks = res["ticks"]
            calls[key] += res["calls"]
            medians[key] = statistics.median(res["calls"])
        per_round.append(medians["b"] / medians["a"])
    med = {k: statistics.median(v) for k, v in calls.items()}
    return {"scenario": scenario, "ticks": ticks, "rounds": rounds, "reps": reps,
            "a": {"tree": str(a), "median_call_s": med["a"], "ticks_per_s": ticks / med["a"]},
            "b": {"tree": str(b), "median_call_s": med["b"], "ticks_per_s": ticks / med["b"]},
            "ratio_b_over_a": med["b"] / med["a"],
            "round_ratios": [round(x, 4) for x in per_round]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--a", type=Path, required=True, help="the tree before the change")
    ap.add_argument("--b", type=Path, default=Path("."), help="the tree after it")
    ap.add_argument("--scenario", default="paper-fig4")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    res = compare(args.a.resolve(), args.b.resolve(), args.scenario, args.rounds, args.reps)
    text = json.dumps(res, indent=2)
    print(text)
    if args.json:
        args.json.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
