"""The clutch's engaged intervals: from ``mapping.clutch`` and a recorded ``mapping.clutch_csv``."""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..interaction.csv_table import read_table
from .spec import MappingSpec


def intervals_from_states(rows: np.ndarray, key: str, path: str) -> list[tuple[float, float]]:
    """The engaged intervals of a recorded clutch state: rows ``(t, clutch)``, ``clutch`` 1
    (engaged) or 0 (released), each held until the next row's time; the last row's state
    holds for ever (an interval ending at ``inf``).

    Raises
    ------
    ParameterError
        ``<key>: '<path>': line <n>: expected clutch 0 or 1, ...``.
    """
    out = []
    start = None
    for i, (t, state) in enumerate(rows[:, :2]):
        if state not in (0.0, 1.0):
            raise ParameterError(f"{key}: {path!r}: line {i + 2}: expected clutch 0 or 1, got "
                                 f"{state:g}")
        if state == 1.0 and start is None:
            start = float(t)
        elif state == 0.0 and start is not None:
            out.append((start, float(t)))
            start = None
    if start is not None:
        out.append((start, float("inf")))
    return out


def read_clutch_csv(path: str) -> list[tuple[float, float]]:
    """The engaged intervals of the file ``mapping.clutch_csv`` (header ``t,clutch``)."""
    rows = read_table(path, "mapping.clutch_csv", (("t", "clutch"),))
    return intervals_from_states(rows, "mapping.clutch_csv", path)


def merge(a, b) -> list[tuple[float, float]]:
    """The union of two lists of intervals, sorted and disjoint (touching ones joined)."""
    out: list[list[float]] = []
    for t0, t1 in sorted([*a, *b]):
        if out and t0 <= out[-1][1]:
            out[-1][1] = max(out[-1][1], t1)
        else:
            out.append([t0, t1])
    return [(t0, t1) for t0, t1 in out]


def clutch_intervals(spec: MappingSpec) -> list[tuple[float, float]]:
    """Every engaged interval of ``spec`` (``clutch`` and the file's), sorted and disjoint."""
    recorded = read_clutch_csv(spec.clutch_csv) if spec.clutch_csv else []
    return merge([tuple(map(float, iv)) for iv in spec.clutch], recorded)


def engaged_at(t: np.ndarray, intervals) -> np.ndarray:
    """Whether the clutch is engaged at times ``t`` [s] (``t0 <= t < t1``), shape of ``t``."""
    t = np.asarray(t, dtype=float)
    out = np.zeros(t.shape, dtype=bool)
    for t0, t1 in intervals:
        out |= (t >= t0) & (t < t1)
    return out


__all__ = ["clutch_intervals", "engaged_at", "intervals_from_states", "merge", "read_clutch_csv"]
