"""``bilateral run NAME_OR_FILE [--out DIR] [--set key=value ...] [--format FMT,...]``: simulate
one scenario and write its results.

Output folder, ``--force``, figures and exit status follow the policy of every command
(``docs/cli.md``)."""

from __future__ import annotations

import sys


def register(sub) -> None:
    p = sub.add_parser("run", help="simulate one scenario and write its results")
    p.add_argument("scenario", help="built-in name (see `bilateral list`) or a .toml file")
    p.add_argument("--out", default=None, help="results folder (default: results/<name>)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario value, e.g. --set simulation.dt=5e-4")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--format", dest="formats", action="append", default=None,
                   metavar="FMT[,FMT...]",
                   help="trace file format: csv, parquet, npz, mat (repeatable or a comma "
                        "list; default csv)")
    p.add_argument("--no-trace", action="store_true",
                   help="write no trace file (metrics.json, scenario.toml and figures still)")
    p.add_argument("--force", action="store_true",
                   help="replace a result the results folder holds (metrics.json)")
    p.add_argument("--resolved", action="store_true",
                   help="print the fully resolved scenario (TOML) and exit without running")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..errors import ScenarioError, SimulationInterrupted
    from .progress import Progress
    from ..run_outputs import write_run
    from ..scenario import load_scenario
    from ..simulate import simulate
    from ..trace_io import parse_formats

    if args.no_trace and args.formats:
        raise ScenarioError(f"--no-trace: given with --format {','.join(args.formats)}; "
                            "expected one of them")
    formats = () if args.no_trace else parse_formats(args.formats, "--format")
    scenario = load_scenario(args.scenario, args.overrides)
    if args.resolved:
        sys.stdout.write(scenario.to_toml())
        return 0
    from ..results import prepare_out_dir
    from .main import EXIT_DIVERGED, EXIT_OK

    out = args.out or f"results/{scenario.name}"
    prepare_out_dir(out, scenario, force=args.force)  # refuse early, before simulating
    try:
        with Progress(scenario.name) as progress:
            trace = simulate(scenario, progress=progress)
    except SimulationInterrupted as exc:
        # keep what was computed, marked interrupted (no figures: stop at once)
        write_run(out, exc.trace, figures=False, force=True, formats=formats)
        print(f"bilateral: interrupted at t = {exc.time:.6g} s; the {exc.trace.n_rows} rows "
              f"computed are in {out} (metrics.json: status interrupted)", file=sys.stderr)
        return 130
    metrics = write_run(out, trace, figures=not args.no_figures, force=True, formats=formats)
    if trace.status != "ok":
        print(f"bilateral: simulation failed at t = {trace.t_fail:.6g} s: {trace.cause}; "
              f"last good state q_m = {[round(float(v), 6) for v in trace.last_state[0:3]]}, "
              f"q_s = {[round(float(v), 6) for v in trace.last_state[6:9]]}; partial results in {out} "
              "(metrics.json: status diverged)", file=sys.stderr)
        return EXIT_DIVERGED
    e = metrics["rms_position_error"]
    print(f"{scenario.name}: ok, {metrics['steps']} steps, rms position error "
          f"[{', '.join(f'{v:.3g}' for v in e)}], results in {out}")
    if "transparency" in metrics:   # a contact environment (docs/contact.md)
        from ..contact.transparency import transparency_line

        print(f"{scenario.name}: {transparency_line(metrics['transparency'])}")
    return EXIT_OK
