"""A frozen copy of ``compute_metrics`` from before it returned :class:`bilateral.Metrics`.

``metrics.json`` must keep its content byte for byte: the JSON form of the new object is
compared with this function's dict. Do not edit it to follow changes of the metrics; change
the test that uses it instead.
"""

import numpy as np


def _rms(a: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(a**2, axis=0)) if a.shape[0] else np.full(a.shape[1:], np.nan)


def chattering_index(trace, signal: str = "fs") -> float:
    """Total variation of a command per second of simulated time [N/s], summed over axes."""
    x = trace[signal]
    if x.shape[0] < 2:
        return float("nan")
    span = trace.t[-1] - trace.t[0]
    return float(np.abs(np.diff(x, axis=0)).sum() / span)


def _covered(trace) -> float:
    """Simulated time the run covered [s]: the whole duration, or up to the failure."""
    if trace.status != "ok" and np.isfinite(trace.t_fail):
        return float(trace.t_fail)
    if trace.scenario is not None:
        return float(trace.scenario.simulation.duration)
    return float(trace.t[-1] - trace.t[0]) if trace.n_rows else 0.0


def _log_every(trace) -> int:
    scenario = trace.scenario
    return scenario.simulation.log_every if scenario is not None else 1


def reference_compute_metrics(trace) -> dict:
    """compute_metrics as it was when it returned a plain dict (metrics.json's content)."""
    e = trace["xs"] - trace["xm"]
    ev = trace["vs"] - trace["vm"]
    ef = trace["fh"] - trace["fe"]
    norm_xy = np.linalg.norm(e[:, :2], axis=1)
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
    return out
