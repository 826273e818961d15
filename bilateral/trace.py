"""The result of one simulation: logged signals with named columns, and how the run ended."""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field

import numpy as np

from .trace_layout import GROUPS, OFFSETS, column_names


@dataclass(frozen=True)
class Trace:
    """Logged signals of one run.

    Attributes
    ----------
    data : ndarray, shape (n_rows, n_columns)
        One row per logged control tick; columns as in :data:`columns`.
    columns : list of str
        ``t``, ``qm_0..2``, ... (see ``docs/formats.md``).
    status : str
        ``"ok"`` or ``"diverged"``.
    cause : str
        Why the run stopped early (empty when ``status == "ok"``).
    t_fail : float
        Time of the failure [s] (NaN when none).
    last_state : ndarray, shape (12,)
        The last good plant state ``(q_m, qd_m, q_s, qd_s)``.
    scenario : Scenario or None
        The scenario that produced it.
    wall_time_s : float
        Wall-clock time of the compiled loop [s].
    """

    data: np.ndarray
    status: str = "ok"
    cause: str = ""
    t_fail: float = float("nan")
    last_state: np.ndarray = field(default_factory=lambda: np.full(12, np.nan))
    scenario: object = None
    wall_time_s: float = float("nan")
    columns: list = field(default_factory=column_names)

    def __getitem__(self, key: str) -> np.ndarray:
        """A group (``"xm"`` -> shape (n, 3)), a column (``"xm_0"`` -> shape (n,)), or ``"t"``."""
        if key in OFFSETS:
            width = dict((g[0], g[1]) for g in GROUPS)[key]
            col = OFFSETS[key]
            return self.data[:, col] if width == 1 else self.data[:, col:col + width]
        if key in self.columns:
            return self.data[:, self.columns.index(key)]
        raise KeyError(f"trace: unknown signal {key!r}; expected one of "
                       f"{', '.join(g[0] for g in GROUPS)} or a column such as xm_0")

    @property
    def t(self) -> np.ndarray:
        """Time of each row [s], shape (n_rows,)."""
        return self.data[:, 0]

    @property
    def n_rows(self) -> int:
        return self.data.shape[0]

    def to_csv(self, path_or_file) -> None:
        """Write the trace as CSV with a header row (full float64 precision)."""
        if hasattr(path_or_file, "write"):
            _write_csv(path_or_file, self.columns, self.data)
        else:
            with open(path_or_file, "w", newline="", encoding="utf-8") as fh:
                _write_csv(fh, self.columns, self.data)

    def csv_text(self) -> str:
        """The CSV text of :meth:`to_csv`."""
        buf = io.StringIO()
        _write_csv(buf, self.columns, self.data)
        return buf.getvalue()


def _write_csv(fh, columns, data) -> None:
    fh.write(",".join(columns) + "\n")
    np.savetxt(fh, data, delimiter=",", fmt="%.17g")


def read_trace_csv(path) -> Trace:
    """Read a ``trace.csv`` written by :meth:`Trace.to_csv` (status is not stored there)."""
    with open(path, encoding="utf-8") as fh:
        header = next(csv.reader(fh))
        data = np.loadtxt(fh, delimiter=",", ndmin=2)
    return Trace(data=data, columns=header)
