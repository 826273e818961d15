"""Writing a comparison's results folder: :func:`compare`.

The files are listed in :mod:`bilateral.compare`; ``comparison.json`` is written last, so a
folder where it exists holds a complete comparison.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

from ..errors import ScenarioError, SimulationInterrupted
from ..metrics import provenance
from ..results import (
    _read_json_dict,
    atomic_write_json,
    atomic_write_text,
    claim_out_dir,
    remove_file,
    save_figure,
)
from ..task_axes import task_axes
from .figures import plot_overlay
from .measure import METRICS
from .run import iter_runs
from .scenarios import DEFAULT_UNCERTAINTIES, plan_comparison, replaced_message
from .tables import comparison_csv, comparison_markdown, verdicts


def _level_tag(u: float) -> str:
    return f"u{u:.2f}".replace("-", "m")


def _check_tags(levels) -> None:
    """Two levels whose file names would be the same (they agree to two decimals) are an error."""
    seen = {}
    for u in levels:
        other = seen.setdefault(_level_tag(u), u)
        if other != u:
            raise ScenarioError(f"--uncertainty: levels {other:.15g} and {u:.15g} would share the "
                                f"files *_{_level_tag(u)}; expected levels that differ in the "
                                f"first two decimals")


_OWN_NAMES = re.compile(r"comparison\.(?:csv|md)|(?:tracking|force)_error_um?\d+\.\d\d\.png"
                        r"|scenarios/[^/]+_um?\d+\.\d\d\.toml")
"""Every name (relative to the folder) that :func:`compare` gives a file, but
``comparison.json``."""


def _clear_outputs(out: Path, listed) -> list[str]:
    """Remove every file an earlier comparison left in ``out``: those its ``comparison.json``
    listed (``listed``), and any named as :func:`compare` names its files (so that the figures
    of an interrupted comparison go too). Returns the names removed."""
    present = {p.relative_to(out).as_posix() for p in (*out.glob("*"), *out.glob("scenarios/*"))
               if p.is_file()}
    stale = sorted(n for n in present if _OWN_NAMES.fullmatch(n) or n in listed)
    for name in stale:
        remove_file(out / name)
    return stale


def _config_hash(scenarios: dict, kinds, levels) -> str:
    text = json.dumps({"runs": {f"{k}@{u!r}": s.sha256() for (k, u), s in scenarios.items()},
                       "kinds": list(kinds), "levels": list(levels)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _level_figures(out: Path, name: str, u: float, group: dict) -> list[str]:
    """The overlay figures of level ``u`` (``group``: kind -> trace); their file names."""
    names = []
    for signal, stem, what in (("error", "tracking_error", "Tracking error"),
                               ("force", "force_error", "Force error")):
        fig, _ = plot_overlay(group, signal, f"{what} — {name}, mass uncertainty u = {u:g}")
        path = out / f"{stem}_{_level_tag(u)}.png"
        save_figure(fig, path)
        names.append(path.name)
    return names


def _header(name, kinds, levels, unused, replaced) -> str:
    units = ", ".join(f"{n} [{unit}]" for n, unit, _ in METRICS if unit)
    header = (f"# Comparison on `{name}`\n\nControllers: {', '.join(kinds)}. Uncertainty levels: "
              f"{', '.join(f'{u:g}' for u in levels)}. Units: {units}.\n\n")
    if unused:
        header += ("Given in the scenario but read by none of these controllers (ignored): "
                   + ", ".join(f"`{k}`" for k in unused) + ".\n\n")
    if replaced:
        header += f"{replaced_message(replaced, levels)}.\n\n"
    return header


def _interrupted(out: Path, header, rows, traces, pictures, kinds, levels,
                 partial, axes) -> SimulationInterrupted:
    """Write the tables of the runs that finished (no ``comparison.json``) and the exception
    that says what was kept."""
    count = len(kinds) * len(levels)
    kept = []
    if rows:
        atomic_write_text(out / "comparison.csv", comparison_csv(rows))
        atomic_write_text(out / "comparison.md", header + f"Interrupted: {len(rows)} of "
                          f"{count} runs finished; these are their rows.\n\n"
                          + comparison_markdown(rows, axes))
        kept = ["comparison.csv", "comparison.md", "scenarios/"]
    if pictures:
        done = sorted({u for (_, u) in traces if all((j, u) in traces for j in kinds)})
        kept.append(f"figures for u = {', '.join(f'{u:g}' for u in done)}")
    at = ""
    if len(rows) < count:
        k, u = [(k, u) for u in levels for k in kinds][len(rows)]
        at = f" during {k} at u = {u:g} (run {len(rows) + 1} of {count})"
    what = f": {', '.join(kept)}" if kept else ""
    message = (f"interrupted{at}; kept the {len(rows)} finished runs in {out}{what}; no "
               "comparison.json, so a rerun replaces them")
    return SimulationInterrupted(message, trace=partial, traces=list(traces.values()))


def compare(source, controllers=None, uncertainties=DEFAULT_UNCERTAINTIES, out=None,
            overrides=None, figures: bool = True, force: bool = False, progress=None) -> dict:
    """Run :func:`bilateral.compare.run_comparison` and write its results into ``out`` (see
    :mod:`bilateral.compare`).

    A folder that holds a comparison (``comparison.json``) is replaced only with ``force``
    (``docs/cli.md``). Before the runs, every file an earlier comparison wrote into ``out`` is
    removed, ``comparison.json`` first (as ``bilateral run`` clears its folder): the figures of
    an earlier comparison never stay beside a run with ``figures=False``, nor its tables and
    scenarios beside one with other controllers or levels. Other files are left alone.

    Parameters
    ----------
    source : Scenario, dict, str or Path
        The scenario (a built-in name or a TOML file).
    controllers : str or sequence of str, optional
        Controller kinds, e.g. ``"proposed,model-based"``; default every kind.
    uncertainties : str or sequence of float
        Mass uncertainty levels ``u`` [-].
    out : str or Path
        Results folder.
    overrides : dict or list of str, optional
        ``key=value`` overrides of the scenario.
    figures : bool
        Write the overlay figures.
    force : bool
        Replace a comparison that ``out`` holds.
    progress : callable, optional
        ``progress(index, count, name)`` before each run, returning the
        ``progress(ticks_done, ticks_total)`` of that run (:func:`bilateral.compare.iter_runs`).

    Returns
    -------
    dict
        ``rows``, ``verdicts``, ``markdown``, ``unused_parameters``, ``replaced_mass_error``
        (the scenario's own mass errors that the levels replace: dotted key -> value),
        ``files`` (relative to ``out``), ``config_sha256``, ``provenance`` and ``out``.

    Warns
    -----
    BilateralWarning
        The levels replace a ``mass_error`` the scenario sets (other than 0), naming it.

    Raises
    ------
    ScenarioError
        Bad controller names, uncertainty levels (or two that agree to two decimals, which
        would share their files) or scenario; ``out`` holding a comparison without ``force``.
    SimulationInterrupted
        Ctrl-C: the runs that finished are kept in ``out`` (their scenarios, the figures of
        every level whose runs all finished, ``comparison.csv`` and ``comparison.md`` of their
        rows), without ``comparison.json``, so the folder is half-written and a rerun replaces
        it; the message says what was kept, ``traces`` holds the finished runs.
    OutputError
        A file or folder cannot be written (the message names it).
    """
    plan = plan_comparison(source, controllers, uncertainties, overrides, stacklevel=3)
    kinds, levels, scenarios, data, unused = (plan.kinds, plan.levels, plan.scenarios,
                                              plan.data, plan.unused)
    _check_tags(levels)
    digest = _config_hash(scenarios, kinds, levels)
    out = Path(out if out is not None else f"results/compare-{data.get('name', 'custom')}")
    done = out / "comparison.json"
    listed = set()
    if done.is_file():
        old = _read_json_dict(done) or {}
        if isinstance(old.get("files"), list):
            listed = {n for n in old["files"] if isinstance(n, str)}
    # a complete comparison is replaced only with force; comparison.json goes first, so until
    # the new comparison completes the folder holds no complete one
    out = claim_out_dir(out, "comparison.json", "a comparison", force=force)
    _clear_outputs(out, listed)  # no figure or table of an earlier comparison beside this one

    name = data.get("name", "custom")
    header = _header(name, kinds, levels, unused, plan.replaced)
    rows, traces, tomls, pictures = [], {}, [], []
    try:
        for k, u, trace, row in iter_runs(scenarios, kinds, levels, progress):
            traces[(k, u)] = trace
            rows.append(row)
            path = out / "scenarios" / f"{k}_{_level_tag(u)}.toml"
            atomic_write_text(path, scenarios[(k, u)].to_toml())
            tomls.append(str(path.relative_to(out)))
            if figures and k == kinds[-1]:  # every run of this level done: its figures
                pictures += _level_figures(out, name, u, {j: traces[(j, u)] for j in kinds})
    except KeyboardInterrupt as exc:  # SimulationInterrupted, or Ctrl-C between two runs
        raise _interrupted(out, header, rows, traces, pictures, kinds, levels,
                           getattr(exc, "trace", None),
                           task_axes(next(iter(scenarios.values())))) from None
    files = tomls + pictures
    markdown = comparison_markdown(rows, task_axes(next(iter(scenarios.values()))))
    atomic_write_text(out / "comparison.csv", comparison_csv(rows))
    atomic_write_text(out / "comparison.md", header + markdown)
    files += ["comparison.csv", "comparison.md"]
    first = next(iter(scenarios.values()))
    result = {"rows": rows, "verdicts": verdicts(rows), "markdown": markdown,
              "unused_parameters": unused, "replaced_mass_error": plan.replaced,
              "files": files, "config_sha256": digest,
              "provenance": provenance(first)}
    atomic_write_json(done, {k: v for k, v in result.items() if k != "markdown"})
    result["out"] = str(out)
    return result
