"""Figures in the paper's arrangement. Each function takes results, returns ``(fig, axes)``
and never shows or saves (see :func:`bilateral.results.save_figure`)."""

from __future__ import annotations

import numpy as np

from .trace import Trace

AXIS_LABELS = (r"$x$ [m]", r"$y$ [m]", r"$\phi$ [rad]")
VEL_LABELS = (r"$\dot x$ [m/s]", r"$\dot y$ [m/s]", r"$\dot\phi$ [rad/s]")
FORCE_LABELS = (r"$F_x$ [N]", r"$F_y$ [N]", r"$\tau_z$ [N m]")


def _figure(nrows: int, title: str):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, 1, sharex=True, figsize=(7.0, 1.9 * nrows + 0.6))
    axes = np.atleast_1d(axes)
    fig.suptitle(title, fontsize=10)
    axes[-1].set_xlabel("t [s]")
    return fig, axes


def _title(trace: Trace, what: str) -> str:
    name = getattr(trace.scenario, "name", "") or ""
    tail = "" if trace.status == "ok" else f"  [DIVERGED at t = {trace.t_fail:.3g} s]"
    return f"{what} — {name}{tail}"


def plot_position(trace: Trace, title: str | None = None):
    """Master and slave task positions per axis (the paper's Figs. 4 and 7)."""
    fig, axes = _figure(3, title or _title(trace, "Position tracking"))
    for i, ax in enumerate(axes):
        ax.plot(trace.t, trace["xm"][:, i], label="master $x_m$", lw=1.2)
        ax.plot(trace.t, trace["xs"][:, i], "--", label="slave $x_s$", lw=1.2)
        ax.set_ylabel(AXIS_LABELS[i])
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    return fig, axes


def plot_error(trace: Trace, title: str | None = None):
    """Tracking error ``e_s = x_s - x_m`` per axis (the paper's Fig. 5)."""
    fig, axes = _figure(3, title or _title(trace, "Tracking error $e_s = x_s - x_m$"))
    e = trace["xs"] - trace["xm"]
    for i, ax in enumerate(axes):
        ax.plot(trace.t, e[:, i], lw=1.0)
        ax.set_ylabel(AXIS_LABELS[i].replace("$", "$e_", 1) if i < 2 else r"$e_\phi$ [rad]")
        ax.grid(alpha=0.3)
    return fig, axes


def plot_velocity(trace: Trace, title: str | None = None):
    """Master and slave task velocities per axis (the paper's Fig. 6)."""
    fig, axes = _figure(3, title or _title(trace, "Velocity tracking"))
    for i, ax in enumerate(axes):
        ax.plot(trace.t, trace["vm"][:, i], label="master", lw=1.2)
        ax.plot(trace.t, trace["vs"][:, i], "--", label="slave", lw=1.2)
        ax.set_ylabel(VEL_LABELS[i])
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    return fig, axes


def plot_force(trace: Trace, title: str | None = None):
    """Operator force ``f_h`` and environment force ``f_e`` per axis."""
    fig, axes = _figure(3, title or _title(trace, "Forces"))
    for i, ax in enumerate(axes):
        ax.plot(trace.t, trace["fh"][:, i], label="operator $f_h$", lw=1.2)
        ax.plot(trace.t, trace["fe"][:, i], "--", label="environment $f_e$", lw=1.2)
        ax.set_ylabel(FORCE_LABELS[i])
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    return fig, axes


PLOTTERS = {
    "position": plot_position,
    "error": plot_error,
    "velocity": plot_velocity,
    "force": plot_force,
}


def plot_error_norms(traces: dict, title: str = "Tracking error norm"):
    """Overlay of ``||e_s||`` (translational part) of several labelled traces."""
    fig, axes = _figure(1, title)
    ax = axes[0]
    for label, trace in traces.items():
        e = trace["xs"][:, :2] - trace["xm"][:, :2]
        ax.plot(trace.t, np.linalg.norm(e, axis=1), label=label, lw=1.0)
    ax.set_ylabel(r"$\|e_s\|$ [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig, axes
