"""The mapping replayed from a trace: the slave's reference and the clutch state at each row.

The loop does not log the mapping's state; it is a function of the master's logged position
and the clutch schedule alone, so :func:`mapped_reference` recomputes it with the kernel's own
arithmetic (:func:`bilateral.mapping.kernels.advance_offset`): the reference the slave was
sent (before the channel), row by row, for a trace logged at every tick.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import ParameterError
from .channel import _axes
from .schedule import clutch_intervals, engaged_at


class MappedReference(NamedTuple):
    """What the master site sent the slave, per logged row.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Times [s].
    x_ref : ndarray, shape (n, d)
        The slave's position reference ``s_p x_m + b`` (held while engaged) [m, rad].
    offset : ndarray, shape (n, d)
        ``b`` after the row's update [m, rad].
    engaged : ndarray of bool, shape (n,)
        The clutch is engaged at the row's time.
    position_scale, force_scale : ndarray, shape (d,)
        ``s_p``, ``s_f``.
    """

    t: np.ndarray
    x_ref: np.ndarray
    offset: np.ndarray
    engaged: np.ndarray
    position_scale: np.ndarray
    force_scale: np.ndarray


def mapped_reference(trace) -> MappedReference:
    """Replay the master site's mapping over ``trace`` (its scenario's ``[mapping]``).

    Raises
    ------
    ParameterError
        ``simulation.log_every``: a trace with a clutch logged at fewer than every tick (the
        re-indexing happens at ticks that were not logged).
    """
    scenario = trace.scenario
    spec = scenario.mapping
    xm = np.asarray(trace.xm, dtype=float)
    n, d = xm.shape
    intervals = clutch_intervals(spec)
    if intervals and scenario.simulation.log_every != 1:
        raise ParameterError(f"simulation.log_every: expected 1 to replay a clutch from the "
                             f"trace, got {scenario.simulation.log_every}")
    sp = _axes("mapping.position_scale", spec.position_scale, d)
    sf = _axes("mapping.force_scale", spec.force_scale, d)
    om = _axes("mapping.master_origin", spec.master_origin, d)
    os_ = _axes("mapping.slave_origin", spec.slave_origin, d)
    t = np.asarray(trace.t, dtype=float)
    engaged = engaged_at(t, intervals)
    b = os_ - sp * om
    held = np.zeros(d)
    x_ref = np.empty((n, d))
    offset = np.empty((n, d))
    was = False
    for k in range(n):
        if engaged[k]:
            if not was:
                held = sp * xm[k] + b
            b = held - sp * xm[k]
            x_ref[k] = held
        else:
            x_ref[k] = sp * xm[k] + b
        offset[k] = b
        was = bool(engaged[k])
    return MappedReference(t, x_ref, offset, engaged, sp, sf)


__all__ = ["MappedReference", "mapped_reference"]
