"""Controllers side by side: every listed pair on one scenario, at several mass uncertainties.

:func:`compare` runs each controller kind (``[controllers] kind``, see
``bilateral list --parts``) on the same arms, operator, environment and channel,
at each uncertainty level ``u`` (both true plants ``nominal masses * (1 + u)``), and writes

- ``comparison.csv``: ``controller, uncertainty``, then the metrics of :data:`METRICS`;
- ``comparison.md``: the same as a markdown table, with the verdicts in words;
- ``tracking_error_u<u>.png`` and ``force_error_u<u>.png``: overlays of ``||e_s||`` and
  ``||f_h - f_e||`` over time, one figure per uncertainty level (the paper's Fig. 5
  arrangement);
- ``scenarios/<controller>_u<u>.toml``: the resolved scenario of every run;
- ``comparison.json``: everything above plus provenance, written last (a folder whose
  ``comparison.json`` exists holds a complete comparison).

:func:`fig5_comparison` is the paper's Fig. 5: ``paper-fig5`` with the proposed pair against
the model-based stand-in for its references [11]/[12], at the scenario's own uncertainty.
"""

from __future__ import annotations

import copy
import csv
import hashlib
import io
import json
import math
from pathlib import Path

import numpy as np

from .errors import ScenarioError
from .metrics import compute_metrics, provenance
from .results import atomic_write_json, atomic_write_text, save_figure
from .controllers.registry import CONTROLLER_TABLES
from .scenario import (
    ControllersSpec,
    controller_kinds,
    Scenario,
    _read_source,
    _set_dotted,
    parse_overrides,
    validate_scenario,
)

DEFAULT_UNCERTAINTIES = (0.0, 0.15, 0.3)

METRICS = (
    ("status", "", "ok or diverged"),
    ("t_fail", "s", "time of the numerical failure (empty if none)"),
    ("rms_position_error", "m", "RMS of ||e_s|| over x, y (e_s = x_s - x_m)"),
    ("max_position_error", "m", "peak of ||e_s|| over x, y"),
    ("rms_orientation_error", "rad", "RMS of e_s along phi"),
    ("rms_force_error", "N", "RMS of ||f_h - f_e|| over F_x, F_y"),
    ("rms_master_effort", "N", "RMS of ||f_m|| (all three axes; N and N m summed)"),
    ("rms_slave_effort", "N", "RMS of ||f_s|| (all three axes)"),
    ("chattering_index", "N/s", "total variation of f_s per second, summed over axes"),
    ("rms_eq6_deviation", "m", "RMS of ||e_s - e_6|| over x, y, e_6 the response of the slave "
     "target impedance (eq. 6) to the logged f_e (proposed and model-based only)"),
)
"""Columns after ``controller, uncertainty``: name, unit, meaning."""

# ------------------------------------------------------------------ inputs

def parse_controllers(value) -> tuple[str, ...]:
    """``"proposed,model-based"`` (or a list) as a tuple of known controller kinds.

    Raises
    ------
    ScenarioError
        An unknown or repeated name, or an empty list; the message lists the valid names.
    """
    if value is None:
        return controller_kinds()
    names = [v.strip() for v in value.split(",")] if isinstance(value, str) else list(value)
    names = [n for n in names if n]
    if not names:
        raise ScenarioError(f"--controllers: expected a comma-separated list of "
                            f"{', '.join(controller_kinds())}, got nothing")
    for n in names:
        if n not in controller_kinds():
            raise ScenarioError(f"--controllers: unknown controller {n!r}; expected one of "
                                f"{', '.join(controller_kinds())}")
    if len(set(names)) != len(names):
        raise ScenarioError(f"--controllers: expected each controller once, got {names}")
    return tuple(names)


def parse_uncertainties(value) -> tuple[float, ...]:
    """``"0,0.15,0.3"`` (or a list of numbers) as a tuple of mass errors, each finite and > -1.

    Raises
    ------
    ScenarioError
        A value that is not a number, not finite, <= -1, repeated, or an empty list.
    """
    items = [v.strip() for v in value.split(",")] if isinstance(value, str) else list(value)
    out = []
    for item in items:
        if isinstance(item, str) and not item:
            continue
        try:
            u = float(item)
        except (TypeError, ValueError):
            raise ScenarioError(f"--uncertainty: expected numbers such as 0,0.15,0.3, got "
                                f"{item!r}") from None
        if not math.isfinite(u) or u <= -1.0:
            raise ScenarioError(f"--uncertainty: expected finite values > -1 (true masses = "
                                f"nominal (1 + u)), got {u}")
        out.append(u)
    if not out:
        raise ScenarioError("--uncertainty: expected at least one value, got nothing")
    if len(set(out)) != len(out):
        raise ScenarioError(f"--uncertainty: expected each level once, got {out}")
    return tuple(out)


