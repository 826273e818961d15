"""Scalar measures of a run: tracking, force and velocity errors, effort, chattering.

All errors are slave minus master (``e_s = x_s - x_m``), RMS over the logged rows.
"""

from __future__ import annotations

import platform

import numpy as np

from .metrics_result import Metrics
from .task_axes import position_axes
from .trace import Trace


def _rms(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(a**2, axis=0)) if a.shape[0] else np.full(a.shape[1:], np.nan)


def impedance_residual(trace: Trace, M_d, B_d, K_d) -> np.ndarray:
    """Residual of the master's target impedance (eq. 2) along a trace, shape (n - 2, 3).

    ``M_d xdd_m + B_d xd_m + K_d (x_m - x_s) - (f_h - f_e)`` with ``xdd_m`` from a central
    difference of the logged task velocity; rows ``1 .. n-2``. Units of force [N].
    """
    t = trace.t
    v = trace["vm"]
    acc = (v[2:] - v[:-2]) / (t[2:] - t[:-2])[:, None]
    sl = slice(1, -1)
    rel = trace["xm"][sl] - trace["xs"][sl]
    force = trace["fh"][sl] - trace["fe"][sl]
    return acc @ np.asarray(M_d).T + v[sl] @ np.asarray(B_d).T + rel @ np.asarray(K_d).T - force


def slave_impedance_residual(trace: Trace, M_d, B_d, K_d) -> np.ndarray:
    """Residual of the slave's target impedance (eq. 6), shape (n - 2, 3) [N].

    ``M_ds edd_s + B_ds ed_s + K_ds e_s + f_e`` with ``edd_s`` from a central difference.
    """
    t = trace.t
    ed = trace["vs"] - trace["vm"]
    edd = (ed[2:] - ed[:-2]) / (t[2:] - t[:-2])[:, None]
    sl = slice(1, -1)
    e = trace["xs"][sl] - trace["xm"][sl]
    return edd @ np.asarray(M_d).T + ed[sl] @ np.asarray(B_d).T + e @ np.asarray(K_d).T \
        + trace["fe"][sl]


def chattering_index(trace: Trace, signal: str = "fs") -> float:
    """Total variation of a command per second of simulated time [N/s], summed over axes."""
    x = trace[signal]
    if x.shape[0] < 2:
        return float("nan")
    span = trace.t[-1] - trace.t[0]
    return float(np.abs(np.diff(x, axis=0)).sum() / span)


def _covered(trace: Trace) -> float:
    """Simulated time the run covered [s]: the whole duration, or up to the failure."""
    if trace.status != "ok" and np.isfinite(trace.t_fail):
        return float(trace.t_fail)
    if trace.scenario is not None:
        return float(trace.scenario.simulation.duration)
    return float(trace.t[-1] - trace.t[0]) if trace.n_rows else 0.0


def _log_every(trace: Trace) -> int:
    scenario = trace.scenario
    return scenario.simulation.log_every if scenario is not None else 1


def compute_metrics(trace: Trace) -> Metrics:
    """Every metric of ``metrics.json`` except ``files`` and ``provenance``.

    Returns
    -------
    Metrics
        A read-only mapping (keys in ``docs/formats.md``): vector entries are float64 arrays
        shape (3,) [units per axis], scalars floats (``None`` where undefined);
        ``.to_json_dict()`` is the JSON form.
    """
    e = trace["xs"] - trace["xm"]
    ev = trace["vs"] - trace["vm"]
    ef = trace["fh"] - trace["fe"]
    # over the task's position axes: x, y on the paper's arm, all three (or one) on a chain
    norm_xy = np.linalg.norm(e[:, position_axes(trace.scenario)], axis=1)
    out = {
        "status": trace.status,
        "cause": trace.cause,
        "t_fail": None if np.isnan(trace.t_fail) else float(trace.t_fail),
        "steps": int(trace.n_rows),
        "duration_s": _covered(trace),
        "rms_position_error": _rms(e).tolist(),
        "rms_position_error_norm": float(np.sqrt(np.mean(norm_xy**2))) if len(norm_xy) else None,
        "max_position_error": float(norm_xy.max()) if len(norm_xy) else None,
        "max_abs_position_error": (np.abs(e).max(axis=0).tolist() if len(e) else None),
        "rms_velocity_error": _rms(ev).tolist(),
        "rms_force_error": _rms(ef).tolist(),
        "rms_master_effort": float(np.sqrt(np.mean(np.sum(trace["fm"] ** 2, axis=1))))
        if trace.n_rows else None,
        "rms_slave_effort": float(np.sqrt(np.mean(np.sum(trace["fs"] ** 2, axis=1))))
        if trace.n_rows else None,
        # total variation needs every tick: a decimated log aliases a command that flips
        # every tick, so the index is left out when rows were skipped
        "chattering_index": chattering_index(trace)
        if trace.n_rows > 1 and _log_every(trace) == 1 else None,
        "wall_time_s": float(trace.wall_time_s),
    }
    for key, value in list(out.items()):
        if isinstance(value, float) and not np.isfinite(value):
            out[key] = None
        if isinstance(value, list):
            out[key] = [None if not np.isfinite(v) else v for v in value]
    return Metrics(out)


def provenance(scenario) -> dict:
    """Package, scenario and library versions that produced a result."""
    import numba

    from .version import __version__

    return {
        "version": __version__,
        "scenario": scenario.name if scenario is not None else None,
        "scenario_sha256": scenario.sha256() if scenario is not None else None,
        "seed": scenario.seed if scenario is not None else None,
        "numpy": np.__version__,
        "numba": numba.__version__,
        "python": platform.python_version(),
    }
