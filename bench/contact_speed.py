"""Speed of the compiled contact models against the paper's linear environment, in one run.

Two measurements, each repeated alternately (medians):

- the closed loop: ``contact-wall`` (8 s at 1 kHz, 8 RK4 substeps per tick, the paper's
  controllers) with each environment in turn, the loop's own wall time (``trace.wall_time_s``);
  the loop's cost depends on the trajectory (the sliding-mode slave chattering on a wall costs
  more per tick than free motion), so a wall out of reach is timed as well;
- the kernel alone: each environment's force evaluated 10^6 times in a compiled loop, in ns
  per call.

Prints a markdown section (``docs/performance.md``, "Contact environments"):
``python bench/contact_speed.py [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings

import numpy as np
from numba import njit

import bilateral
from bilateral.interaction import ENVIRONMENTS
from bilateral.simulate import pack_scenario

ENVIRONMENTS_TIMED = {
    "paper (linear, alpha_s = 1)": {"environment": {"kind": "paper"}},
    "paper, operator pushing on every axis": {"environment": {"kind": "paper"},
                                              "interaction.alpha_0.amplitude": 1.0},
    "plane, Kelvin-Voigt": {},
    "plane, Kelvin-Voigt, out of reach (no contact)": {"environment.point": [0.5, 0.0]},
    "plane, Hunt-Crossley": {"environment.law": "hunt-crossley",
                             "environment.stiffness": 2.0e6, "environment.damping": 6.0e5},
    "tissue": {"environment": {"kind": "tissue"}},
    "surfaces, 2 (wall and floor)": {"environment": {
        "kind": "surfaces", "surfaces": [
            {"point": [0.05, 0.0], "normal": [-1.0, 0.0], "stiffness": 5.0e4, "damping": 20.0},
            {"point": [0.0, -0.04], "normal": [0.0, 1.0], "law": "hunt-crossley",
             "stiffness": 2.0e6, "damping": 6.0e5}]}},
    "surfaces, 16": {"environment": {
        "kind": "surfaces", "surfaces": [
            {"point": [0.05 + 0.001 * i, 0.0], "normal": [-1.0, 0.0], "stiffness": 3.0e3}
            for i in range(16)]}},
}


def _kernel_timer(force):
    @njit
    def run(n, p):
        acc = 0.0
        for i in range(n):
            x = 0.04 + 2e-8 * i
            f = force(0.0, (x, 0.0, 0.0), (0.1, 0.0, 0.0), p)
            acc += f[0]
        return acc
    return run


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    scenarios = {name: bilateral.load_scenario("contact-wall", o)
                 for name, o in ENVIRONMENTS_TIMED.items()}
    for sc in scenarios.values():      # compile first
        bilateral.simulate(sc.replace(**{"simulation.duration": 0.01}))
    loop = {name: [] for name in scenarios}
    kernel = {name: [] for name in scenarios}
    timers = {}
    for name, sc in scenarios.items():
        env = ENVIRONMENTS.get(sc.environment.kind)
        run = pack_scenario(sc)
        p = run.env_params
        timers[name] = (_kernel_timer(env.kernels(run.part_modes[1])[0]), p)
        timers[name][0](10, p)
    n_calls = 1_000_000
    for _ in range(args.repeat):
        for name, sc in scenarios.items():
            tr = bilateral.simulate(sc)
            loop[name].append(tr.wall_time_s)
            run, p = timers[name]
            t0 = time.perf_counter()
            run(n_calls, p)
            kernel[name].append((time.perf_counter() - t0) / n_calls * 1e9)
    sc0 = next(iter(scenarios.values()))
    ticks = sc0.simulation.n_steps
    base = statistics.median(loop[next(iter(loop))])
    print("| environment | loop ticks/s (8 substeps) | loop time vs paper | kernel [ns/call] |")
    print("| --- | ---: | ---: | ---: |")
    for name in scenarios:
        t = statistics.median(loop[name])
        print(f"| {name} | {ticks / t:,.0f} | {t / base:.2f} | "
              f"{statistics.median(kernel[name]):.1f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
