"""``bilateral reproduce [--out DIR] [--force] [--no-figures]``: the paper's Figs. 4-7, metrics
and ``report.md``.

Output folder, ``--force``, figures and exit status follow the policy of every command
(``docs/cli.md``); a reproduction interrupted half-way (no ``summary.json``) is rerun into the
same folder without ``--force``. On a terminal a line on stderr shows which of the four paper runs
(then the adaptation study and Fig. 5's comparison) is going and its progress; Ctrl-C keeps the runs that finished, says so in one line and exits
130.
"""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("reproduce", help="run the paper's simulations and write a report")
    p.add_argument("--out", default="results/paper", help="output folder (default results/paper)")
    p.add_argument("--force", action="store_true",
                   help="replace a reproduction the folder holds (summary.json)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.set_defaults(func=run)


def run(args) -> int:
    import sys

    from ..errors import SimulationInterrupted
    from ..report import reproduce
    from .main import EXIT_DIVERGED, EXIT_INTERRUPTED, EXIT_OK
    from .progress import Progress

    try:
        with Progress("reproduce") as progress:
            summary = reproduce(args.out, force=args.force, figures=not args.no_figures,
                                progress=progress.run)
    except SimulationInterrupted as exc:  # the runs that finished are kept
        print(f"bilateral: {exc}", file=sys.stderr)
        return EXIT_INTERRUPTED
    bad = [n for n, m in summary["scenarios"].items() if m["status"] != "ok"]
    print(f"wrote {args.out}/report.md ({len(summary['scenarios'])} scenarios"
          + (f"; diverged: {', '.join(bad)}" if bad else "") + ")")
    return EXIT_DIVERGED if bad else EXIT_OK
