"""The two-port analysis of a long delay: the delay-free model with ``z^-d`` against the
shift-register model, measured in one run.

``wave-link`` (100 ms each way over waves, 1 kHz) linearised once; then, in alternating rounds,
the frequency response (the delay-free part's small solves against dense solves of the
shift-register model, per frequency), the closed loop's spectral radius (ARPACK on the sparse
companion against ``numpy.linalg.eigvals`` of the dense model, the latter timed once: about
a minute and a half) and Llewellyn's precondition (ARPACK on the zero dynamics). Medians and
ratios from the same run; the largest difference between the two routes' numbers too.

    python bench/twoport_delays.py [--rounds 5] [--dense-eig] [--markdown]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time


def measure(rounds: int, dense_eig: bool) -> dict:
    import numpy as np

    from bilateral.scenario import load_scenario
    from bilateral.twoport.delay_free import delayed_loop
    from bilateral.twoport.delayed import spectral_radius
    from bilateral.twoport.linearise import assemble, channel_delays, linearise_core
    from bilateral.twoport.ports import sparse_unstable_port_poles

    core = linearise_core(load_scenario("wave-link"))
    d = channel_delays(core.scenario)
    w = np.logspace(-1, np.log10(0.9 * np.pi / core.dt), 200)
    z = np.exp(1j * w * core.dt)
    free, free_cl = delayed_loop(core, *d, False), delayed_loop(core, *d, True)
    full = assemble(core, *d, False)
    A_full = np.asarray(full.A)
    B_full, C_full = np.asarray(full.B), np.asarray(full.C)
    few = z[::40]                       # the dense model at 5 of the 200 frequencies
    t = {"response, delay-free, 200 frequencies": [],
         "response, shift registers, per frequency": [],
         "spectral radius, ARPACK": [], "precondition, ARPACK": []}
    err = 0.0
    for _ in range(rounds):
        t0 = time.perf_counter()
        R = free.response(z)
        t["response, delay-free, 200 frequencies"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        Rf = np.array([C_full @ np.linalg.solve(zi * np.eye(A_full.shape[0]) - A_full, B_full)
                       for zi in few])
        t["response, shift registers, per frequency"].append(
            (time.perf_counter() - t0) / few.size)
        err = max(err, float(np.max(np.abs(R[::40] - Rf)) / np.max(np.abs(Rf))))
        t0 = time.perf_counter()
        rho = spectral_radius(free_cl.companion()[0], "sparse")
        t["spectral radius, ARPACK"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        sparse_unstable_port_poles(free)
        t["precondition, ARPACK"].append(time.perf_counter() - t0)
    out = {"states": {"delay-free": int(free.free.nstates), "shift registers": full.nstates},
           "median_s": {k: statistics.median(v) for k, v in t.items()},
           "response_relative_difference": err, "spectral_radius": rho}
    per = out["median_s"]
    out["response_ratio_200_frequencies"] = (200 * per["response, shift registers, per frequency"]
                                             / per["response, delay-free, 200 frequencies"])
    if dense_eig:
        t0 = time.perf_counter()
        rho_dense = float(np.max(np.abs(np.linalg.eigvals(
            np.asarray(assemble(core, *d, True).A)))))
        out["spectral radius, dense, once [s]"] = time.perf_counter() - t0
        out["spectral_radius_dense"] = rho_dense
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--dense-eig", action="store_true",
                   help="also time the dense eigenvalues of the 2,800-state model once")
    p.add_argument("--markdown", action="store_true")
    args = p.parse_args(argv)
    res = measure(args.rounds, args.dense_eig)
    if args.markdown:
        print("| step | median [s] |\n|---|---|")
        for k, v in res["median_s"].items():
            print(f"| {k} | {v:.4g} |")
        print(f"\nresponse at 200 frequencies: {res['response_ratio_200_frequencies']:.0f} x "
              f"faster; largest relative difference {res['response_relative_difference']:.2g}")
    else:
        print(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
