"""Figures of an :class:`~bilateral.twoport.analysis.Analysis`; each returns ``(fig, axes)``.

Magnitudes in dB of the quantity in SI units (``20 log10 |Z|`` with ``Z`` in N s/m), phases in
degrees, frequency in rad/s on a log axis.
"""

from __future__ import annotations

import numpy as np

AXES = ("x", "y", "phi")


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _db(a):
    return 20.0 * np.log10(np.maximum(np.abs(a), 1e-300))


def _title(an, what):
    return f"{an.scenario.name} ({an.scenario.controllers.kind}): {what}"


def plot_impedance(an):
    """Bode plot of ``Z_t`` against ``Z_e``, diagonal entries per axis."""
    plt = _plt()
    names = getattr(an, "axes", AXES)
    fig, axes = plt.subplots(2, len(names), sharex=True, figsize=(10, 5.5),
                             layout="constrained", squeeze=False)
    for i, name in enumerate(names):
        zt, ze = an.Z_t[:, i, i], an.Z_e[:, i, i]
        axes[0, i].semilogx(an.w, _db(zt), label="Z_t (felt)")
        axes[0, i].semilogx(an.w, _db(ze), "--", label="Z_e (environment)")
        axes[1, i].semilogx(an.w, np.degrees(np.angle(zt)))
        axes[1, i].semilogx(an.w, np.degrees(np.angle(ze)), "--")
        axes[0, i].set_title(f"axis {name}", fontsize=9)
        axes[1, i].set_xlabel("w [rad/s]")
    axes[0, 0].set_ylabel("|Z| [dB re 1 N s/m]")
    axes[1, 0].set_ylabel("phase [deg]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(_title(an, "transmitted impedance against the environment's"), fontsize=9)
    return fig, axes


def plot_hybrid(an):
    """Magnitudes of the diagonal entries of ``h11``, ``h12``, ``h21``, ``h22``."""
    plt = _plt()
    fig, axes = plt.subplots(2, 2, sharex=True, figsize=(9, 6), layout="constrained")
    units = {"h11": "N s/m", "h12": "-", "h21": "-", "h22": "m/(N s)"}
    m = an.H.shape[-1] // 2
    blocks = {"h11": an.H[:, :m, :m], "h12": an.H[:, :m, m:], "h21": an.H[:, m:, :m],
              "h22": an.H[:, m:, m:]}
    for ax, (name, b) in zip(axes.ravel(), blocks.items()):
        for i, axis in enumerate(getattr(an, "axes", AXES)):
            ax.semilogx(an.w, _db(b[:, i, i]), label=f"axis {axis}")
        ax.set_title(f"|{name}| [dB re 1 {units[name]}]", fontsize=9)
    for ax in axes[1]:
        ax.set_xlabel("w [rad/s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(_title(an, "hybrid matrix (diagonal entries)"), fontsize=9)
    return fig, axes


def plot_criteria(an):
    """Llewellyn's ``eta`` per axis (holds at >= 1) and the coupled-axes margin (>= 0)."""
    plt = _plt()
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5), layout="constrained")
    ll = an.llewellyn()
    for i, axis in enumerate(getattr(an, "axes", AXES)):
        axes[0].semilogx(an.w, np.clip(ll.eta[:, i], -1e6, 1e6), label=f"axis {axis}")
    axes[0].axhline(1.0, color="k", lw=0.8, ls=":")
    axes[0].set_yscale("symlog", linthresh=1.0)
    axes[0].set_ylabel("Llewellyn eta [-] (>= 1)")
    axes[0].legend(fontsize=8)
    axes[1].semilogx(an.w, an.multiport_margin())
    axes[1].axhline(0.0, color="k", lw=0.8, ls=":")
    axes[1].set_yscale("symlog", linthresh=1e-3)
    axes[1].set_ylabel("m-DOF margin [-] (>= 0)")
    axes[1].set_xlabel("w [rad/s]")
    fig.suptitle(_title(an, "absolute stability against frequency"), fontsize=9)
    return fig, axes
