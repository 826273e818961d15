"""The cost per control tick of the time-domain passivity channel, against the ideal channel
and the same link without the layer, measured in one run.

``paper-fig4`` (20 s, 1 kHz) with each channel, the compiled loop timed alone
(``Trace.wall_time_s``), the channels alternated in rounds; each channel's median time per
tick, its ratio to the ideal channel's and its cost over it, all from the same rounds.

    python bench/tdpa.py [--rounds 11] [--markdown]
"""

from __future__ import annotations

import argparse
import json
import statistics

LINK = {"channel.delay": 0.05, "channel.profile": "sine", "channel.amplitude": 0.03,
        "channel.period": 2.0, "channel.loss": "bernoulli", "channel.loss_probability": 0.2}

CHANNELS = {
    "ideal": {},
    "network: constant 50 ms": {"channel.kind": "network", "channel.delay": 0.05},
    "tdpa: constant 50 ms": {"channel.kind": "tdpa", "channel.delay": 0.05},
    "network: 50 +- 30 ms sine, 20 % loss": {"channel.kind": "network", **LINK},
    "tdpa: 50 +- 30 ms sine, 20 % loss": {"channel.kind": "tdpa", **LINK},
    "tdpa: observers only (no controller), same link": {
        "channel.kind": "tdpa", "channel.passivity_controller": False, **LINK},
}


def per_tick(rounds: int) -> dict:
    """Every round's loop time per tick [s] of each channel."""
    import bilateral

    scen = {name: bilateral.load_scenario("paper-fig4", over or None)
            for name, over in CHANNELS.items()}
    for s in scen.values():      # compile and warm
        bilateral.simulate(s)
    times = {name: [] for name in CHANNELS}
    for _ in range(rounds):
        for name, s in scen.items():
            tr = bilateral.simulate(s)
            times[name].append(tr.wall_time_s / s.simulation.n_steps)
    return times


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=11)
    ap.add_argument("--markdown", action="store_true", help="print a table for the docs")
    args = ap.parse_args(argv)
    times = per_tick(args.rounds)
    med = {name: statistics.median(v) for name, v in times.items()}
    ideal = med["ideal"]
    if args.markdown:
        print("| channel | loop time per tick [µs] | ratio to ideal | over ideal [µs/tick] |")
        print("| --- | ---: | ---: | ---: |")
        for name, m in med.items():
            print(f"| {name} | {1e6 * m:.3f} | {m / ideal:.2f} | {1e6 * (m - ideal):+.3f} |")
    else:
        print(json.dumps({"rounds": args.rounds, "median_s_per_tick": med,
                          "ratio_to_ideal": {n: m / ideal for n, m in med.items()}}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