def _raw_data(source, overrides) -> dict:
    if isinstance(source, Scenario):
        data = source.resolved()
    elif isinstance(source, dict):
        data = copy.deepcopy(source)
    else:
        data, _ = _read_source(source)
    for key, value in parse_overrides(overrides).items():
        _set_dotted(data, key, value)
    return data


def _strip_for(data: dict, kind: str) -> dict:
    """A copy of ``data`` with ``controllers.kind = kind`` and only the tables it reads."""
    out = copy.deepcopy(data)
    ctrl = out.setdefault("controllers", {})
    if not isinstance(ctrl, dict):
        raise ScenarioError("controllers: expected a table")
    ctrl["kind"] = kind
    reads = ControllersSpec.reads(kind)
    for table in CONTROLLER_TABLES.names():
        if table not in ctrl:
            continue
        if table not in reads:
            del ctrl[table]
        elif reads[table] is not None and isinstance(ctrl[table], dict):
            ctrl[table] = {k: v for k, v in ctrl[table].items() if k in reads[table]}
    return out


def _check_tables(data: dict, kinds) -> list[str]:
    """Validate every controller table given (unknown keys and bad values are errors even for a
    controller not compared); return the dotted keys no compared controller reads."""
    ctrl = data.get("controllers") or {}
    if not isinstance(ctrl, dict):
        return []
    unused = []
    for table in CONTROLLER_TABLES.names():
        if table not in ctrl:
            continue
        given = ctrl[table]
        owner = next(k for k in controller_kinds() if ControllersSpec.reads(k).get(table, 0) is None)
        validate_scenario({"controllers": {"kind": owner, table: copy.deepcopy(given)}})
        for key in given:
            if not any(table in ControllersSpec.reads(k) and (
                    ControllersSpec.reads(k)[table] is None
                    or key in ControllersSpec.reads(k)[table]) for k in kinds):
                unused.append(f"controllers.{table}.{key}")
    return unused


def with_controller(source, kind: str, uncertainty: float | None = None,
                    overrides=None) -> Scenario:
    """The scenario ``source`` run by controller ``kind``, optionally at a mass uncertainty.

    The controller tables that ``kind`` does not read are dropped (``kind = "model-based"``
    keeps the impedance targets ``M_d, B_d, K_d`` of ``[controllers.master]`` and
    ``[controllers.slave]``); with ``uncertainty = u`` both true plants get
    ``mass_error = u``.

    Parameters
    ----------
    source : Scenario, dict, str or Path
        A scenario, its data, a built-in name or a TOML file.
    kind : str
        A registered controller pair (``bilateral list --parts``).
    uncertainty : float, optional
        Mass error ``u`` of both true plants [-] (true masses = nominal * (1 + u)).
    overrides : dict or list of str, optional
        Dotted keys applied before the controller is selected.

    Raises
    ------
    ScenarioError
        Unknown kind, an invalid scenario, or ``true_masses`` set together with an uncertainty.
    """
    parse_controllers([kind])
    data = _strip_for(_raw_data(source, overrides), kind)
    if uncertainty is not None:
        for side in ("master", "slave"):
            arm = data.get(side) or {}
            if isinstance(arm, dict) and arm.get("true_masses") is not None:
                raise ScenarioError(f"{side}.true_masses: is set, and overrides the uncertainty "
                                    f"level (mass_error); expected one of the two")
            _set_dotted(data, f"{side}.mass_error", float(uncertainty))
    return validate_scenario(data)


# ------------------------------------------------------------------ measuring

