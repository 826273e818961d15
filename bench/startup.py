"""Start-up: ``bilateral run paper-fig4 --out DIR``, cold (empty compile cache) and warm.

Each measurement is a fresh process with its own cache folder (``NUMBA_CACHE_DIR`` and
``BILATERAL_NUMBA_CACHE_BASE``, which ``bilateral`` keys on a hash of its sources): cold is the
first run into an empty folder (everything compiles), warm the runs after it (everything loads
from the cache). Also ``python -c "import bilateral"`` and an import plus one simulate.

    python bench/startup.py [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent


def _timed(cmd, env) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                   cwd=ROOT)
    return time.perf_counter() - t0


def _env(cache: Path) -> dict:
    # bilateral/_numba_cache.py takes its base folder from BILATERAL_NUMBA_CACHE_BASE first
    return dict(os.environ, NUMBA_CACHE_DIR=str(cache), BILATERAL_NUMBA_CACHE_BASE=str(cache),
                MPLBACKEND="Agg")


def _cli():
    exe = BIN / "bilateral"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "bilateral.cli.main"]


def measure(warm_reps: int = 3) -> dict:
    work = Path(tempfile.mkdtemp(prefix="bilateral-startup-"))
    out = {}
    try:
        cases = {
            "run_no_figures": _cli() + ["run", "paper-fig4", "--no-figures", "--force", "--out"],
            "run_with_figures": _cli() + ["run", "paper-fig4", "--force", "--out"],
        }
        for name, cmd in cases.items():
            env = _env(work / f"cache-{name}")
            res_dir = str(work / f"out-{name}")
            cold = _timed(cmd + [res_dir], env)
            # the cold run must have compiled (and cached) the loop: count what it cached
            cached = len(list((work / f"cache-{name}").rglob("*.nbi")))
            warm = [_timed(cmd + [res_dir], env) for _ in range(warm_reps)]
            out[name] = {"cold_s": cold, "warm_s": statistics.median(warm),
                         "functions_compiled_cold": cached}
        env = _env(work / "cache-run_no_figures")
        imp = [_timed([sys.executable, "-c", "import bilateral"], env) for _ in range(warm_reps)]
        sim = [_timed([sys.executable, "-c", "import bilateral; bilateral.simulate('paper-fig4')"],
                      env) for _ in range(warm_reps)]
        out["import_bilateral_s"] = statistics.median(imp)
        out["import_and_simulate_warm_s"] = statistics.median(sim)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return out


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true")
    args = p.parse_args(argv)
    res = measure(1 if args.quick else 3)
    print(json.dumps(res, indent=1))
    return res


if __name__ == "__main__":
    main()
