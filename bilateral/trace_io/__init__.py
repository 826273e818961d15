"""Trace files in four formats: CSV, Parquet, NumPy ``.npz`` and MATLAB ``.mat``.

Every writer works over ``trace.columns`` (never over fixed names), writes through a temporary
file and a rename (:func:`bilateral.results.atomic_write_bytes`), and every format but CSV
records the run's status, cause, ``t_fail``, last state, wall time, the scenario's SHA-256, the
provenance and the resolved scenario itself. :func:`read_trace` reads any of them back into a
:class:`~bilateral.trace.Trace` whose ``data`` is bit for bit the one written. The layout of
each file is in ``docs/formats.md``.

>>> import bilateral
>>> trace = bilateral.simulate(bilateral.load_scenario("paper-fig4",
...                                                    {"simulation.duration": 0.01}))
>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "trace.npz"
>>> _ = write_trace(trace, path)
>>> bool((read_trace(path).data == trace.data).all())
True
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

from ..errors import ParameterError
from . import csv_format, mat_format, npz_format, parquet_format
from .metadata import trace_metadata


class TraceFormat(NamedTuple):
    """One trace file format.

    Attributes
    ----------
    name : str
        What ``--format`` takes.
    suffix : str
        The file's suffix, with the dot; ``bilateral run`` writes ``trace<suffix>``.
    to_bytes : callable
        ``(trace, metadata dict) -> bytes``, the whole file.
    read : callable
        ``(path) -> Trace``.
    """

    name: str
    suffix: str
    to_bytes: object
    read: object


FORMATS = {
    "csv": TraceFormat("csv", ".csv", csv_format.to_bytes, csv_format.read),
    "parquet": TraceFormat("parquet", ".parquet", parquet_format.to_bytes, parquet_format.read),
    "npz": TraceFormat("npz", ".npz", npz_format.to_bytes, npz_format.read),
    "mat": TraceFormat("mat", ".mat", mat_format.to_bytes, mat_format.read),
}
"""The trace formats by name, in the order documented."""

DEFAULT_FORMATS = ("csv",)


def trace_file_name(fmt: str) -> str:
    """The file name ``bilateral run`` gives a trace in format ``fmt`` (``trace.parquet``)."""
    return "trace" + _format(fmt, "format").suffix


def _format(name, field: str) -> TraceFormat:
    if not isinstance(name, str) or name not in FORMATS:
        raise ParameterError(f"{field}: unknown trace format {name!r}; expected one of "
                             f"{', '.join(FORMATS)}")
    return FORMATS[name]


def parse_formats(values, field: str = "formats") -> tuple:
    """Formats from names and comma lists (``["csv,npz", "mat"]``), duplicates dropped.

    ``None`` gives :data:`DEFAULT_FORMATS`; an empty list gives ``()`` (no trace).

    Raises
    ------
    ParameterError
        An unknown or empty name.
    """
    if values is None:
        return DEFAULT_FORMATS
    if isinstance(values, str):
        values = [values]
    out = []
    for value in values:
        for part in str(value).split(","):
            name = part.strip().lower()
            if not name:
                raise ParameterError(f"{field}: empty format name in {value!r}; expected a "
                                     f"comma list of {', '.join(FORMATS)}")
            _format(name, field)
            if name not in out:
                out.append(name)
    return tuple(out)


def format_of(path, format: str | None = None) -> str:
    """The format named, or the one the suffix of ``path`` says.

    Raises
    ------
    ParameterError
        Unknown format, or no format given and an unknown suffix.
    """
    if format is not None:
        return _format(format, "format").name
    suffix = Path(path).suffix.lower()
    for fmt in FORMATS.values():
        if fmt.suffix == suffix:
            return fmt.name
    raise ParameterError(f"{str(path)!r}: unknown trace file suffix {suffix!r}; expected one of "
                         f"{', '.join(f.suffix for f in FORMATS.values())} or format=")


def _check_columns(trace) -> None:
    cols = list(trace.columns)
    if len(cols) != trace.data.shape[1]:
        raise ParameterError(f"trace.columns: expected {trace.data.shape[1]} names (one per "
                             f"column of data), got {len(cols)}")
    seen = set()
    for c in cols:
        if not isinstance(c, str) or not c:
            raise ParameterError(f"trace.columns: expected non-empty names, got {c!r}")
        if c in seen:
            raise ParameterError(f"trace.columns: column {c!r} appears twice; expected "
                                 "unique names")
        seen.add(c)
    if "t" not in seen:
        raise ParameterError("trace.columns: expected a time column 't', got "
                             f"{', '.join(cols[:6])}...")


def trace_bytes(trace, format: str) -> bytes:
    """The whole file of ``trace`` in ``format``, as bytes."""
    _check_columns(trace)
    fmt = _format(format, "format")
    return fmt.to_bytes(trace, trace_metadata(trace))


def write_trace(trace, path, format: str | None = None) -> Path:
    """Write ``trace`` to ``path`` atomically.

    Parameters
    ----------
    trace : Trace
    path : str or Path
    format : {"csv", "parquet", "npz", "mat"}, optional
        Default: from the suffix of ``path``.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ParameterError
        Unknown format or suffix; column names that the format cannot hold (duplicates, a
        ``meta_`` prefix, an invalid MATLAB name).
    """
    from ..results import atomic_write_bytes

    data = trace_bytes(trace, format_of(path, format))
    return atomic_write_bytes(path, data)


def read_trace(path, format: str | None = None, *, sidecar: bool = True):
    """Read a trace file of any format back into a :class:`~bilateral.trace.Trace`.

    Parameters
    ----------
    path : str or Path
    format : {"csv", "parquet", "npz", "mat"}, optional
        Default: from the suffix.
    sidecar : bool
        For CSV, which holds no metadata: take status, cause, ``t_fail``, wall time and the
        scenario from the ``metrics.json`` and ``scenario.toml`` of the run folder when its
        ``metrics.json`` lists the file.

    Returns
    -------
    Trace
        ``data`` bit for bit as written; ``scenario`` the recorded one (None when absent or
        when it no longer validates to the recorded SHA-256, with a warning).

    Raises
    ------
    ParameterError
        Unknown format, or a file that is not a trace of that format.
    FileNotFoundError
        No such file.
    """
    name = format_of(path, format)
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(2, "No such trace file", str(path))
    if name == "csv":
        return csv_format.read(path, sidecar=sidecar)
    return FORMATS[name].read(path)


__all__ = ["FORMATS", "DEFAULT_FORMATS", "TraceFormat", "format_of", "parse_formats",
           "read_trace", "trace_bytes", "trace_file_name", "write_trace"]