def target_error_response(trace, M_d, B_d, K_d) -> np.ndarray:
    """The error ``e_6`` that the slave target impedance (eq. 6) prescribes for the logged
    ``f_e``, shape (n_rows, 3) [m, m, rad].

    Solves ``M_d edd + B_d ed + K_d e = -f_e(t)`` from the logged ``e_s(0)``, ``ed_s(0)``, with
    ``f_e`` linear between rows (first-order hold, discretised exactly by a matrix exponential).

    Parameters
    ----------
    trace : Trace
        A run with at least one row, evenly spaced in time.
    M_d, B_d, K_d : array-like, shape (3, 3)
        Target inertia [kg], damping [N s/m], stiffness [N/m].
    """
    from scipy.linalg import expm

    md_inv = np.linalg.inv(np.asarray(M_d, float))
    A = np.zeros((6, 6))
    A[:3, 3:] = np.eye(3)
    A[3:, :3] = -md_inv @ np.asarray(K_d, float)
    A[3:, 3:] = -md_inv @ np.asarray(B_d, float)
    Bm = np.zeros((6, 3))
    Bm[3:, :] = -md_inv
    fe = trace["fe"]
    n = trace.n_rows
    out = np.empty((n, 3))
    if n == 0:
        return out
    z = np.concatenate([trace["xs"][0] - trace["xm"][0], trace["vs"][0] - trace["vm"][0]])
    out[0] = z[:3]
    if n == 1:
        return out
    h = float(trace.t[1] - trace.t[0])
    big = np.zeros((12, 12))
    big[:6, :6] = A * h
    big[:6, 6:9] = Bm * h
    big[6:9, 9:12] = np.eye(3)  # input slope per step
    phi = expm(big)
    a11, a12, a13 = phi[:6, :6], phi[:6, 6:9], phi[:6, 9:12]
    for k in range(n - 1):
        z = a11 @ z + a12 @ fe[k] + a13 @ (fe[k + 1] - fe[k])
        out[k + 1] = z[:3]
    return out


def comparison_metrics(trace) -> dict:
    """The :data:`METRICS` of one run (``None`` where undefined), from its trace."""
    from .validation import as_matrix3

    m = compute_metrics(trace)
    e = trace["xs"] - trace["xm"]
    ef = trace["fh"][:, :2] - trace["fe"][:, :2]
    n = trace.n_rows

    def finite(v):
        return None if v is None or not np.isfinite(v) else float(v)

    out = {
        "status": trace.status,
        "t_fail": m["t_fail"],
        "rms_position_error": finite(m["rms_position_error_norm"]),
        "max_position_error": finite(m["max_position_error"]),
        "rms_orientation_error": finite(float(np.sqrt(np.mean(e[:, 2] ** 2)))) if n else None,
        "rms_force_error": finite(float(np.sqrt(np.mean(np.sum(ef**2, axis=1))))) if n else None,
        "rms_master_effort": finite(m["rms_master_effort"]),
        "rms_slave_effort": finite(m["rms_slave_effort"]),
        "chattering_index": finite(m["chattering_index"]),
        "rms_eq6_deviation": None,
    }
    sc = trace.scenario
    if n and sc is not None and sc.controllers.kind in ("proposed", "model-based"):
        ss = sc.controllers.slave
        e6 = target_error_response(trace, as_matrix3("M_d", ss.M_d), as_matrix3("B_d", ss.B_d),
                                   as_matrix3("K_d", ss.K_d))
        d = e[:, :2] - e6[:, :2]
        out["rms_eq6_deviation"] = finite(float(np.sqrt(np.mean(np.sum(d**2, axis=1)))))
    return out


def _prepare(source, controllers, uncertainties, overrides):
    kinds = parse_controllers(controllers)
    levels = parse_uncertainties(uncertainties)
    data = _raw_data(source, overrides)
    unused = _check_tables(data, kinds)
    scenarios = {(k, u): with_controller(data, k, u) for u in levels for k in kinds}
    return kinds, levels, data, unused, scenarios


def _run(scenarios, kinds, levels):
    from .simulate import simulate

    rows, traces = [], {}
    for u in levels:
        for k in kinds:
            trace = simulate(scenarios[(k, u)])
            traces[(k, u)] = trace
            rows.append({"controller": k, "uncertainty": u, **comparison_metrics(trace)})
    return rows, traces


def run_comparison(source, controllers=None, uncertainties=DEFAULT_UNCERTAINTIES,
                   overrides=None) -> tuple[list[dict], dict]:
    """Simulate every controller at every uncertainty level; nothing is written.

    Parameters are those of :func:`compare`.

    Returns
    -------
    rows : list of dict
        One per (uncertainty, controller), levels outermost: ``controller``, ``uncertainty``
        and the :data:`METRICS`.
    traces : dict
        ``(controller, uncertainty) -> Trace``.
    """
    kinds, levels, _, _, scenarios = _prepare(source, controllers, uncertainties, overrides)
    return _run(scenarios, kinds, levels)


