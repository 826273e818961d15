"""Peak memory: the 20 s run, and one hour at 1 kHz with decimated logging.

Each case runs in a fresh process (compiled code warm in the cache): after a tiny warm-up run
(imports, numba's initialisation, the machine code loaded) it records the resident set, resets
the kernel's peak counter (``/proc/self/clear_refs``), runs, and reports the peak during the run
(``VmHWM``) and the process's peak before the run (imports, and loading or compiling the
machine code; ``ru_maxrss`` would not do: Linux carries it over from the parent across
``fork`` and ``exec``), next to the size of the logged trace,
``(n_steps // log_every + 1) * 52 * 8`` bytes: the only part that grows with the duration.

    python bench/memory.py
"""

from __future__ import annotations

import json
import subprocess
import sys

CHILD = r"""
import json, sys, bilateral
from bilateral.batch import log_bytes

def status(key):
    for line in open("/proc/self/status"):
        if line.startswith(key):
            return int(line.split()[1]) / 1024  # kB -> MB

duration, every = float(sys.argv[1]), int(sys.argv[2])
bilateral.simulate(bilateral.load_scenario("paper-fig4", {"simulation.duration": 0.01}))
sc = bilateral.load_scenario("paper-fig4", {"simulation.duration": duration,
                                            "simulation.log_every": every})
rss_before = status("VmRSS")
hwm_before = status("VmHWM")  # this process's peak so far: imports, loading or compiling
try:
    with open("/proc/self/clear_refs", "w") as fh:
        fh.write("5")  # reset VmHWM to the current resident set
    reset = True
except OSError:
    reset = False
trace = bilateral.simulate(sc)
from bilateral.loop.assembly import loop_for
from bilateral.simulate import pack_scenario
compiled = sum(loop_for(sc, pack_scenario(sc).modes).stats.cache_misses.values()) > 0
print(json.dumps({"compiled_here": compiled, "duration_s": duration, "log_every": every, "status": trace.status,
                  "rows": trace.n_rows, "trace_MB": log_bytes(sc) / 1e6,
                  "rss_before_MB": rss_before,
                  "peak_during_run_MB": status("VmHWM") if reset else None,
                  "rss_after_MB": status("VmRSS"),
                  "peak_before_run_MB": hwm_before,
                  "wall_s": trace.wall_time_s}))
"""

CASES = ((20.0, 1), (3600.0, 100), (3600.0, 1000))


def measure(cases=CASES) -> list[dict]:
    out = []
    for duration, every in cases:
        res = subprocess.run([sys.executable, "-c", CHILD, str(duration), str(every)],
                             check=True, capture_output=True, text=True)
        out.append(json.loads(res.stdout.strip().splitlines()[-1]))
    return out


def main() -> list[dict]:
    res = measure()
    print(json.dumps(res, indent=1))
    return res


if __name__ == "__main__":
    main()
