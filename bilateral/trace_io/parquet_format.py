"""``trace.parquet``: one float64 column per trace column, metadata in the schema.

The schema's key-value metadata holds one entry, ``bilateral``: a JSON object with every
entry of :data:`~bilateral.trace_io.metadata.META_KEYS`. Written with pyarrow; any Parquet
reader (pandas, polars, Arrow, DuckDB, Spark) reads the columns.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .metadata import metadata_from_json, metadata_to_json

META_KEY = b"bilateral"


def to_bytes(trace, meta: dict) -> bytes:
    import pyarrow as pa
    import pyarrow.parquet as pq

    arrays = [pa.array(np.ascontiguousarray(trace.data[:, i], dtype=np.float64))
              for i in range(len(trace.columns))]
    table = pa.Table.from_arrays(arrays, names=list(trace.columns))
    table = table.replace_schema_metadata({META_KEY: metadata_to_json(meta).encode("utf-8")})
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    return sink.getvalue().to_pybytes()


def read(path: Path):
    """Read a Parquet trace; a file without ``bilateral`` metadata reads with default status.

    Raises
    ------
    ParameterError
        A column is not float64 or holds nulls.
    """
    import pyarrow.parquet as pq

    from ..errors import ParameterError
    from .metadata import trace_from_parts

    table = pq.read_table(path)
    columns = []
    for name, col in zip(table.column_names, table.columns):
        if str(col.type) != "double":
            raise ParameterError(f"{path}: column {name!r}: expected float64 (double), got "
                                 f"{col.type}")
        if col.null_count:
            raise ParameterError(f"{path}: column {name!r}: expected numbers, got "
                                 f"{col.null_count} null values")
        columns.append(col.to_numpy())
    data = (np.column_stack(columns) if columns else np.empty((table.num_rows, 0)))
    data = np.ascontiguousarray(data, dtype=np.float64)
    raw = (table.schema.metadata or {}).get(META_KEY)
    meta = metadata_from_json(raw.decode("utf-8")) if raw else {}
    meta["columns"] = list(table.column_names)
    return trace_from_parts(data, meta, str(path))
