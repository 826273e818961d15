"""The cost of the master site's mapping (scaling and a clutch) per control tick, measured in
one run.

``paper-fig4`` (20 s, 1 kHz) and ``haptic3-puma560`` (10 s, the chain loop) each without
``[mapping]`` and with one (position scale 2, force scale 0.5, two clutch intervals), on the
ideal and on a delayed channel; the compiled loop is timed alone (``Trace.wall_time_s``), the
variants alternated in rounds (each compiled and run once before the first round). A
mapping's cost per tick is its median time per tick less its unmapped twin's, both from the
same rounds; the ratio is of the two medians.

    python bench/mapping.py [--rounds 7] [--markdown]
"""

from __future__ import annotations

import argparse
import statistics

import bilateral

MAPPING = {"mapping.position_scale": 2.0, "mapping.force_scale": 0.5,
           "mapping.clutch": [[2.0, 3.0], [6.0, 7.0]]}
DELAY = {"channel.kind": "delay", "channel.delay": 0.02}
CASES = {
    "paper-fig4, ideal": ("paper-fig4", {}),
    "paper-fig4, delay 20 ms": ("paper-fig4", DELAY),
    "haptic3-puma560, ideal": ("haptic3-puma560", {}),
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args(argv)
    variants = {}
    for label, (name, over) in CASES.items():
        plain = bilateral.load_scenario(name, over)
        variants[label] = (plain, plain.replace(**MAPPING))
    per_tick = {(label, m): [] for label in variants for m in (0, 1)}
    for label, pair in variants.items():      # compile and warm
        for s in pair:
            bilateral.simulate(s)
    for _ in range(args.rounds):
        for label, pair in variants.items():
            for m, s in enumerate(pair):
                tr = bilateral.simulate(s)
                per_tick[(label, m)].append(tr.wall_time_s / s.simulation.n_steps)
    rows = []
    for label in variants:
        a = statistics.median(per_tick[(label, 0)])
        b = statistics.median(per_tick[(label, 1)])
        rows.append((label, a * 1e9, b * 1e9, (b - a) * 1e9, b / a))
    head = ("case", "unmapped [ns/tick]", "mapped [ns/tick]", "cost [ns/tick]", "ratio")
    if args.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in rows:
            print(f"| {r[0]} | {r[1]:.0f} | {r[2]:.0f} | {r[3]:+.0f} | {r[4]:.3f} |")
    else:
        for r in rows:
            print(f"{r[0]:28s} {r[1]:9.0f} {r[2]:9.0f} {r[3]:+8.0f} {r[4]:7.3f}")
    print(f"(medians of {args.rounds} rounds)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
