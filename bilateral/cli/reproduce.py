"""``bilateral reproduce [--out DIR]``: the paper's Figs. 4-7, metrics and ``report.md``."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("reproduce", help="run the paper's simulations and write a report")
    p.add_argument("--out", default="results/paper", help="output folder")
    p.add_argument("--force", action="store_true", help="overwrite earlier results in --out")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..report import reproduce

    summary = reproduce(args.out, force=args.force)
    bad = [n for n, m in summary["scenarios"].items() if m["status"] != "ok"]
    print(f"wrote {args.out}/report.md ({len(summary['scenarios'])} scenarios"
          + (f"; diverged: {', '.join(bad)}" if bad else "") + ")")
    return 3 if bad else 0
