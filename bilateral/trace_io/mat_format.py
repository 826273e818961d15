"""``trace.mat``: MATLAB (level 5) file, one ``n x 1`` double variable per trace column.

Flat variables, named as the columns (``t``, ``xm_0``, ...), so ``load('trace.mat')`` puts
them in the workspace; the metadata are ``meta_<key>`` variables (strings as char arrays,
``meta_columns`` a cell array of char, ``meta_provenance`` and ``meta_scenario`` JSON text for
``jsondecode``). A column name must be a valid MATLAB variable name. Written with
``scipy.io.savemat``.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np

from .npz_format import PREFIX

MATLAB_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,62}\Z")
"""A MATLAB variable name: a letter, then letters, digits and underscores, at most 63."""


def check_columns(columns) -> None:
    """Raises ``ParameterError`` for a column that cannot be a MATLAB variable."""
    from ..errors import ParameterError
    from .npz_format import check_columns as reserved

    reserved(columns, "mat")
    for name in columns:
        if not MATLAB_NAME.match(name):
            raise ParameterError(f"mat: column {name!r}: expected a MATLAB variable name (a "
                                 "letter, then letters, digits or _, at most 63 characters)")


def to_bytes(trace, meta: dict) -> bytes:
    from scipy.io import savemat

    check_columns(trace.columns)
    mdict = {name: np.ascontiguousarray(trace.data[:, i], dtype=np.float64)
             for i, name in enumerate(trace.columns)}
    for key, value in meta.items():
        if key == "columns":
            cell = np.empty((len(value), 1), dtype=object)
            for i, c in enumerate(value):
                cell[i, 0] = str(c)
            mdict[PREFIX + key] = cell
        elif key == "last_state":
            mdict[PREFIX + key] = np.asarray(value, dtype=np.float64)
        elif isinstance(value, str):
            mdict[PREFIX + key] = value
        else:
            mdict[PREFIX + key] = np.float64(value)
    buf = io.BytesIO()
    savemat(buf, mdict, format="5", oned_as="column")
    return buf.getvalue()


def _text(value) -> str:
    arr = np.asarray(value)
    return "" if arr.size == 0 else str(arr.ravel()[0])


def read(path: Path):
    """Read a ``.mat`` trace written by :func:`to_bytes`.

    Raises
    ------
    ParameterError
        No ``meta_columns`` variable (not a trace file), or a listed column is missing.
    """
    from scipy.io import loadmat

    from ..errors import ParameterError
    from .metadata import trace_from_parts

    m = loadmat(path, chars_as_strings=True, squeeze_me=False)
    if PREFIX + "columns" not in m:
        names = sorted(k for k in m if not k.startswith("__"))
        raise ParameterError(f"{path}: expected a bilateral trace (a variable {PREFIX}columns), "
                             f"got variables {names[:8]}")
    columns = [_text(c) for c in np.asarray(m[PREFIX + "columns"]).ravel()]
    missing = [c for c in columns if c not in m]
    if missing:
        raise ParameterError(f"{path}: column {missing[0]!r}: listed in {PREFIX}columns but "
                             "missing; expected one variable per column")
    n = np.asarray(m[columns[0]]).size if columns else 0
    data = np.empty((n, len(columns)), dtype=np.float64)
    for i, c in enumerate(columns):
        data[:, i] = np.asarray(m[c], dtype=np.float64).ravel()
    meta = {}
    for key, value in m.items():
        if not key.startswith(PREFIX) or key == PREFIX + "columns":
            continue
        arr = np.asarray(value)
        name = key[len(PREFIX):]
        if arr.dtype.kind == "U":
            meta[name] = _text(arr)
        elif name == "last_state":
            meta[name] = arr.ravel().tolist()
        elif name == "format_version":
            meta[name] = int(arr.ravel()[0])
        else:
            meta[name] = float(arr.ravel()[0])
    meta["columns"] = columns
    return trace_from_parts(data, meta, str(path))
