"""``bilateral check NAME_OR_FILE [--delta 0.5] [--set key=value ...]``: Section IV's conditions.

Prints every condition with its value, margin and verdict, the ultimate bound and the sliding
condition; exit status 0 when every applicable condition holds, 1 when one fails (named on the
last line), 2 on bad input. ``--simulate`` also runs the scenario and compares the bounds with
the simulated ``||x_bar||`` (informational: it does not change the exit status).
"""

from __future__ import annotations

import math

from .main import EXIT_CHECK_FAILED, EXIT_OK


def _factor(text: str) -> float:
    import argparse

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def register(sub) -> None:
    p = sub.add_parser("check", help="evaluate the paper's stability conditions (Section IV)")
    p.add_argument("scenario", help="built-in name (see `bilateral list`) or a .toml file")
    p.add_argument("--delta", type=_factor, default=0.5,
                   help="the paper's 0 < delta < 1 of the ultimate bound (default 0.5)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario value, e.g. --set controllers.master.K_d=3")
    p.add_argument("--case", choices=("auto", "passive", "non-passive"), default="auto",
                   help="which of Section IV.A / IV.B applies (default: from alpha_0)")
    p.add_argument("--uncertainty", type=_factor, default=None, metavar="EPS",
                   help="sliding condition over every vertex of masses x (1 +/- EPS) instead "
                        "of the scenario's true plants")
    p.add_argument("--motion-factor", type=_factor, default=None, metavar="F",
                   help="assumed |x|, |xd| bounds: F x the ideal loop's peaks (default 1.25)")
    p.add_argument("--accel-factor", type=_factor, default=None, metavar="F",
                   help="assumed |a_m|, |u0| bounds: F x the ideal loop's peaks (default 2.5)")
    p.add_argument("--simulate", action="store_true",
                   help="also simulate and compare the bounds with the trajectory")
    p.set_defaults(func=run)


def _simulation_lines(scenario, analysis) -> list[str]:
    from ..simulate import simulate
    from ..stability.sliding import sliding_along_trace
    from ..stability.storage import measure_bound
    from ..stability.table import fmt_number as num
    from ..stability.table import fmt_vector as vec

    trace = simulate(scenario)
    m = measure_bound(trace, analysis, scenario)
    r = m.ratios
    lines = [f"Simulation ({scenario.simulation.duration:g} s, status {trace.status}), "
             f"after the transient (t >= {m.t_after:.3g} s):"]
    if trace.status != "ok":
        lines.append(f"  diverged at t = {trace.t_fail:.6g} s: {trace.cause} (rows after the "
                     "failure are missing: nan)")
    lines.append(f"  max ||x_bar|| = {num(m.max_xbar)} (whole run {num(m.max_xbar_all)}; "
                 f"ideal loop's steady-state peak {num(m.ideal_peak)})")
    lines.append(f"  max ||x_bar|| / bound: paper {num(r['paper'])}, decrease radius "
                 f"{num(r['decrease_radius'])}, radius {num(r['radius'])}, ultimate "
                 f"{num(r['ultimate'])}  (> 1: violated by that factor)")
    d = m.decrease
    if d.n_outside:
        lines.append(f"  Vdot < 0 outside the decrease radius: {d.n_decreasing} of "
                     f"{d.n_outside} rows ({100 * d.fraction:.3g} %), largest Vdot there "
                     f"{num(d.worst_vdot)}")
    else:
        lines.append("  Vdot < 0 outside the decrease radius: not exercised (the trajectory "
                     "stays inside it)")
    if trace.n_rows:
        ts = sliding_along_trace(trace, scenario)
        lines.append(f"  sliding along the trace: max |d_i(t)| = {vec(abs(ts.d).max(axis=0))} "
                     f"m/s^2, margin {num(ts.margin)} m/s^2 ({'holds' if ts.holds else 'FAILS'})")
        if analysis.sliding is not None:
            sb = analysis.sliding.signal_bounds
            worst = {k: float((ts.peaks[k] / getattr(sb, k)).max()) for k in ts.peaks}
            lines.append("  measured peak / assumed bound: " + ", ".join(
                f"{k} {num(v)}" for k, v in worst.items()))
    return lines


def run(args) -> int:
    from ..scenario import load_scenario
    from ..stability.conditions import check_scenario

    scenario = load_scenario(args.scenario, args.overrides)
    kwargs = {"uncertainty": args.uncertainty, "motion_factor": args.motion_factor,
              "accel_factor": args.accel_factor}
    analysis = check_scenario(scenario, args.delta, case=args.case, **kwargs)
    text = analysis.to_text(f"bilateral check {scenario.name}: the paper's Section IV")
    if args.simulate:
        body, verdict = text.rstrip("\n").rsplit("\n", 1)
        sim = "\n".join(_simulation_lines(scenario, analysis))
        text = f"{body.rstrip()}\n\n{sim}\n\n{verdict}\n"
    print(text, end="")
    return EXIT_OK if analysis.holds else EXIT_CHECK_FAILED
