"""``bilateral analyze NAME_OR_FILE [--out DIR] [--pose Q1,Q2,Q3] [--w-min W] [--w-max W]
[--points N] [--controllers KIND] [--sine W1,W2,...] [--delay-boundary MAX_TICKS]
[--sweep-dt DT,...] [--sweep-delay T,...] [--passive-z-width] [--set key=value ...] [--no-figures] [--force]``: the two-port analysis of a scenario's loop
linearised at an operating point (``docs/analysis.md``).

Writes ``bode_impedance.png`` (``Z_t`` against ``Z_e``), ``bode_hybrid.png`` (the entries of
``H``), ``criteria.png`` (the stability criteria against frequency) and ``analysis.json`` (the
numbers; written last, it marks a complete result), and prints the verdict table. With
``--sine`` and ``--delay-boundary`` it also simulates, and puts the simulator's numbers next to
the predictions. Exit status 0, or 2 on bad input (one line).
"""

from __future__ import annotations

import argparse
import math


FIGURES = ("bode_impedance.png", "bode_hybrid.png", "criteria.png")


def _number(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def _pose(text: str) -> tuple[float, float, float]:
    parts = text.split(",")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected three joint angles q1,q2,q3 [rad], got "
                                         f"{text!r}")
    return tuple(_number(p) for p in parts)


def _frequencies(text: str) -> tuple[float, ...]:
    values = tuple(_number(p) for p in text.split(","))
    if any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"expected frequencies > 0 [rad/s], got {text!r}")
    return values


def _positives(text: str) -> tuple[float, ...]:
    values = tuple(_number(p) for p in text.split(","))
    if any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"expected values > 0, got {text!r}")
    return values


def _nonnegatives(text: str) -> tuple[float, ...]:
    values = tuple(_number(p) for p in text.split(","))
    if any(v < 0 for v in values):
        raise argparse.ArgumentTypeError(f"expected values >= 0, got {text!r}")
    return values


