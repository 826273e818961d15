"""``bilateral delay-study [NAME_OR_FILE] [--controllers LIST] [--delays LIST] [--losses LIST]
[--set KEY=VALUE] [--out DIR]``: where each controller pair breaks with delay, with and without
wave variables, and under packet loss (:mod:`bilateral.delay_study`).

Writes ``delay_study.md`` (the table it prints), ``delay_study.csv`` (every grid point),
``delay_study.png`` (errors against delay), with ``--map KEY=V1,V2`` ``delay_map.csv`` and
``delay_map.png`` (the largest stable delay against a gain) and, last, ``delay_study.json``; a folder holding
``delay_study.json`` is replaced only with ``--force`` (``docs/cli.md``).
"""

from __future__ import annotations

import json
from pathlib import Path


def _floats(text: str, option: str) -> tuple[float, ...]:
    from ..errors import ParameterError

    try:
        return tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise ParameterError(f"{option}: expected comma-separated numbers, got {text!r}") \
            from None


OUTPUTS = ("delay_study.md", "delay_study.csv", "delay_study.png", "delay_map.csv",
           "delay_map.png")
"""The files the command writes before ``delay_study.json``."""


def _interrupted() -> int:
    import sys

    from .main import EXIT_INTERRUPTED

    print("bilateral: delay study interrupted; nothing was written", file=sys.stderr)
    return EXIT_INTERRUPTED


def register(sub) -> None:
    p = sub.add_parser("delay-study", help="largest stable delay of each controller pair, with "
                       "and without wave variables and TDPA, under loss")
    p.add_argument("scenario", nargs="?", default="paper-fig4",
                   help="built-in name or .toml file (default paper-fig4)")
    p.add_argument("--controllers", default=None, metavar="LIST",
                   help="comma-separated controller kinds (default: all)")
    p.add_argument("--layers", default="none,wave,tdpa", metavar="LIST",
                   help="comma-separated layers: none (network channel), wave, tdpa (time-domain "
                        "passivity over the network channel) (default all three)")
    p.add_argument("--delays", default="0,0.01,0.02,0.05,0.1,0.2,0.5", metavar="LIST",
                   help="one-way delays of the grid [s] (default 0,0.01,0.02,0.05,0.1,0.2,0.5)")
    p.add_argument("--losses", default="0,0.05,0.2", metavar="LIST",
                   help="packet loss probabilities of the 'none' and 'tdpa' layers (default "
                        "0,0.05,0.2)")
    p.add_argument("--bisections", type=int, default=5, help="bisection steps (default 5)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario value, e.g. --set simulation.duration=10")
    p.add_argument("--map", default=None, metavar="KEY=V1,V2,...",
                   help="also a stability map: the largest stable delay of the one pair of "
                        "--controllers against the gain KEY at each value (no loss)")
    p.add_argument("--out", default=None, help="results folder (default results/delay-study)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figure")
    p.add_argument("--force", action="store_true", help="replace a delay study in --out")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..compare.scenarios import parse_controllers
    from ..delay_study import delay_study, plot_study, study_csv, study_markdown
    from ..errors import ParameterError, SimulationInterrupted
    from ..results import atomic_write_text, claim_out_dir
    from .main import EXIT_OK

    kinds = parse_controllers(args.controllers) if args.controllers else None
    gain = None
    if args.map is not None:
        key, sep, values = args.map.partition("=")
        if not sep or not key.strip():
            raise ParameterError(f"--map: expected KEY=V1,V2,..., got {args.map!r}")
        gain = (key.strip(), _floats(values, "--map"))
        if not gain[1]:
            raise ParameterError(f"--map: expected at least one value, got {args.map!r}")
        if kinds is None or len(kinds) != 1:
            raise ParameterError("--map: expected --controllers to name one controller pair "
                                 f"for the map, got {args.controllers!r}")
    if args.bisections < 0:
        raise ParameterError(f"--bisections: expected an integer >= 0, got {args.bisections}")
    try:
        rows = delay_study(args.scenario, kinds,
                           layers=tuple(v.strip() for v in args.layers.split(",") if v.strip()),
                           delays=_floats(args.delays, "--delays"),
                           losses=_floats(args.losses, "--losses"), overrides=args.overrides,
                           bisections=args.bisections)
    except SimulationInterrupted:
        return _interrupted()
    except ParameterError as exc:
        msg = str(exc)
        for key in ("delays", "losses", "layers"):
            if msg.startswith(f"{key}: "):
                raise ParameterError(f"--{msg}") from None
        raise
    layers = tuple(v.strip() for v in args.layers.split(",") if v.strip())
    grid = _floats(args.delays, "--delays")
    map_rows = None
    if gain is not None:
        from ..delay_study import stability_map

        try:
            map_rows = stability_map(args.scenario, kinds[0], gain[0], gain[1], layers=layers,
                                     delays=grid, overrides=args.overrides,
                                     bisections=args.bisections)
        except SimulationInterrupted:
            return _interrupted()
    out = claim_out_dir(args.out or Path("results") / "delay-study", "delay_study.json",
                        "a delay study", force=args.force)
    for name in OUTPUTS:  # this command's files of an earlier study
        (out / name).unlink(missing_ok=True)
    md = study_markdown(rows)
    atomic_write_text(out / "delay_study.md", md)
    atomic_write_text(out / "delay_study.csv", study_csv(rows))
    if not args.no_figures:
        import matplotlib.pyplot as plt

        fig, _ = plot_study(rows)
        fig.savefig(out / "delay_study.png", dpi=120)
        plt.close(fig)
    if map_rows is not None:
        from ..delay_study import map_markdown, plot_map

        md += "\nStability map of " + kinds[0] + ":\n\n" + map_markdown(map_rows, gain[0])
        atomic_write_text(out / "delay_study.md", md)
        atomic_write_text(out / "delay_map.csv", "gain,layer,max_stable_delay_s,"
                          "first_unstable_delay_s\n" + "".join(
                              f"{r.gain},{r.layer},{r.max_stable_delay},"
                              f"{r.first_unstable_delay}\n" for r in map_rows))
        if not args.no_figures:
            import matplotlib.pyplot as plt

            fig, _ = plot_map(map_rows, gain[0], max(grid))
            fig.savefig(out / "delay_map.png", dpi=120)
            plt.close(fig)
    summary = [{"controller": r.controller, "layer": r.layer, "loss": r.loss,
                "max_stable_delay_s": r.max_stable_delay,
                "first_unstable_delay_s": r.first_unstable_delay} for r in rows]
    atomic_write_text(out / "delay_study.json", json.dumps(
        {"scenario": str(args.scenario), "overrides": args.overrides, "rows": summary},
        indent=1) + "\n")
    print(md, end="")
    maps = "" if map_rows is None else (", delay_map.csv"
                                        + ("" if args.no_figures else ", delay_map.png"))
    print(f"wrote {out}/delay_study.md, delay_study.csv"
          + ("" if args.no_figures else ", delay_study.png") + maps + ", delay_study.json")
    return EXIT_OK