# ------------------------------------------------------------------ writing

def _fmt(v, digits=4) -> str:
    if v is None:
        return "—"
    if isinstance(v, str):
        return v
    return f"{v:.{digits}g}"


def comparison_csv(rows) -> str:
    """``comparison.csv`` text: header ``controller, uncertainty, <metrics>``, full precision."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    names = [m[0] for m in METRICS]
    w.writerow(["controller", "uncertainty", *names])
    for r in rows:
        w.writerow([r["controller"], repr(float(r["uncertainty"]))]
                   + ["" if r[n] is None else (r[n] if isinstance(r[n], str) else repr(r[n]))
                      for n in names])
    return buf.getvalue()


def verdicts(rows, a: str = "proposed", b: str = "model-based") -> list[dict]:
    """Per uncertainty level, whether ``a`` tracks better than ``b`` (smaller RMS ``||e_s||``).

    Returns one dict per level where both ran: ``uncertainty``, ``rms_a``, ``rms_b``,
    ``ratio = rms_a / rms_b``, ``a_better`` (bool, ``None`` if either diverged) and ``text``.
    """
    by = {(r["controller"], r["uncertainty"]): r for r in rows}
    out = []
    for u in sorted({r["uncertainty"] for r in rows}):
        ra, rb = by.get((a, u)), by.get((b, u))
        if ra is None or rb is None:
            continue
        ea, eb = ra["rms_position_error"], rb["rms_position_error"]
        if ra["status"] != "ok" or rb["status"] != "ok" or ea is None or eb is None or eb == 0:
            bad = [r["controller"] for r in (ra, rb) if r["status"] != "ok"]
            out.append({"uncertainty": u, "rms_a": ea, "rms_b": eb, "ratio": None,
                        "a_better": None,
                        "text": f"u = {u:g}: no verdict ({', '.join(bad) or 'a run'} diverged)"})
            continue
        ratio = ea / eb
        better = ea < eb
        text = (f"u = {u:g}: `{a}` RMS ‖e_s‖ = {ea:.4g} m, `{b}` {eb:.4g} m: `{a}` tracks "
                f"{'better' if better else 'worse' if ea > eb else 'the same'} "
                f"(ratio {ratio:.3f}, {abs(1 - ratio) * 100:.1f} % "
                f"{'smaller' if better else 'larger'}).")
        out.append({"uncertainty": u, "rms_a": ea, "rms_b": eb, "ratio": ratio,
                    "a_better": bool(better), "text": text})
    return out


def comparison_markdown(rows) -> str:
    """The markdown table of ``rows`` (one line per controller and level) and the verdicts."""
    head = ["controller", "u", "status", "RMS ‖e_s‖ xy [m]", "peak ‖e_s‖ xy [m]",
            "RMS e_φ [rad]", "RMS ‖f_h − f_e‖ xy [N]", "RMS ‖f_m‖", "RMS ‖f_s‖",
            "chattering f_s [N/s]", "RMS ‖e_s − e_6‖ [m]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        status = r["status"] if r["status"] == "ok" else f"diverged at {r['t_fail']:.3g} s"
        lines.append("| " + " | ".join([
            f"`{r['controller']}`", f"{r['uncertainty']:g}", status,
            _fmt(r["rms_position_error"]), _fmt(r["max_position_error"]),
            _fmt(r["rms_orientation_error"]), _fmt(r["rms_force_error"]),
            _fmt(r["rms_master_effort"]), _fmt(r["rms_slave_effort"]),
            _fmt(r["chattering_index"]), _fmt(r["rms_eq6_deviation"])]) + " |")
    lines.append("")
    lines.append("u: mass uncertainty, both true plants' masses = nominal (1 + u). Diverged "
                 "runs: metrics over the part that ran. Effort columns sum N and N m. e_6: the "
                 "error the slave target impedance (eq. 6) prescribes for the logged f_e "
                 "(proposed and model-based share that target; — for the others).")
    v = verdicts(rows)
    if v:
        lines += ["", "Proposed against the model-based stand-in (DESIGN point 8):", ""]
        lines += [f"- {x['text']}" for x in v]
    best = []
    for u in sorted({r["uncertainty"] for r in rows}):
        ok = [r for r in rows if r["uncertainty"] == u and r["status"] == "ok"
              and r["rms_position_error"] is not None]
        if ok:
            r = min(ok, key=lambda r: r["rms_position_error"])
            best.append(f"- u = {u:g}: smallest RMS ‖e_s‖ `{r['controller']}` "
                        f"({r['rms_position_error']:.4g} m).")
    if best:
        lines += ["", "Best tracking per level:", ""] + best
    return "\n".join(lines) + "\n"


def plot_overlay(traces: dict, signal: str = "error", title: str = ""):
    """Overlay of ``||e_s||`` (``signal="error"``) or ``||f_h - f_e||`` (``"force"``) over x, y
    for several labelled traces; returns ``(fig, axes)`` and never shows or saves.

    Parameters
    ----------
    traces : dict
        ``label -> Trace``.
    signal : {"error", "force"}
        What to draw: tracking error [m] or force error [N].
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    if signal not in ("error", "force"):
        raise ValueError(f"signal: expected 'error' or 'force', got {signal!r}")
    fig, ax = plt.subplots(1, 1, figsize=(7.0, 3.0))
    for i, (label, tr) in enumerate(traces.items()):
        if signal == "error":
            y = np.linalg.norm(tr["xs"][:, :2] - tr["xm"][:, :2], axis=1)
        else:
            y = np.linalg.norm(tr["fh"][:, :2] - tr["fe"][:, :2], axis=1)
        tail = "" if tr.status == "ok" else f" (diverged at {tr.t_fail:.3g} s)"
        ax.plot(tr.t, y, lw=1.0, ls=_STYLES[i % len(_STYLES)], label=f"{label}{tail}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\|e_s\|$ [m]" if signal == "error" else r"$\|f_h - f_e\|$ [N]")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig, np.atleast_1d(ax)


