"""Figures of one run (and overlays of several). Each function takes results, returns
``(fig, axes)`` and never shows or saves (see :func:`bilateral.results.save_figure`).

Every figure's title names the scenario and, on a second line, its controller kind, the key
gains of that kind and the channel (kind, delay): :func:`setup_summary`.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping

import numpy as np

from .errors import ParameterTypeError
from .task_axes import position_axes
from .trace import Trace

AXIS_LABELS = (r"$x$ [m]", r"$y$ [m]", r"$\phi$ [rad]")
VEL_LABELS = (r"$\dot x$ [m/s]", r"$\dot y$ [m/s]", r"$\dot\phi$ [rad/s]")
FORCE_LABELS = (r"$F_x$ [N]", r"$F_y$ [N]", r"$\tau_z$ [N m]")
SLIDING_LABELS = (r"$S_x$ [m/s]", r"$S_y$ [m/s]", r"$S_\phi$ [rad/s]")

KEY_GAINS = {
    "proposed": {"master": ("M_d", "B_d", "K_d", "adaptation", "gamma"),
                 "slave": ("M_d", "B_d", "K_d", "k_g", "switching")},
    "model-based": {"master": ("M_d", "B_d", "K_d"), "slave": ("M_d", "B_d", "K_d")},
    "position-position": {"position_position": ("kp", "kd", "b_m", "b_s", "compensation")},
    "position-force": {"position_force": ("kp", "kd", "k_f", "b_m", "compensation")},
    "four-channel": {"four_channel": ("K_m", "B_m", "K_s", "B_s", "c5", "c6")},
}
"""The gains a title shows per controller kind; a kind not listed shows all it reads."""


def _value_text(v) -> str:
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return str(v).lower()
    arr = np.asarray(v, dtype=float)
    if arr.ndim == 0:
        return f"{float(arr):g}"
    if arr.ndim == 2 and np.array_equal(arr, np.diag(np.diag(arr))):
        arr = np.diag(arr)
        if np.all(arr == arr[0]):
            return f"{arr[0]:g}"
        return "diag[" + ", ".join(f"{x:g}" for x in arr) + "]"
    if arr.ndim == 1:
        return "[" + ", ".join(f"{x:g}" for x in arr) + "]"
    return f"{arr.shape[0]}x{arr.shape[1]} matrix"


def setup_summary(scenario, width: int = 100) -> str:
    """Controller kind, key gains and channel of ``scenario`` in one (wrapped) line.

    >>> from bilateral import load_scenario
    >>> print(setup_summary(load_scenario("paper-fig4")))  # doctest: +NORMALIZE_WHITESPACE
    proposed; master M_d=1 B_d=10 K_d=4 adaptation=paper gamma=10; slave M_d=1 B_d=20 K_d=20
    k_g=2 switching=sign; channel ideal, delay 0 ms
    """
    if scenario is None:
        return ""
    resolved = scenario.resolved()
    ctl = resolved.get("controllers", {})
    kind = ctl.get("kind", "?")
    wanted = KEY_GAINS.get(kind)
    parts = [str(kind)]
    for table, values in ctl.items():
        if not isinstance(values, dict):
            continue
        keys = wanted.get(table, ()) if wanted is not None else tuple(values)
        shown = [f"{k}={_value_text(values[k])}" for k in keys
                 if k in values and values[k] is not None]
        if shown:
            parts.append(f"{table} " + " ".join(shown))
    ch = resolved.get("channel", {})
    parts.append(f"channel {ch.get('kind', '?')}, delay {float(ch.get('delay', 0.0)) * 1e3:g} ms")
    return textwrap.fill("; ".join(parts), width=width)


def _title(trace: Trace, what: str) -> str:
    name = getattr(trace.scenario, "name", "") or ""
    tail = "" if trace.status == "ok" else f"  [DIVERGED at t = {trace.t_fail:.3g} s]"
    return f"{what} — {name}{tail}"


def _full_title(trace: Trace, title: str | None, what: str) -> str:
    first = title or _title(trace, what)
    setup = setup_summary(trace.scenario)
    return f"{first}\n{setup}" if setup else first


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _figure(nrows: int, title: str):
    plt = _pyplot()
    fig, axes = plt.subplots(nrows, 1, sharex=True, figsize=(7.0, 1.9 * nrows + 0.9),
                             layout="constrained")
    axes = np.atleast_1d(axes)
    fig.suptitle(title, fontsize=9)
    axes[-1].set_xlabel("t [s]")
    return fig, axes


def _label(labels, i: int, fallback: str) -> str:
    return labels[i] if i < len(labels) else fallback


def plot_position(trace: Trace, title: str | None = None):
    """Master and slave task positions per axis (the paper's Figs. 4 and 7)."""
    n = trace["xm"].shape[1]
    fig, axes = _figure(n, _full_title(trace, title, "Position tracking"))
    for i, ax in enumerate(axes):
        ax.plot(trace.t, trace["xm"][:, i], label="master $x_m$", lw=1.2)
        ax.plot(trace.t, trace["xs"][:, i], "--", label="slave $x_s$", lw=1.2)
        ax.set_ylabel(_label(AXIS_LABELS, i, f"$x_{i}$"))
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    return fig, axes


def plot_error(trace: Trace, title: str | None = None):
    """Tracking error ``e_s = x_s - x_m`` per axis (the paper's Fig. 5)."""
    e = trace["xs"] - trace["xm"]
    fig, axes = _figure(e.shape[1], _full_title(trace, title,
                                                "Tracking error $e_s = x_s - x_m$"))
    for i, ax in enumerate(axes):
        ax.plot(trace.t, e[:, i], lw=1.0)
        ax.set_ylabel(AXIS_LABELS[i].replace("$", "$e_", 1) if i < 2
                      else r"$e_\phi$ [rad]" if i == 2 else f"$e_{i}$")
        ax.grid(alpha=0.3)
    return fig, axes


def plot_velocity(trace: Trace, title: str | None = None):
    """Master and slave task velocities per axis (the paper's Fig. 6)."""
    n = trace["vm"].shape[1]
    fig, axes = _figure(n, _full_title(trace, title, "Velocity tracking"))
    for i, ax in enumerate(axes):
        ax.plot(trace.t, trace["vm"][:, i], label="master", lw=1.2)
        ax.plot(trace.t, trace["vs"][:, i], "--", label="slave", lw=1.2)
        ax.set_ylabel(_label(VEL_LABELS, i, f"$v_{i}$"))
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    return fig, axes


def plot_force(trace: Trace, title: str | None = None):
    """Operator force ``f_h`` and environment force ``f_e`` per axis."""
    n = trace["fh"].shape[1]
    fig, axes = _figure(n, _full_title(trace, title, "Forces"))
    for i, ax in enumerate(axes):
        ax.plot(trace.t, trace["fh"][:, i], label="operator $f_h$", lw=1.2)
        ax.plot(trace.t, trace["fe"][:, i], "--", label="environment $f_e$", lw=1.2)
        ax.set_ylabel(_label(FORCE_LABELS, i, f"$f_{i}$"))
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    return fig, axes


def plot_xy(trace: Trace, title: str | None = None):
    """Master and slave paths in the plane, ``(x, y)`` from the home pose [m].

    Circles mark where each path starts, crosses where it ends. Axes are to scale.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(1, 1, figsize=(6.0, 6.0), layout="constrained")
    fig.suptitle(_full_title(trace, title, "Path in the plane"), fontsize=9)
    for group, style, label in (("xm", "-", "master $x_m$"), ("xs", "--", "slave $x_s$")):
        p = trace[group]
        (line,) = ax.plot(p[:, 0], p[:, 1], style, lw=1.2, label=label)
        if len(p):
            ax.plot(p[0, 0], p[0, 1], "o", color=line.get_color(), ms=5)
            ax.plot(p[-1, 0], p[-1, 1], "x", color=line.get_color(), ms=7)
    ax.set_xlabel(r"$x$ [m] (from home)")
    ax.set_ylabel(r"$y$ [m] (from home)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return fig, np.atleast_1d(ax)


def plot_theta(trace: Trace, title: str | None = None):
    """The master's parameter estimates ``theta_hat`` [kg m^2], one axis per parameter.

    The true arm's base parameters (from the scenario's ``master`` arm) are drawn dashed.
    """
    from .simulate import build_arm

    theta = trace["theta"]
    true = build_arm(trace.scenario.master).true.theta if trace.scenario is not None else None
    fig, axes = _figure(theta.shape[1], _full_title(trace, title,
                                                    r"Parameter estimates $\hat\theta$"))
    for i, ax in enumerate(axes):
        ax.plot(trace.t, theta[:, i], lw=1.2, label=r"estimate $\hat\theta$")
        if true is not None and i < len(true):
            ax.axhline(true[i], ls="--", lw=1.0, color="k", label=r"true $\theta$")
        ax.set_ylabel(rf"$\hat\theta_{i}$ [kg m$^2$]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    return fig, axes


def plot_sliding(trace: Trace, title: str | None = None):
    """The slave's sliding variable ``S`` per axis [m/s, m/s, rad/s].

    Under ``switching = "saturation"`` the boundary layer ``|S| <= phi`` is shaded where it
    falls inside the range of ``S`` (the axes keep the range of ``S``). ``S`` is zero for
    controller pairs without one.
    """
    s = trace["S"]
    fig, axes = _figure(s.shape[1], _full_title(trace, title, "Sliding variable $S$"))
    sc = trace.scenario
    phi = None
    if sc is not None and sc.controllers.kind == "proposed" \
            and sc.controllers.slave.switching == "saturation":
        phi = float(sc.controllers.slave.phi)
    for i, ax in enumerate(axes):
        ax.plot(trace.t, s[:, i], lw=0.8)
        if phi is not None:
            ylim = ax.get_ylim()
            ax.axhspan(-phi, phi, color="0.88", zorder=0,
                       label=rf"boundary layer $|S| \leq \phi$ = {phi:g}" if i == 0 else None)
            ax.set_ylim(ylim)
        ax.set_ylabel(_label(SLIDING_LABELS, i, f"$S_{i}$"))
        ax.grid(alpha=0.3)
    if phi is not None:
        axes[0].legend(loc="upper right", fontsize=8)
    return fig, axes


def plot_storage(trace: Trace, title: str | None = None):
    """The storage function ``V`` of Section IV, its parts ``V_x``, ``V_theta``, and the
    slave's ``V_s = S^T S / 2`` (:func:`bilateral.stability.storage.storage_along`).

    For a controller kind whose closed loop is not Section IV's (outside
    :data:`~bilateral.stability.storage.STORAGE_KINDS`) ``V`` means nothing: the axes say so
    and stay empty.
    """
    from .stability.storage import STORAGE_KINDS, storage_along

    fig, axes = _figure(2, _full_title(trace, title, "Storage function $V$"))
    sc = trace.scenario
    kind = sc.controllers.kind if sc is not None else None
    if sc is None or kind not in STORAGE_KINDS:
        why = ("the trace carries no scenario" if sc is None else
               f"not defined for controllers.kind = {kind!r}; Section IV's storage function "
               f"is that of {', '.join(STORAGE_KINDS)}")
        for ax in axes:
            ax.text(0.5, 0.5, textwrap.fill(why, 70), ha="center", va="center",
                    transform=ax.transAxes, fontsize=8)
            ax.set_yticks([])
        axes[0].set_ylabel("$V$")
        axes[1].set_ylabel("$V_s$ [m$^2$/s$^2$]")
        if trace.n_rows > 1:
            axes[-1].set_xlim(trace.t[0], trace.t[-1])
        return fig, axes
    st = storage_along(trace, sc)
    ax = axes[0]
    ax.plot(st.t, st.V, lw=1.2, label="$V = V_x + V_\\theta$")
    ax.plot(st.t, st.V_x, "--", lw=1.0, label="$V_x$")
    if np.any(st.V_theta):
        ax.plot(st.t, st.V_theta, ":", lw=1.0, label=r"$V_\theta$")
    ax.set_ylabel("$V$ [mixed units]")
    ax.legend(loc="upper right", fontsize=8)
    axes[1].plot(st.t, st.V_s, lw=1.0)
    axes[1].set_ylabel("$V_s = S^T S / 2$ [m$^2$/s$^2$]")
    for a in axes:
        a.grid(alpha=0.3)
    return fig, axes


from .contact_plots import plot_contact  # noqa: E402  (it imports this module lazily)

PLOTTERS = {
    "position": plot_position,
    "error": plot_error,
    "velocity": plot_velocity,
    "force": plot_force,
    "xy": plot_xy,
    "theta": plot_theta,
    "sliding": plot_sliding,
    "storage": plot_storage,
    "contact": plot_contact,
}
"""The figures a scenario's ``plots`` may list, by name (``<name>.png`` in a run folder)."""


