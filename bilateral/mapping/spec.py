"""The ``[mapping]`` table: position and force scaling between master and slave, and a clutch.

Every value is per task axis: a number (every axis) or a list with one value per axis of the
arms' task (3 for the paper's planar arm; the chain arms' task dimension otherwise). The
lengths are checked against the arms when the run is built (:func:`.channel.mapping_params`);
everything else here.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import field_validator

from ..specs import Spec, VectorOrScalar, _floats


def _per_axis(value, positive: bool):
    arr = _floats(value)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.size == 0):
        raise ValueError(f"expected a number or a list with one number per task axis, got "
                         f"{value!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"expected finite values, got {value}")
    if positive and np.any(arr <= 0):
        raise ValueError(f"expected values > 0, got {value}")
    return value


class MappingSpec(Spec):
    """``[mapping]``: what the master site does to the packets it sends and receives.

    Attributes
    ----------
    position_scale : float or list of float
        ``s_p`` per task axis [-], > 0: the slave's reference is ``s_p (x_m - o_m) + o_s``,
        its velocity and acceleration ``s_p`` times the master's.
    force_scale : float or list of float
        ``s_f`` per task axis [-], > 0: the master is given ``s_f f_e``.
    master_origin, slave_origin : float or list of float
        ``o_m``, ``o_s`` [m, rad]: task coordinates (from each arm's home) that correspond.
    clutch : list of [t0, t1]
        Intervals [s] during which the clutch is engaged (``t0 <= t < t1``), sorted and not
        overlapping: the slave holds its reference, the master moves freely with no force fed
        back; on release the offset is re-indexed, so the slave continues from where it was.
    clutch_csv : str
        A recorded clutch state (CSV header ``t,clutch``; ``clutch`` 1 engaged, 0 released,
        held from each row to the next), read when the run is built; its engaged intervals
        join ``clutch``. Relative paths are read from the working folder.
    """

    position_scale: VectorOrScalar = 1.0
    force_scale: VectorOrScalar = 1.0
    master_origin: VectorOrScalar = 0.0
    slave_origin: VectorOrScalar = 0.0
    clutch: list[tuple[float, float]] = []
    clutch_csv: str = ""

    _scales = field_validator("position_scale", "force_scale")(
        classmethod(lambda cls, v: _per_axis(v, positive=True)))
    _origins = field_validator("master_origin", "slave_origin")(
        classmethod(lambda cls, v: _per_axis(v, positive=False)))

    @field_validator("clutch")
    @classmethod
    def _intervals(cls, v):
        check_intervals(v)
        return v

    @property
    def is_identity(self) -> bool:
        """True when the mapping changes nothing (unit scales, zero origins, no clutch): the
        run then uses the channel as it is, and its trace is that of a scenario without
        ``[mapping]``."""
        return (np.all(np.asarray(self.position_scale, float) == 1.0)
                and np.all(np.asarray(self.force_scale, float) == 1.0)
                and np.all(np.asarray(self.master_origin, float) == 0.0)
                and np.all(np.asarray(self.slave_origin, float) == 0.0)
                and not self.clutch and not self.clutch_csv)


def check_intervals(intervals) -> None:
    """Raise ``ValueError`` (no key: the caller names it) unless ``intervals`` are finite
    ``[t0, t1]`` pairs with ``0 <= t0 < t1``, sorted and not overlapping."""
    prev_end = -math.inf
    for i, (t0, t1) in enumerate(intervals):
        if not (math.isfinite(t0) and math.isfinite(t1)):
            raise ValueError(f"interval {i}: expected finite times [s], got [{t0}, {t1}]")
        if t0 < 0 or t1 <= t0:
            raise ValueError(f"interval {i}: expected 0 <= t0 < t1 [s], got [{t0}, {t1}]")
        if t0 < prev_end:
            raise ValueError(f"interval {i}: [{t0}, {t1}] starts before the previous one ends "
                             f"({prev_end}); expected intervals sorted by time and not "
                             "overlapping")
        prev_end = t1
