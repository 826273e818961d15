"""``bilateral reproduce``: the paper's simulations (Figs. 4-7), their metrics and a report.

Everything in the report is computed here from the runs; nothing is written by hand.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .adaptation_study import adaptation_study
from .errors import ScenarioError, SimulationInterrupted
from .results import (
    atomic_write_json,
    atomic_write_text,
    claim_out_dir,
    remove_file,
    save_figure,
)
from .run_outputs import write_run

PAPER_FIGURES = (
    ("paper-fig4", "position", "fig4_position.png", "Fig. 4 — position tracking, non-passive operator"),
    ("paper-fig5", "error", "fig5_error.png", "Fig. 5 — tracking error"),
    ("paper-fig6", "velocity", "fig6_velocity.png", "Fig. 6 — velocity tracking"),
    ("paper-fig7", "position", "fig7_position.png", "Fig. 7 — non-passive operator and environment"),
)


def _fmt(v, digits=3):
    if v is None:
        return "—"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x, digits) for x in v) + "]"
    return f"{v:.{digits}g}"


def _bounded_verdict(trace) -> tuple[bool, str]:
    """Whether the tracking error stays bounded: the run completes and the error's peak in the
    second half is no larger than twice its peak in the first half."""
    if trace.status != "ok":
        return False, f"diverged at t = {trace.t_fail:.3g} s ({trace.cause})"
    e = np.linalg.norm(trace["xs"] - trace["xm"], axis=1)
    half = len(e) // 2
    first, second = e[:half].max(), e[half:].max()
    ok = second <= 2.0 * first
    return ok, (f"peak |e_s| {first:.3g} in the first half, {second:.3g} in the second half: "
                + ("bounded" if ok else "growing"))


FIGURE_FILES = tuple(f for _, _, f, _ in PAPER_FIGURES) + ("fig5_comparison.png",
                                                           "fig5_tuned_comparison.png",
                                                           "contact_comparison.png",
                                                           "delay_study.png")
"""The figures :func:`reproduce` writes at the top of its folder."""


def _own_run(folder: Path, scenario) -> bool:
    """Whether ``folder`` holds no run, or a run of ``scenario`` itself (as an interrupted
    reproduction leaves it), so that replacing it loses nothing."""
    metrics = folder / "metrics.json"
    if not metrics.exists():
        return True
    try:
        prov = json.loads(metrics.read_text(encoding="utf-8")).get("provenance")
    except (OSError, ValueError, AttributeError):
        return False
    return isinstance(prov, dict) and prov.get("scenario_sha256") == scenario.sha256()


def reproduce(out, force: bool = False, figures: bool = True, progress=None) -> dict:
    """Run the paper scenarios into ``out``; write figures, ``report.md`` and, last,
    ``summary.json``.

    ``out`` follows the policy of every command (``docs/cli.md``): a folder holding a complete
    reproduction (``summary.json``) is replaced only with ``force``; one without it (new, or a
    reproduction interrupted half-way) is taken as it is, the runs in it replaced. A run
    subfolder (``paper-fig4/`` ...) holding another scenario's result is refused without
    ``force``.

    Parameters
    ----------
    out : str or Path
        The folder.
    force : bool
        Replace a complete reproduction, and other results in the run subfolders.
    figures : bool
        Draw the figures; without them, every figure an earlier reproduction drew is removed
        and the report says the figures were not drawn.
    progress : callable, optional
        ``progress(index, count, name)`` before each paper run, returning the
        ``progress(ticks_done, ticks_total)`` of that run (as for
        :func:`bilateral.compare.compare`); called once more, ``index == count``, before the
        adaptation study and the Fig. 5 comparison (their return value unused).

    Returns
    -------
    dict
        What ``summary.json`` holds: ``scenarios`` (name -> metrics) and ``adaptation_study``.

    Raises
    ------
    ScenarioError
        ``out`` is a file, holds a complete reproduction, or a run subfolder holds another
        scenario's result, without ``force``.
    SimulationInterrupted
        Ctrl-C: the runs (and figures) that finished stay in ``out``, the run it stopped is
        written marked ``"status": "interrupted"`` (as ``bilateral run`` leaves it), and there
        is no ``summary.json``, so a rerun resumes without ``force``; the message says what was
        kept.
    OutputError
        A file or folder cannot be written.
    """
    from .plots import PLOTTERS
    from .scenario import load_scenario
    from .simulate import simulate

    scenarios = {name: load_scenario(name) for name, *_ in PAPER_FIGURES}
    out = Path(out)
    if out.is_dir() and not force and not (out / "summary.json").exists():
        for name, scenario in scenarios.items():  # refuse before anything is removed
            if not _own_run(out / name, scenario):
                raise ScenarioError(
                    f"--out {str(out)!r}: {name}/ holds another scenario's result "
                    f"(metrics.json); expected a new or empty folder, or --force to replace it")
    out = claim_out_dir(out, "summary.json", "a reproduction", force=force)
    for child in ("report.md", *FIGURE_FILES):  # no old report or figure beside new results
        remove_file(out / child)
    rows, traces = [], {}
    steps = len(PAPER_FIGURES) + 1  # the last: the adaptation study and Fig. 5's comparison
    try:
        for index, (name, kind, fig_name, caption) in enumerate(PAPER_FIGURES, 1):
            scenario = scenarios[name]
            each = progress(index, steps, name) if progress is not None else None
            try:
                trace = simulate(scenario, progress=each)
            except SimulationInterrupted as exc:  # keep its rows, marked interrupted
                write_run(out / name, exc.trace, figures=False, force=True)
                raise
            traces[name] = trace
            metrics = write_run(out / name, trace, figures=figures, force=True).to_json_dict()
            if figures:
                fig, _ = PLOTTERS[kind](trace, title=caption)
                save_figure(fig, out / fig_name)
            bounded, words = _bounded_verdict(trace)
            rows.append((name, fig_name, caption, metrics, bounded, words))

        if progress is not None:
            progress(steps, steps, "adaptation study, Fig. 5 comparison, contact, delay")
        study = adaptation_study(load_scenario("paper-fig4"))
        from .compare import fig5_comparison

        fig5 = fig5_comparison(out, figures=figures)  # against the model-based stand-in
        from .tuning.paper import tuned_baselines

        tuned = tuned_baselines(out, figures=figures)  # against baselines tuned alike
        from .contact_report import contact_section

        contact = contact_section(out, figures=figures)  # free motion, a stiff wall, release
        from .delay_report import delay_section

        delay = delay_section(out, figures=figures)  # delay and loss, and what saves the loop
    except KeyboardInterrupt as exc:  # SimulationInterrupted, or Ctrl-C between two runs
        kept = [r[0] for r in rows]
        where = (f"during {PAPER_FIGURES[len(rows)][0]}" if len(rows) < len(PAPER_FIGURES)
                 else "during the adaptation study, the Fig. 5 comparison, the contact runs or "
                      "the delay study")
        partial = getattr(exc, "trace", None) if len(rows) < len(PAPER_FIGURES) else None
        also = (f", {PAPER_FIGURES[len(rows)][0]}/ holds the rows computed (metrics.json: "
                "status interrupted)" if partial is not None else "")
        raise SimulationInterrupted(
            f"interrupted {where}; kept the {len(kept)} finished runs in {out}"
            + (f" ({', '.join(kept)}{', with their figures' if figures else ''})" if kept
               else "") + also + "; no summary.json, so a rerun resumes without --force",
            trace=partial, traces=list(traces.values())) from None

    from .stability import check_scenario

    extras = {
        "fig5": fig5,
        "stability": {name: check_scenario(load_scenario(name)) for name, *_ in PAPER_FIGURES},
    }

    lines = ["# Reproduction of the paper's simulations", "",
             "Generated by `bilateral reproduce`. Departures from the printed equations and the "
             "choices made where the paper is silent are in "
             "[the paper notes](../../docs/paper-notes.md) (`docs/paper-notes.md` in the "
             "repository).", ""]
    lines += ["## Figures", ""]
    if not figures:
        lines += ["Not drawn (`bilateral reproduce --no-figures`).", ""]
    for name, fig_name, caption, *_ in rows:
        lines += [f"### {caption}", ""]
        if figures:
            lines += [f"![{caption}]({fig_name})", ""]
        lines += [f"Scenario `{name}`: parameters in [`{name}/scenario.toml`]({name}/scenario.toml),"
                  f" full trace in [`{name}/trace.csv`]({name}/trace.csv).", ""]
    lines += ["## Parameters", "",
              "| scenario | mass error (m, s) | lambda | alpha_m | alpha_s | alpha_0 | "
              "M_dm, B_dm, K_dm | adaptation, gamma | M_ds, B_ds, K_ds | k_g, switching | dt [s] |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, *_ in rows:
        s = traces[name].scenario
        i, cm, cs = s.interaction, s.controllers.master, s.controllers.slave
        a0 = i.alpha_0
        lines.append(
            f"| {name} | {s.master.mass_error}, {s.slave.mass_error} | {i.lam} | "
            f"{i.alpha_m:g} | {i.alpha_s:g} | {a0.amplitude} sin({a0.frequency} t) | "
            f"{cm.M_d}, {cm.B_d}, {cm.K_d} | {cm.adaptation}, {cm.gamma} | "
            f"{cs.M_d}, {cs.B_d}, {cs.K_d} | {cs.k_g}, {cs.switching} | {s.simulation.dt:g} |")
    lines += ["", "Every value of every scenario: `<scenario>/scenario.toml`.", ""]
    lines += ["## Metrics", "",
              "| scenario | status | RMS e_s (x, y, phi) | RMS ‖e_s‖ xy [m] | max ‖e_s‖ xy [m] "
              "| RMS f_h - f_e | chattering [N/s] | bounded? |",
              "|---|---|---|---|---|---|---|---|"]
    for name, _, _, m, bounded, words in rows:
        lines.append(f"| {name} | {m['status']} | {_fmt(m['rms_position_error'])} | "
                     f"{_fmt(m['rms_position_error_norm'])} | {_fmt(m['max_position_error'])} | "
                     f"{_fmt(m['rms_force_error'])} | {_fmt(m['chattering_index'])} | "
                     f"{'yes' if bounded else 'NO'}: {words} |")
    lines += ["", "## The master's adaptation laws (paper-fig4)", "",
              "RMS residual of the master's target impedance, eq. (2), for t >= 5 s "
              "(zero for an exact model), and the final estimate relative to the true "
              "parameters:", "",
              "| adaptation | status | eq. (2) residual RMS [N, N, N m] | RMS ‖e_s‖ [m] | "
              "theta_hat / theta (final) |", "|---|---|---|---|---|"]
    for r in study:
        lines.append(f"| {r['adaptation']} | {r['status']} | {_fmt(r['impedance_error'])} | "
                     f"{_fmt(r['rms_position_error_norm'])} | "
                     f"{_fmt(r['theta_final_over_true'], 2)} |")
    off = next(r for r in study if r["adaptation"] == "off")
    for r in study:
        if r["adaptation"] == "off" or r["impedance_error"] is None or off["impedance_error"] is None:
            continue
        ratio = np.linalg.norm(r["impedance_error"]) / np.linalg.norm(off["impedance_error"])
        verdict = "smaller" if ratio < 1 else "larger"
        lines.append("")
        lines.append(f"- `{r['adaptation']}`: eq. (2) residual {ratio:.2f}x that of `off` "
                     f"({verdict}).")
    lines += ["", "## Fig. 5: against the model-based stand-in", "", extras["fig5"]["markdown"]]
    lines += ["", tuned["markdown"]]
    lines += ["", "## Contact: free motion, a stiff wall, release", "", contact["markdown"]]
    lines += ["", "## Delay and packet loss: where each pair breaks, and what saves it", "",
              delay["markdown"]]
    lines += ["", "## Stability conditions (Section IV)", "",
              "`bilateral check <scenario>` prints the same table; docs/stability.md explains it.",
              ""]
    for name, result in extras["stability"].items():
        lines += [f"### {name}", "", result.to_markdown(), ""]
    atomic_write_text(out / "report.md", "\n".join(lines) + "\n")
    summary = {"scenarios": {name: m for name, _, _, m, _, _ in rows},
               "adaptation_study": study,
               "tuned_baselines": {k: tuned[k] for k in ("claims", "budget", "scenarios")},
               "contact": contact["rows"], "delay_study": delay["rows"]}
    atomic_write_json(out / "summary.json", summary)
    return summary