def _labelled(traces) -> dict:
    if isinstance(traces, Trace):
        traces = [traces]
    if isinstance(traces, Mapping):
        items = list(traces.items())
    elif isinstance(traces, (list, tuple)):
        items = []
        for i, tr in enumerate(traces):
            name = getattr(getattr(tr, "scenario", None), "name", None)
            items.append((name or f"trace {i}", tr))
    else:
        raise ParameterTypeError(f"traces: expected a Trace, a list of traces or a dict of "
                                 f"label -> trace, got {type(traces).__name__}")
    out = {}
    for label, tr in items:
        if not isinstance(tr, Trace):
            raise ParameterTypeError(f"traces[{label!r}]: expected a Trace, got "
                                     f"{type(tr).__name__}")
        key, k = str(label), 2
        while key in out:  # two runs of one scenario keep one line each
            key, k = f"{label} ({k})", k + 1
        out[key] = tr
    return out


def plot_error_norms(traces, title: str = "Tracking error norm"):
    """Overlay of ``||e_s||`` (translational part) [m] of several traces.

    Parameters
    ----------
    traces : Trace, list of Trace, or dict
        A dict maps legend labels to traces; a list is labelled by scenario names.
    title : str

    Raises
    ------
    ParameterTypeError
        ``traces`` is none of those, or holds something that is not a Trace.
    """
    labelled = _labelled(traces)
    setups = {setup_summary(tr.scenario) for tr in labelled.values()}
    common = setups.pop() if len(setups) == 1 else None
    fig, axes = _figure(1, f"{title}\n{common}" if common else title)
    ax = axes[0]
    for label, trace in labelled.items():
        pos = position_axes(trace.scenario)  # x, y on the paper's arm
        e = trace["xs"][:, pos] - trace["xm"][:, pos]
        text = label if common is not None else f"{label}: {setup_summary(trace.scenario, 70)}"
        ax.plot(trace.t, np.linalg.norm(e, axis=1), label=text, lw=1.0)
    ax.set_ylabel(r"$\|e_s\|$ [m]")
    ax.grid(alpha=0.3)
    if common is not None:
        ax.legend(fontsize=8)
    else:  # long labels: below the axes, clear of the curves
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.3))
    return fig, axes
