"""What a comparison measures on each run: :data:`METRICS`, and the eq. (6) target response."""

from __future__ import annotations

import numpy as np

from ..metrics import compute_metrics
from ..robots.registry import is_closed_form
from .chain import chain_comparison_metrics
from .kinds import SLAVE_TARGET_KINDS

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


def target_error_response(trace, M_d, B_d, K_d) -> np.ndarray:
    """The error ``e_6`` that the slave target impedance (eq. 6) prescribes for the logged
    ``f_e``, shape (n_rows, d) [m, m, rad] (``d`` the task dimension: 3 on the paper's arm).

    Solves ``M_d edd + B_d ed + K_d e = -f_e(t)`` from the logged ``e_s(0)``, ``ed_s(0)``, with
    ``f_e`` linear between rows (first-order hold, discretised exactly by a matrix exponential).

    Parameters
    ----------
    trace : Trace
        A run with at least one row, evenly spaced in time.
    M_d, B_d, K_d : array-like, shape (d, d)
        Target inertia [kg], damping [N s/m], stiffness [N/m].
    """
    from scipy.linalg import expm

    md_inv = np.linalg.inv(np.asarray(M_d, float))
    d = md_inv.shape[0]
    A = np.zeros((2 * d, 2 * d))
    A[:d, d:] = np.eye(d)
    A[d:, :d] = -md_inv @ np.asarray(K_d, float)
    A[d:, d:] = -md_inv @ np.asarray(B_d, float)
    Bm = np.zeros((2 * d, d))
    Bm[d:, :] = -md_inv
    fe = trace["fe"]
    n = trace.n_rows
    out = np.empty((n, d))
    if n == 0:
        return out
    z = np.concatenate([trace["xs"][0] - trace["xm"][0], trace["vs"][0] - trace["vm"][0]])
    out[0] = z[:d]
    if n == 1:
        return out
    h = float(trace.t[1] - trace.t[0])
    big = np.zeros((4 * d, 4 * d))
    big[:2 * d, :2 * d] = A * h
    big[:2 * d, 2 * d:3 * d] = Bm * h
    big[2 * d:3 * d, 3 * d:] = np.eye(d)  # input slope per step
    phi = expm(big)
    a11, a12, a13 = phi[:2 * d, :2 * d], phi[:2 * d, 2 * d:3 * d], phi[:2 * d, 3 * d:]
    for k in range(n - 1):
        z = a11 @ z + a12 @ fe[k] + a13 @ (fe[k + 1] - fe[k])
        out[k + 1] = z[:d]
    return out


def slave_target_response(trace) -> np.ndarray:
    """:func:`target_error_response` with the targets ``M_d, B_d, K_d`` of the trace's own
    ``[controllers.slave]``, shape (n_rows, d) [m, m, rad] (on chain arms the targets as the
    chain's slave reads them, :func:`bilateral.controllers.nd.values.task_matrix`)."""
    from ..controllers.nd.values import task_matrix

    ss = trace.scenario.controllers.slave
    d = trace["fe"].shape[1]
    M_d, B_d, K_d = (task_matrix(f"controllers.slave.{k}", getattr(ss, k), d)
                     for k in ("M_d", "B_d", "K_d"))
    return target_error_response(trace, M_d, B_d, K_d)


def comparison_metrics(trace) -> dict:
    """The :data:`METRICS` of one run (``None`` where undefined), from its trace (on chain
    arms over the task's position and orientation axes, :mod:`.chain`)."""
    sc = trace.scenario
    if sc is not None and not is_closed_form(sc):
        target = (slave_target_response(trace) if trace.n_rows
                  and sc.controllers.kind in SLAVE_TARGET_KINDS else None)
        return chain_comparison_metrics(trace, target)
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
    if n and sc is not None and sc.controllers.kind in SLAVE_TARGET_KINDS:
        e6 = slave_target_response(trace)
        d = e[:, :2] - e6[:, :2]
        out["rms_eq6_deviation"] = finite(float(np.sqrt(np.mean(np.sum(d**2, axis=1)))))
    return out
