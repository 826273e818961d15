"""``bilateral design --alpha-m A --alpha-s A --lambda L --delta D --uncertainty E [--out F.toml]``.

Finds impedance and switching gains that satisfy every Section IV condition with margin, trading
the ultimate bound against the tracking error (``--weight``), and writes a runnable scenario
(default ``results/<name>.toml``, ``<name>`` from ``--name``, else ``designed``). Values of
``--base`` that the design replaces are named in one warning line. Output, ``--force`` and exit
status follow the policy of every command (``docs/cli.md``).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

from .main import EXIT_OK


def _number(text: str) -> float:
    import argparse

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


OPTIONS = {"alpha_m": "--alpha-m", "alpha_s": "--alpha-s", "lambda": "--lambda",
           "delta": "--delta", "uncertainty": "--uncertainty", "alpha_0": "--alpha-0",
           "frequency": "--frequency", "weight": "--weight", "margin": "--margin"}
"""The library's name of each option's value -> the option as typed, for error messages."""


def _as_typed(exc):
    """``exc`` with its leading field name replaced by the option the user typed."""
    msg = str(exc)
    field, sep, rest = msg.partition(": ")
    if sep and field in OPTIONS:
        return type(exc)(f"{OPTIONS[field]}: {rest}")
    return exc


def _options_named(message: str) -> str:
    """A warning of :func:`~bilateral.stability.design.design_gains` with each setting named
    in parentheses, ``(alpha_0)``, replaced by the option as typed, ``(--alpha-0)``."""
    for field, option in OPTIONS.items():
        message = message.replace(f"({field})", f"({option})")
    return message


def register(sub) -> None:
    p = sub.add_parser("design", help="find gains that satisfy the paper's stability conditions")
    p.add_argument("--alpha-m", type=_number, required=True, help="operator's gain alpha_m [N s/m]")
    p.add_argument("--alpha-s", type=_number, required=True,
                   help="environment's gain alpha_s [N s/m] (< 0: non-passive)")
    p.add_argument("--lambda", dest="lam", type=_number, default=1.0,
                   help="lambda of r = xd + lambda x [1/s] (default 1)")
    p.add_argument("--delta", type=_number, default=0.5,
                   help="the paper's 0 < delta < 1 of the ultimate bound (default 0.5)")
    p.add_argument("--uncertainty", type=_number, default=0.3,
                   help="relative mass uncertainty the switching gain covers (default 0.3)")
    p.add_argument("--alpha-0", dest="alpha_0", type=_number, default=1.0,
                   help="amplitude A of the operator's force A sin(w t) on each axis [N] "
                        "(default 1; 0: passive operator)")
    p.add_argument("--frequency", type=_number, default=1.0, help="w [rad/s] (default 1)")
    p.add_argument("--weight", type=_number, default=0.5,
                   help="0: smallest ultimate bound, 1: smallest tracking error (default 0.5)")
    p.add_argument("--margin", type=_number, default=0.1,
                   help="relative margin of every condition (default 0.1)")
    p.add_argument("--base", default=None,
                   help="scenario that supplies arms, simulation and adaptation "
                        "(default paper-fig4); its values the design replaces are named in a "
                        "warning")
    p.add_argument("--name", default=None, help="name of the written scenario (default: the "
                   "stem of --out, else 'designed')")
    p.add_argument("--out", default=None, help="the scenario file to write (.toml; default "
                   "results/<name>.toml)")
    p.add_argument("--force", action="store_true", help="replace --out if it exists")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..errors import BilateralWarning, ParameterError
    from ..results import atomic_write_text
    from ..stability.design import design_gains, design_toml, pareto_lines
    from ..stability.table import verdict_line

    out = Path(args.out if args.out is not None else f"results/{args.name or 'designed'}.toml")
    if out.suffix != ".toml":
        raise ParameterError(f"--out: expected a file name ending in .toml, got {str(out)!r}")
    if out.is_dir():
        raise ParameterError(f"--out {str(out)!r}: is a folder; expected a .toml file")
    if out.exists() and not args.force:
        raise ParameterError(f"--out {str(out)!r}: exists; expected a new file, or --force to "
                             "replace it")
    if args.base is not None:  # Section IV's conditions are the planar arm's: refuse a chain
        from ..plants import build_arm
        from ..scenario import load_scenario

        build_arm(load_scenario(args.base).master)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", BilateralWarning)
        try:
            design = design_gains(args.alpha_m, args.alpha_s, args.lam, args.delta,
                                  args.uncertainty, args.alpha_0, args.frequency, args.weight,
                                  args.margin, base=args.base, name=args.name or out.stem)
        except ParameterError as exc:
            raise _as_typed(exc) from None
    for w in caught:  # again, with the options as typed, to the command's one-line handler
        warnings.warn(_options_named(str(w.message)), w.category, stacklevel=1)
    atomic_write_text(out, design_toml(design))
    c, a = design.chosen, design.analysis
    g = c.gains
    print(f"Searched {design.n_candidates} gain sets, {design.n_feasible} satisfy every "
          f"condition with margin {design.margin:g}. The trade-off (Pareto front):")
    print("\n".join(pareto_lines(design)))
    print(f"Chosen (weight {design.weight:g}): M_dm = {g.M_dm[0, 0]:.6g}, B_dm = "
          f"{g.B_dm[0, 0]:.6g}, K_dm = {g.K_dm[0, 0]:.6g}, M_ds = {g.M_ds[0, 0]:.6g}, B_ds = "
          f"{g.B_ds[0, 0]:.6g}, K_ds = {g.K_ds[0, 0]:.6g}, k_g = {design.k_g} m/s^2")
    print(f"Ultimate bound ||x_bar|| <= {a.bounds.ultimate:.4g} (paper's printed bound "
          f"{a.bounds.paper:.4g}), ideal-loop tracking peak ||e_s|| = {c.tracking:.4g} m")
    print(f"Check with the +/- {design.uncertainty:g} mass box: {verdict_line(a)}")
    print(f"Wrote {out}; check it with `bilateral check {out}`.")
    return EXIT_OK
