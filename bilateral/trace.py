"""The result of one simulation: logged signals with named columns, and how the run ended."""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field, fields
from functools import lru_cache

import numpy as np

from .errors import MissingDependencyError
from .trace_layout import column_names


@lru_cache(maxsize=64)
def _groups(columns: tuple) -> dict:
    """Groups of a column list: name -> (indices, scalar).

    A column ``<name>_<i>`` belongs to group ``name`` when the indices of that name run
    ``0, 1, ...`` in order; a column without such a suffix (``t``, ``V``, ``V_s``) is a group of
    its own, read as shape (n,). A name whose indices do not run in order is no group (each of its
    columns stays readable by name).
    """
    found: dict[str, list] = {}
    scalar: dict[str, bool] = {}
    for i, col in enumerate(columns):
        head, sep, tail = col.rpartition("_")
        if sep and head and tail.isdigit() and str(int(tail)) == tail:
            found.setdefault(head, []).append((int(tail), i))
            scalar.setdefault(head, False)
        else:
            found.setdefault(col, []).append((None, i))
            scalar.setdefault(col, True)
    out = {}
    for name, members in found.items():
        if scalar[name]:
            if len(members) == 1 and members[0][0] is None:
                out[name] = ((members[0][1],), True)
            continue
        if [m[0] for m in members] == list(range(len(members))):
            out[name] = (tuple(m[1] for m in members), False)
    return out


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

    A group of columns reads as an item or an attribute: ``trace["xm"]`` and ``trace.xm`` are
    the ``(n, 3)`` master task position, ``trace["xm_0"]`` one column, shape (n,).
    :attr:`groups` lists the groups, derived from :attr:`columns`.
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
        groups = _groups(tuple(self.columns))
        if key in groups:
            idx, scalar = groups[key]
            if scalar:
                return self.data[:, idx[0]]
            if idx == tuple(range(idx[0], idx[0] + len(idx))):
                return self.data[:, idx[0]:idx[0] + len(idx)]
            return self.data[:, list(idx)]
        if key in self.columns:
            return self.data[:, self.columns.index(key)]
        raise KeyError(f"trace: unknown signal {key!r}; expected one of "
                       f"{', '.join(groups)} or a column such as xm_0")

    def __getattr__(self, name: str) -> np.ndarray:
        # only reached when ordinary lookup fails: a group name, or an error naming the groups
        columns = self.__dict__.get("columns")
        if name.startswith("__") or columns is None or name in _FIELD_NAMES:
            raise AttributeError(name)
        groups = _groups(tuple(columns))
        if name in groups:
            return self[name]
        raise AttributeError(f"Trace has no attribute or group {name!r}; the groups are "
                             f"{', '.join(groups)} (a single column: trace['xm_0'])")

    @property
    def groups(self) -> tuple:
        """Names of the column groups, in column order (``("t", "qm", ..., "theta")``)."""
        return tuple(_groups(tuple(self.columns)))

    @property
    def t(self) -> np.ndarray:
        """Time of each row [s], shape (n_rows,)."""
        return self.data[:, 0]

    @property
    def n_rows(self) -> int:
        return self.data.shape[0]

    def to_dict(self, groups: bool = False) -> dict:
        """The signals as a dict of arrays (copies), in column order.

        Parameters
        ----------
        groups : bool
            ``False``: one entry per column, shape (n,). ``True``: one entry per group
            (:attr:`groups`), shape (n,) for ``t`` and other single columns, (n, width) else.
        """
        if groups:
            return {name: np.array(self[name]) for name in self.groups}
        return {name: self.data[:, i].copy() for i, name in enumerate(self.columns)}

    def to_pandas(self):
        """A ``pandas.DataFrame`` indexed by ``t`` [s], one column per trace column.

        The values are copies, bit for bit those of :attr:`data`. ``DataFrame.attrs`` holds
        ``status``, ``cause``, ``t_fail`` and ``scenario_sha256``.

        Raises
        ------
        MissingDependencyError
            pandas is not installed.
        """
        try:
            import pandas as pd
        except ImportError:
            raise MissingDependencyError("Trace.to_pandas: needs pandas, which is not "
                                         "installed; expected `pip install pandas`") from None
        cols = list(self.columns)
        it = cols.index("t")
        keep = [i for i in range(len(cols)) if i != it]
        frame = pd.DataFrame(self.data[:, keep].copy(), columns=[cols[i] for i in keep],
                             index=pd.Index(self.data[:, it].copy(), name="t"))
        sha = self.scenario.sha256() if self.scenario is not None else None
        frame.attrs.update(status=self.status, cause=self.cause, t_fail=self.t_fail,
                           scenario_sha256=sha)
        return frame

    def save(self, path, format: str | None = None):
        """Write the trace atomically as CSV, Parquet, NumPy ``.npz`` or MATLAB ``.mat``.

        See :func:`bilateral.trace_io.write_trace`; the format follows the suffix unless given.
        """
        from .trace_io import write_trace

        return write_trace(self, path, format)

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


_FIELD_NAMES = frozenset(f.name for f in fields(Trace))


def _write_csv(fh, columns, data) -> None:
    fh.write(",".join(columns) + "\n")
    np.savetxt(fh, data, delimiter=",", fmt="%.17g")


def read_trace_csv(path) -> Trace:
    """Read a ``trace.csv`` written by :meth:`Trace.to_csv` (status is not stored there)."""
    import warnings

    with open(path, encoding="utf-8") as fh:
        header = next(csv.reader(fh))
        with warnings.catch_warnings():  # a trace of no rows is a header alone
            warnings.filterwarnings("ignore", "loadtxt: input contained no data")
            data = np.loadtxt(fh, delimiter=",", ndmin=2)
    if data.size == 0:
        data = np.empty((0, len(header)))
    return Trace(data=data, columns=header)
