"""``trace.npz``: one NumPy array per trace column, shape (n,), and ``meta_*`` entries.

``np.load(path)["xm_0"]`` is a column; ``meta_columns`` gives their order, and the other
``meta_<key>`` entries the metadata of :data:`~bilateral.trace_io.metadata.META_KEYS`
(strings as 0-d unicode arrays, floats as float64). Nothing is pickled: ``np.load`` needs no
``allow_pickle``.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

PREFIX = "meta_"


def check_columns(columns, where: str = "npz") -> None:
    """Raises ``ParameterError`` for a column name that a metadata entry would overwrite."""
    from ..errors import ParameterError

    for name in columns:
        if name.startswith(PREFIX):
            raise ParameterError(f"{where}: column {name!r}: expected a name not starting with "
                                 f"{PREFIX!r} (reserved for metadata entries)")


def meta_entries(meta: dict) -> dict:
    """The ``meta_*`` entries of ``meta`` as arrays."""
    out = {}
    for key, value in meta.items():
        if key == "columns":
            arr = np.array([str(c) for c in value], dtype=np.str_)
        elif key in ("last_state",):
            arr = np.asarray(value, dtype=np.float64)
        elif key == "format_version":
            arr = np.asarray(value, dtype=np.int64)
        elif isinstance(value, str):
            arr = np.asarray(value, dtype=np.str_)
        else:
            arr = np.asarray(value, dtype=np.float64)
        out[PREFIX + key] = arr
    return out


def to_bytes(trace, meta: dict) -> bytes:
    check_columns(trace.columns)
    entries = {name: np.ascontiguousarray(trace.data[:, i], dtype=np.float64)
               for i, name in enumerate(trace.columns)}
    entries.update(meta_entries(meta))
    buf = io.BytesIO()
    np.savez(buf, **entries)
    return buf.getvalue()


def read(path: Path):
    """Read a ``.npz`` trace written by :func:`to_bytes`.

    Raises
    ------
    ParameterError
        No ``meta_columns`` entry (not a trace file), or a listed column is missing.
    """
    from ..errors import ParameterError
    from .metadata import trace_from_parts

    with np.load(path, allow_pickle=False) as z:
        names = set(z.files)
        if PREFIX + "columns" not in names:
            raise ParameterError(f"{path}: expected a bilateral trace (an entry "
                                 f"{PREFIX}columns), got entries {sorted(names)[:8]}")
        columns = [str(c) for c in z[PREFIX + "columns"]]
        missing = [c for c in columns if c not in names]
        if missing:
            raise ParameterError(f"{path}: column {missing[0]!r}: listed in {PREFIX}columns "
                                 "but missing; expected one entry per column")
        n = z[columns[0]].shape[0] if columns else 0
        data = np.empty((n, len(columns)), dtype=np.float64)
        for i, c in enumerate(columns):
            data[:, i] = z[c]
        meta = {}
        for name in names:
            if name.startswith(PREFIX):
                value = z[name]
                meta[name[len(PREFIX):]] = (value.tolist() if value.ndim else value.item())
    meta["columns"] = columns
    return trace_from_parts(data, meta, str(path))
