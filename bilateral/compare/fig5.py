"""The paper's Fig. 5 for ``bilateral reproduce``: the proposed pair against the model-based
stand-in for its references [11]/[12], on ``paper-fig5`` at the scenario's own uncertainty."""

from __future__ import annotations

from pathlib import Path

from ..results import save_figure
from .figures import plot_fig5
from .run import run_comparison
from .tables import comparison_markdown, verdicts


def fig5_comparison(out_dir, figures: bool = True) -> dict:
    """The paper's Fig. 5: ``paper-fig5``, proposed pair against the model-based stand-in.

    Runs both at the scenario's own mass uncertainty (30 %), writes ``fig5_comparison.png``
    (:func:`bilateral.compare.plot_fig5`; not with ``figures=False``) into ``out_dir`` and
    returns ``rows`` (as :func:`bilateral.compare.run_comparison`), ``verdict`` (the dict of
    :func:`bilateral.compare.verdicts`), ``figure`` (the file name, ``None`` without figures)
    and ``markdown`` (the table, the figure and the verdict in words, for ``report.md``).
    """
    from ..scenario import load_scenario

    out_dir = Path(out_dir)
    base = load_scenario("paper-fig5")
    u = float(base.master.mass_error)
    rows, traces = run_comparison(base, ("proposed", "model-based"), (u,))
    if figures:
        fig, _ = plot_fig5({k: traces[(k, u)] for k in ("proposed", "model-based")},
                           f"Fig. 5 — tracking error, proposed vs model-based stand-in "
                           f"(u = {u:g})")
        save_figure(fig, out_dir / "fig5_comparison.png")
    verdict = verdicts(rows)[0]
    if verdict["a_better"] is None:
        words = verdict["text"]
    else:
        by = {r["controller"]: r for r in rows}
        dp, dm = by["proposed"]["rms_eq6_deviation"], by["model-based"]["rms_eq6_deviation"]
        words = (f"Under {u * 100:g} % mass uncertainty the proposed controller "
                 f"{'tracks better than' if verdict['a_better'] else 'does not track better than'}"
                 f" the model-based stand-in, by {abs(1 - verdict['ratio']) * 100:.1f} %: RMS "
                 f"‖e_s‖ {verdict['rms_a']:.4g} m against {verdict['rms_b']:.4g} m (ratio "
                 f"{verdict['ratio']:.3f}). The paper's Fig. 5 claims it does.")
        if dp is not None and dm is not None and dp > 0:
            words += (f" Both errors are almost entirely the compliance that the shared slave "
                      f"target impedance, eq. (6), prescribes for the environment force; "
                      f"measured against that target (bottom panel) the proposed slave deviates "
                      f"{dp:.3g} m RMS and the model-based one {dm:.3g} m ({dm / dp:.1f} times "
                      f"more).")
    md = ("The paper compares its tracking error with its reference [12], which could not be "
          "identified; the stand-in is the model-based nonlinear impedance pair (same impedance "
          "targets, inverse dynamics on the nominal model, no adaptation, no sliding mode; "
          "`docs/baselines.md`). Reproduce with `bilateral compare paper-fig5 --controllers "
          "proposed,model-based --uncertainty 0,0.15,0.3 --out results/fig5-compare`.\n\n"
          + comparison_markdown(rows)
          + ("\n![Fig. 5 comparison](fig5_comparison.png)\n\n" if figures else "\n")
          + f"**{words}**\n")
    return {"rows": rows, "verdict": verdict, "figure": "fig5_comparison.png" if figures else None,
            "markdown": md}