def _ticks(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of ticks, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of ticks >= 1, got {text!r}")
    return v


def register(sub) -> None:
    p = sub.add_parser("analyze", help="two-port analysis of the linearised loop: hybrid "
                                       "matrix, absolute stability, transparency, Z-width")
    p.add_argument("scenario", help="built-in name (see `bilateral list`) or a .toml file")
    p.add_argument("--out", default=None, help="results folder (default: results/<name>-analysis)")
    p.add_argument("--controllers", default=None, metavar="KIND",
                   help="analyse the scenario run by another controller pair (as `bilateral "
                        "compare` does: the tables KIND does not read are dropped)")
    p.add_argument("--pose", type=_pose, default=None, metavar="Q1,Q2,Q3",
                   help="joint angles of both arms at the operating point [rad] (default: the "
                        "scenario's initial angles)")
    p.add_argument("--w-min", type=_number, default=None, help="lowest frequency [rad/s] "
                   "(default 0.1)")
    p.add_argument("--w-max", type=_number, default=None, help="highest frequency [rad/s] "
                   "(default 0.9 pi / dt)")
    p.add_argument("--points", type=int, default=200, help="frequencies, log-spaced (default 200)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario value, e.g. --set channel.delay=0.02")
    p.add_argument("--sine", type=_frequencies, default=None, metavar="W1,W2,...",
                   help="also simulate small sine drives at these frequencies [rad/s] and "
                        "compare with the linearisation")
    p.add_argument("--delay-boundary", type=_ticks, default=None, metavar="MAX_TICKS",
                   help="also find the first unstable delay (the same each way, up to "
                        "MAX_TICKS), predicted and simulated")
    p.add_argument("--boundary-duration", type=_number, default=20.0, metavar="SECONDS",
                   help="simulated time of each run of --delay-boundary (default 20 s)")
    p.add_argument("--sweep-dt", type=_positives, default=None, metavar="DT1,DT2,...",
                   help="also tabulate the Z-width for these control periods [s] ...")
    p.add_argument("--sweep-delay", type=_nonnegatives, default=None, metavar="T1,T2,...",
                   help="... and these one-way delays [s] (each a whole number of every dt; "
                        "default: the scenario's dt and delay)")
    p.add_argument("--passive-z-width", action="store_true",
                   help="also tabulate the passivity-based Z-width of a 1-DOF mass-damper "
                        "master (Colgate and Brown: b > K T / 2 + |B|) at the scenario's dt "
                        "or each --sweep-dt")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--force", action="store_true", help="replace an earlier analysis.json")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..results import atomic_write_json, claim_out_dir, remove_file
    from ..scenario import load_scenario
    from ..twoport import analyze
    from ..twoport.plots import plot_criteria, plot_hybrid, plot_impedance
    from .main import EXIT_OK

    if args.controllers:
        from ..compare.scenarios import with_controller

        scenario = with_controller(args.scenario, args.controllers, overrides=args.overrides)
    else:
        scenario = load_scenario(args.scenario, args.overrides)
    passive = None
    if args.passive_z_width:   # checked before the analysis: a planar scenario is refused
        from ..twoport.passive_zwidth import passive_z_width

        passive = passive_z_width(scenario, args.sweep_dt)
    an = analyze(scenario, pose=args.pose, w_min=args.w_min, w_max=args.w_max,
                 points=args.points)
    out = args.out or f"results/{scenario.name}-analysis"
    out = claim_out_dir(out, "analysis.json", f"the analysis of {scenario.name}",
                        force=args.force)
    for name in FIGURES:   # an earlier analysis's figures go, so that none is left stale
        remove_file(out / name)
    if not args.no_figures:
        import matplotlib.pyplot as plt

        for name, plot in zip(FIGURES, (plot_impedance, plot_hybrid, plot_criteria)):
            fig, _ = plot(an)
            fig.savefig(out / name, dpi=110)
            plt.close(fig)
    data = an.to_dict()
    rows = an.verdicts()
    if hasattr(an, "pair"):   # the 1-DOF closed form: its own checks (docs/analysis.md)
        from ..twoport.onedof_scenario import onedof_crosscheck

        sweep = args.sweep_delay or (args.sweep_dt and not args.passive_z_width)
        checks, extra = onedof_crosscheck(scenario, an, args.sine, args.delay_boundary, sweep)
        data["crosscheck"] = checks
        rows = rows + extra
    elif args.sine or args.delay_boundary:
        from ..twoport.crosscheck import crosscheck_rows

        checks, extra = crosscheck_rows(scenario, an, args.sine, args.delay_boundary,
                                        args.boundary_duration)
        data["crosscheck"] = checks
        rows = rows + extra
    if passive is not None:
        data["passive_z_width"] = passive
        for r in passive:
            rows.append((f"passive Z-width at dt = {r['dt']:g} s (b = {r['device_damping']:g} "
                         "N s/m)", f"K_max {r['k_max']:.6g} N/m (2 b / T "
                         f"{r['k_max_closed_form']:.6g})", "info"))
            rows.append((f"rigid-contact wall K = {r['wall_k']:g} N/m, B = {r['wall_b']:g} "
                         f"N s/m at dt = {r['dt']:g} s",
                         f"needs b >= K T / 2 + |B| = {r['wall_required_damping']:.6g} N s/m",
                         "passive" if r["wall_passive"] else "not passive"))
    if (args.sweep_dt or args.sweep_delay) and not hasattr(an, "pair"):
        from ..twoport.linearise import channel_delays
        from ..twoport.zwidth import z_width_sweep

        dts = args.sweep_dt or (scenario.simulation.dt,)
        delays = args.sweep_delay or (channel_delays(scenario)[0] * scenario.simulation.dt,)
        sweep = z_width_sweep(scenario, dts, delays, an.w[an.w < 0.9 * math.pi / max(dts)],
                              pose=args.pose)
        data["z_width_sweep"] = sweep
        for r in sweep:
            rows.append((f"Z-width at dt = {r['dt']:g} s, delay = {r['delay']:g} s",
                         f"{r['z_width_db_min']:.1f} dB at {r['w_at_min']:.3g} rad/s to "
                         f"{r['z_width_db_max']:.1f} dB at {r['w_at_max']:.3g} rad/s",
                         ("stable" if r["closed_loop_stable"] else "unstable")
                         + f" (spectral radius {r['closed_loop_spectral_radius']:.6f}), "
                         + ("absolutely stable" if r["absolutely_stable"]
                            else "not absolutely stable")))
    atomic_write_json(out / "analysis.json", data)
    width = max(len(r[0]) for r in rows)
    vw = max(len(r[1]) for r in rows)
    print(an.header())
    for check, value, verdict in rows:
        print(f"  {check:<{width}}  {value:<{vw}}  {verdict}")
    print(f"results in {out}")
    return EXIT_OK