_STYLES = ("-", "--", "-.", ":", (0, (6, 2, 1, 2)))


def plot_fig5(traces: dict, title: str = ""):
    """The Fig. 5 pair: ``||e_s||`` of each labelled trace (top) and, on a log scale, its
    distance ``||e_s - e_6||`` from the error the slave target impedance prescribes (bottom;
    see :func:`target_error_response`). Returns ``(fig, axes)``; never shows or saves."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from .validation import as_matrix3

    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7.0, 4.6))
    for i, (label, tr) in enumerate(traces.items()):
        e = tr["xs"] - tr["xm"]
        ss = tr.scenario.controllers.slave
        e6 = target_error_response(tr, as_matrix3("M_d", ss.M_d), as_matrix3("B_d", ss.B_d),
                                   as_matrix3("K_d", ss.K_d))
        ls = _STYLES[i % len(_STYLES)]
        axes[0].plot(tr.t, np.linalg.norm(e[:, :2], axis=1), lw=1.0, ls=ls, label=label)
        axes[1].semilogy(tr.t, np.linalg.norm(e[:, :2] - e6[:, :2], axis=1) + 1e-12, lw=0.8,
                         ls=ls, label=label)
    axes[0].set_ylabel(r"$\|e_s\|$ [m]")
    axes[1].set_ylabel(r"$\|e_s - e_6\|$ [m]")
    axes[1].set_xlabel("t [s]")
    axes[0].set_title(title, fontsize=10)
    axes[1].set_ylim(bottom=1e-7)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return fig, axes


def _level_tag(u: float) -> str:
    return f"u{u:.2f}".replace("-", "m")


def _config_hash(scenarios: dict, kinds, levels) -> str:
    text = json.dumps({"runs": {f"{k}@{u!r}": s.sha256() for (k, u), s in scenarios.items()},
                       "kinds": list(kinds), "levels": list(levels)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def compare(source, controllers=None, uncertainties=DEFAULT_UNCERTAINTIES, out=None,
            overrides=None, figures: bool = True, force: bool = False) -> dict:
    """Run :func:`run_comparison` and write its results into ``out`` (see the module doc).

    Parameters
    ----------
    source : Scenario, dict, str or Path
        The scenario (a built-in name or a TOML file).
    controllers : str or sequence of str
        Controller kinds, e.g. ``"proposed,model-based"`` (default: every registered pair).
    uncertainties : str or sequence of float
        Mass uncertainty levels ``u`` [-].
    out : str or Path
        Results folder.
    overrides : dict or list of str, optional
        ``key=value`` overrides of the scenario.
    figures : bool
        Write the overlay figures.
    force : bool
        Overwrite a folder that holds another comparison.

    Returns
    -------
    dict
        ``rows``, ``verdicts``, ``markdown``, ``unused_parameters``, ``files`` (relative to
        ``out``), ``config_sha256``, ``provenance`` and ``out``.

    Raises
    ------
    ScenarioError
        Bad controller names, uncertainty levels or scenario; ``out`` holding another
        comparison without ``force``.
    """
    kinds, levels, data, unused, scenarios = _prepare(source, controllers, uncertainties,
                                                      overrides)
    digest = _config_hash(scenarios, kinds, levels)
    out = Path(out if out is not None else f"results/compare-{data.get('name', 'custom')}")
    done = out / "comparison.json"
    if done.exists():
        from .results import _read_json_dict

        old = (_read_json_dict(done) or {}).get("config_sha256")
        if old != digest and not force:
            raise ScenarioError(f"--out {str(out)!r}: holds another comparison; expected an "
                                "empty folder, the same comparison, or --force")
        done.unlink()  # until the new comparison completes, the folder holds no complete one
    out.mkdir(parents=True, exist_ok=True)

    rows, traces = _run(scenarios, kinds, levels)
    files = []
    for (k, u), sc in scenarios.items():
        path = out / "scenarios" / f"{k}_{_level_tag(u)}.toml"
        atomic_write_text(path, sc.to_toml())
        files.append(str(path.relative_to(out)))
    name = data.get("name", "custom")
    if figures:
        for u in levels:
            group = {k: traces[(k, u)] for k in kinds}
            for signal, stem, what in (("error", "tracking_error", "Tracking error"),
                                       ("force", "force_error", "Force error")):
                fig, _ = plot_overlay(group, signal, f"{what} — {name}, mass uncertainty "
                                                     f"u = {u:g}")
                path = out / f"{stem}_{_level_tag(u)}.png"
                save_figure(fig, path)
                files.append(path.name)
    markdown = comparison_markdown(rows)
    units = ", ".join(f"{n} [{unit}]" for n, unit, _ in METRICS if unit)
    header = (f"# Comparison on `{name}`\n\nControllers: {', '.join(kinds)}. Uncertainty levels: "
              f"{', '.join(f'{u:g}' for u in levels)}. Units: {units}.\n\n")
    if unused:
        header += ("Given in the scenario but read by none of these controllers (ignored): "
                   + ", ".join(f"`{k}`" for k in unused) + ".\n\n")
    atomic_write_text(out / "comparison.csv", comparison_csv(rows))
    atomic_write_text(out / "comparison.md", header + markdown)
    files += ["comparison.csv", "comparison.md"]
    first = next(iter(scenarios.values()))
    result = {"rows": rows, "verdicts": verdicts(rows), "markdown": markdown,
              "unused_parameters": unused, "files": files, "config_sha256": digest,
              "provenance": provenance(first)}
    atomic_write_json(done, {k: v for k, v in result.items() if k != "markdown"})
    result["out"] = str(out)
    return result


def fig5_comparison(out_dir) -> dict:
    """The paper's Fig. 5: ``paper-fig5``, proposed pair against the model-based stand-in.

    Runs both at the scenario's own mass uncertainty (30 %), writes ``fig5_comparison.png``
    (:func:`plot_fig5`) into ``out_dir`` and returns ``rows`` (as :func:`run_comparison`),
    ``verdict`` (the dict of :func:`verdicts`), ``figure`` (the file name) and ``markdown``
    (the table, the figure and the verdict in words, for ``report.md``).
    """
    from .scenario import load_scenario

    out_dir = Path(out_dir)
    base = load_scenario("paper-fig5")
    u = float(base.master.mass_error)
    rows, traces = run_comparison(base, ("proposed", "model-based"), (u,))
    fig, _ = plot_fig5({k: traces[(k, u)] for k in ("proposed", "model-based")},
                       f"Fig. 5 — tracking error, proposed vs model-based stand-in (u = {u:g})")
    out_dir.mkdir(parents=True, exist_ok=True)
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
          + comparison_markdown(rows) + f"\n![Fig. 5 comparison](fig5_comparison.png)\n\n"
          + f"**{words}**\n")
    return {"rows": rows, "verdict": verdict, "figure": "fig5_comparison.png", "markdown": md}
