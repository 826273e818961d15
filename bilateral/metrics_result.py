"""The metrics of one run as a read-only mapping: numbers for scalars, arrays for vectors.

:func:`bilateral.compute_metrics` returns a :class:`Metrics`. Vector entries (RMS errors per
axis, ...) are read-only float64 arrays, so ``m["rms_position_error"] * 1000`` is in
millimetres; :meth:`Metrics.to_json_dict` is the plain JSON form ``metrics.json`` holds.
"""

from __future__ import annotations

import copy
import numbers
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np


def _is_number_list(value) -> bool:
    return (isinstance(value, list) and len(value) > 0
            and all(v is None or (isinstance(v, numbers.Real) and not isinstance(v, bool))
                    for v in value))


def _python_value(value):
    if _is_number_list(value):
        arr = np.array([np.nan if v is None else v for v in value], dtype=np.float64)
        arr.flags.writeable = False
        return arr
    if isinstance(value, list):
        return tuple(_python_value(v) for v in value)
    if isinstance(value, dict):
        return MappingProxyType({k: _python_value(v) for k, v in value.items()})
    return value


class Metrics(Mapping):
    """Metrics of one run (keys and meaning in ``docs/formats.md``, section ``metrics.json``).

    A read-only mapping in the order of ``metrics.json``; every key is also an attribute
    (``m.rms_position_error``). Values:

    - a vector (a list of numbers in JSON) is a read-only float64 ndarray, NaN where the JSON
      has ``null``;
    - a scalar is a float, int or str, ``None`` where undefined (as ``null`` in JSON);
    - ``files`` is a tuple of str, ``provenance`` a read-only mapping.

    Parameters
    ----------
    entries : mapping
        The JSON form (what :meth:`to_json_dict` returns, or a loaded ``metrics.json``).

    Examples
    --------
    >>> m = Metrics({"status": "ok", "rms_position_error": [0.001, 0.002, None]})
    >>> m["rms_position_error"] * 1000
    array([ 1.,  2., nan])
    >>> m.status
    'ok'
    """

    __slots__ = ("_json", "_values")

    def __init__(self, entries: Mapping):
        json_form = copy.deepcopy(dict(entries))
        object.__setattr__(self, "_json", json_form)
        object.__setattr__(self, "_values", {k: _python_value(v) for k, v in json_form.items()})

    def __getitem__(self, key):
        return self._values[key]

    def __iter__(self):
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __getattr__(self, name: str):
        if name.startswith("_"):
            raise AttributeError(name)
        values = object.__getattribute__(self, "_values")
        if name in values:
            return values[name]
        raise AttributeError(f"Metrics has no entry {name!r}; expected one of "
                             f"{', '.join(values)}")

    def __setattr__(self, name, value):
        raise AttributeError(f"Metrics is read-only; use replace({name}=...) for a copy with "
                             f"{name!r} set")

    def __eq__(self, other):
        if isinstance(other, Metrics):
            return self._json == other._json
        return NotImplemented

    __hash__ = None

    def __reduce__(self):
        return (Metrics, (self._json,))

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self._values.items())
        return f"Metrics({inner})"

    def to_json_dict(self) -> dict:
        """The JSON form: lists for vectors, ``None`` for undefined numbers (a new copy)."""
        return copy.deepcopy(self._json)

    def replace(self, **entries) -> "Metrics":
        """A copy with ``entries`` (JSON form) set or added at the end."""
        data = self.to_json_dict()
        data.update(copy.deepcopy(entries))
        return Metrics(data)
