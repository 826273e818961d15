"""Comparisons on chain arms: which pairs run there, which task axes are positions, the metrics.

A chain arm's task (``docs/chain-loop.md``) is ``"position"`` (three positions [m]),
``"planar"`` (``x, y`` [m] and the angle ``psi`` [rad], the paper's layout) or ``"pose"``
(three positions [m], then three orientation coordinates [rad]) or ``"x"`` (one position).
:func:`task_axes` (:mod:`bilateral.task_axes`) says which axes of a scenario's task are
positions and which orientations; :func:`chain_comparison_metrics`
measures the :data:`~.measure.METRICS` over those axes, as the planar metrics do over ``x, y``
and ``phi``.
"""

from __future__ import annotations

import numpy as np

from ..controllers.nd import ND_PAIRS
from ..errors import ScenarioError
from ..metrics import compute_metrics
from ..task_axes import task_axes


def chain_kinds(kinds, *, given: bool) -> tuple[str, ...]:
    """The kinds of a comparison on chain arms: those of ``kinds`` that have a version for
    chain arms (``given=False``, the default list), or ``kinds`` itself if every one has.

    Raises
    ------
    ScenarioError
        ``given`` and a kind without a version for chain arms; the message lists those with.
    """
    if not given:
        return tuple(k for k in kinds if k in ND_PAIRS)
    for k in kinds:
        if k not in ND_PAIRS:
            raise ScenarioError(f"--controllers: {k!r} has no version for chain arms; expected "
                                f"one of {', '.join(ND_PAIRS.names())}")
    return tuple(kinds)


def _rms_norm(v: np.ndarray) -> float | None:
    if v.shape[0] == 0 or v.shape[1] == 0:
        return None
    value = float(np.sqrt(np.mean(np.sum(v**2, axis=1))))
    return value if np.isfinite(value) else None


def chain_comparison_metrics(trace, target_response=None) -> dict:
    """The :data:`~.measure.METRICS` of one run on chain arms (``None`` where undefined):
    position errors over the task's position axes [m], the orientation error the RMS of the
    norm over its orientation axes [rad] (``None`` for a position task), force error over the
    position axes [N], efforts over every axis. ``target_response``, if given, is the eq. (6)
    error response of the trace (shape ``(n_rows, d)``), measured over the position axes."""
    pos, rot = (list(a) for a in task_axes(trace.scenario))
    e = trace["xs"] - trace["xm"]
    n = trace.n_rows
    m = compute_metrics(trace)
    norm = np.linalg.norm(e[:, pos], axis=1)
    peak = float(norm.max()) if n else None
    out = {
        "status": trace.status,
        "t_fail": m["t_fail"],
        "rms_position_error": _rms_norm(e[:, pos]),
        "max_position_error": peak if peak is not None and np.isfinite(peak) else None,
        "rms_orientation_error": _rms_norm(e[:, rot]) if rot else None,
        "rms_force_error": _rms_norm(trace["fh"][:, pos] - trace["fe"][:, pos]),
        "rms_master_effort": m["rms_master_effort"],
        "rms_slave_effort": m["rms_slave_effort"],
        "chattering_index": m["chattering_index"] if n > 1 else None,
        "rms_eq6_deviation": None,
    }
    if target_response is not None and n:
        out["rms_eq6_deviation"] = _rms_norm(e[:, pos] - target_response[:, pos])
    return out


__all__ = ["chain_comparison_metrics", "chain_kinds", "task_axes"]
