"""``bilateral check NAME_OR_FILE [--delta 0.5] [--set key=value ...] [--simulate] [--json]``.

Prints every condition of the paper's Section IV with its value, margin and verdict, the
ultimate bound and the sliding condition; with ``--simulate`` also the checks along a simulated
trace; then what the analysis does not cover, and the verdict as the last line. Every check
either counts in the verdict or is labelled informational with its reason
(``docs/stability.md``). ``--json`` prints the same result as one JSON document instead.

Exit status 0 when every counted check holds, 1 when one fails (every failing one is named on
the last line, and in ``verdict.failing``), 2 on bad input (one line on stderr naming the option
or field as typed, nothing on stdout).
"""

from __future__ import annotations

import argparse
import json
import math

from ..errors import BilateralError
from .main import EXIT_CHECK_FAILED, EXIT_OK


def _factor(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def _validated(option: str, validator):
    """An argparse type: a finite number that ``validator(value, option)`` accepts.

    The library's validators name what they check first (``"--delta: ..."``); argparse
    prefixes ``argument --delta: `` itself, so that part is dropped.
    """
    def parse(text: str) -> float:
        value = _factor(text)
        try:
            return validator(value, option)
        except (ValueError, TypeError, BilateralError) as exc:
            raise argparse.ArgumentTypeError(str(exc).removeprefix(f"{option}: ")) from None
    return parse


def register(sub) -> None:
    from ..stability.conditions import check_delta
    from ..stability.sliding import check_factor, check_uncertainty

    p = sub.add_parser("check", help="evaluate the paper's stability conditions (Section IV)")
    p.add_argument("scenario", help="built-in name (see `bilateral list`) or a .toml file")
    p.add_argument("--delta", type=_validated("--delta", check_delta), default=0.5,
                   help="the paper's 0 < delta < 1 of the ultimate bound (default 0.5)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario value, e.g. --set controllers.master.K_d=3")
    p.add_argument("--case", choices=("auto", "passive", "non-passive"), default="auto",
                   help="which of Section IV.A / IV.B applies (default: from alpha_0)")
    p.add_argument("--uncertainty", type=_validated("--uncertainty", check_uncertainty),
                   default=None, metavar="EPS",
                   help="sliding condition over every vertex of masses x (1 +/- EPS), "
                        "0 <= EPS < 1, instead of the scenario's true plants")
    p.add_argument("--motion-factor", type=_validated("--motion-factor", check_factor),
                   default=None, metavar="F",
                   help="assumed |x|, |xd| bounds: F (>= 1) x the ideal loop's peaks "
                        "(default 1.25)")
    p.add_argument("--accel-factor", type=_validated("--accel-factor", check_factor),
                   default=None, metavar="F",
                   help="assumed |a_m|, |u0| bounds: F (>= 1) x the ideal loop's peaks "
                        "(default 2.5)")
    p.add_argument("--simulate", action="store_true",
                   help="also simulate and check the analysis along the trajectory")
    p.add_argument("--json", action="store_true",
                   help="print the whole result as one JSON document (docs/stability.md)")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..scenario import load_scenario
    from ..stability.verdict import check_report

    scenario = load_scenario(args.scenario, args.overrides)
    report = check_report(scenario, args.delta, case=args.case, uncertainty=args.uncertainty,
                          motion_factor=args.motion_factor, accel_factor=args.accel_factor,
                          simulate=args.simulate)
    status = EXIT_OK if report.holds else EXIT_CHECK_FAILED
    if args.json:
        doc = report.to_dict()
        doc["verdict"]["exit_status"] = status
        print(json.dumps(doc, indent=2, allow_nan=False))
    else:
        print(report.to_text(), end="")
    return status
