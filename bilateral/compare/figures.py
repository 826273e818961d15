"""A comparison's figures: overlays of several runs. They take traces and return (fig, axes)."""

from __future__ import annotations

import numpy as np

from .chain import task_axes
from .measure import slave_target_response

_STYLES = ("-", "--", "-.", ":", (0, (6, 2, 1, 2)))


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def plot_overlay(traces: dict, signal: str = "error", title: str = ""):
    """Overlay of ``||e_s||`` (``signal="error"``) or ``||f_h - f_e||`` (``"force"``) over x, y
    (on chain arms over the task's position axes, :func:`~.chain.task_axes`) for several
    labelled traces; returns ``(fig, axes)`` and never shows or saves.

    Parameters
    ----------
    traces : dict
        ``label -> Trace``.
    signal : {"error", "force"}
        What to draw: tracking error [m] or force error [N].

    Raises
    ------
    ValueError
        ``signal`` is neither ``"error"`` nor ``"force"``.
    """
    plt = _pyplot()
    if signal not in ("error", "force"):
        raise ValueError(f"signal: expected 'error' or 'force', got {signal!r}")
    fig, ax = plt.subplots(1, 1, figsize=(7.0, 3.0))
    for i, (label, tr) in enumerate(traces.items()):
        pos = list(task_axes(tr.scenario)[0])  # x, y on the paper's arm
        if signal == "error":
            y = np.linalg.norm(tr["xs"][:, pos] - tr["xm"][:, pos], axis=1)
        else:
            y = np.linalg.norm(tr["fh"][:, pos] - tr["fe"][:, pos], axis=1)
        tail = "" if tr.status == "ok" else f" (diverged at {tr.t_fail:.3g} s)"
        ax.plot(tr.t, y, lw=1.0, ls=_STYLES[i % len(_STYLES)], label=f"{label}{tail}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\|e_s\|$ [m]" if signal == "error" else r"$\|f_h - f_e\|$ [N]")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig, np.atleast_1d(ax)


def plot_fig5(traces: dict, title: str = ""):
    """The Fig. 5 pair: ``||e_s||`` of each labelled trace (top) and, on a log scale, its
    distance ``||e_s - e_6||`` from the error the slave target impedance prescribes (bottom;
    see :func:`bilateral.compare.target_error_response`). Returns ``(fig, axes)``; never shows
    or saves."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7.0, 4.6))
    for i, (label, tr) in enumerate(traces.items()):
        e = tr["xs"] - tr["xm"]
        e6 = slave_target_response(tr)
        ls = _STYLES[i % len(_STYLES)]
        pos = list(task_axes(tr.scenario)[0])  # x, y on the paper's arm
        axes[0].plot(tr.t, np.linalg.norm(e[:, pos], axis=1), lw=1.0, ls=ls, label=label)
        axes[1].semilogy(tr.t, np.linalg.norm(e[:, pos] - e6[:, pos], axis=1) + 1e-12, lw=0.8,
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
