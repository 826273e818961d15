"""What a trace file records besides its columns: how the run ended and what produced it.

The same entries go into every format that can hold them (Parquet schema metadata, ``.npz``
entries, ``.mat`` variables); ``docs/formats.md`` lists them. Floats are kept exactly: binary
formats store the float64 itself, JSON text stores Python's shortest round-tripping ``repr``
(``null`` for NaN, ``"inf"`` / ``"-inf"`` for infinities).
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np

FORMAT_VERSION = 1
"""Version of the metadata layout; a reader refuses files from a newer one."""

META_KEYS = ("format_version", "columns", "status", "cause", "t_fail", "last_state",
             "wall_time_s", "scenario_sha256", "provenance", "scenario")
"""Every metadata entry, in the order written."""


def canonical_scenario_json(scenario) -> str:
    """The resolved scenario as the canonical JSON whose SHA-256 is ``scenario.sha256()``."""
    return json.dumps(scenario.resolved(), sort_keys=True, separators=(",", ":"))


def trace_metadata(trace) -> dict:
    """Metadata of ``trace`` as Python values: str, float, list of float, int.

    ``provenance`` and ``scenario`` are JSON text (empty when the trace has no scenario).
    """
    from ..metrics import provenance

    scenario = trace.scenario
    return {
        "format_version": FORMAT_VERSION,
        "columns": [str(c) for c in trace.columns],
        "status": str(trace.status),
        "cause": str(trace.cause),
        "t_fail": float(trace.t_fail),
        "last_state": [float(v) for v in np.asarray(trace.last_state, float).ravel()],
        "wall_time_s": float(trace.wall_time_s),
        "scenario_sha256": scenario.sha256() if scenario is not None else "",
        "provenance": json.dumps(provenance(scenario)),
        "scenario": canonical_scenario_json(scenario) if scenario is not None else "",
    }


def encode_float(x: float):
    """A float as a JSON value that decodes to the same float (NaN -> null)."""
    if math.isnan(x):
        return None
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def decode_float(v) -> float:
    """Inverse of :func:`encode_float`."""
    if v is None:
        return float("nan")
    return float(v)


def metadata_to_json(meta: dict) -> str:
    """``meta`` as one JSON object (the Parquet schema metadata ``bilateral``)."""
    out = dict(meta)
    for key in ("t_fail", "wall_time_s"):
        out[key] = encode_float(out[key])
    out["last_state"] = [encode_float(v) for v in out["last_state"]]
    return json.dumps(out, allow_nan=False)


def metadata_from_json(text: str) -> dict:
    """Inverse of :func:`metadata_to_json`."""
    meta = json.loads(text)
    for key in ("t_fail", "wall_time_s"):
        meta[key] = decode_float(meta.get(key))
    meta["last_state"] = [decode_float(v) for v in meta.get("last_state", [])]
    return meta


def check_version(meta: dict, where: str) -> None:
    """Refuse metadata written by a newer layout than this package reads.

    Raises
    ------
    ParameterError
        ``format_version`` is newer than :data:`FORMAT_VERSION` or not an integer.
    """
    from ..errors import ParameterError

    version = meta.get("format_version", FORMAT_VERSION)
    if not isinstance(version, int) or isinstance(version, bool) or version > FORMAT_VERSION:
        raise ParameterError(f"{where}: format_version: expected an integer <= "
                             f"{FORMAT_VERSION} (this package's trace layout), got {version!r}")


def scenario_from_metadata(meta: dict, where: str):
    """The scenario recorded in ``meta``, or None (with a warning when it cannot be trusted).

    A recorded scenario that no longer validates, or whose SHA-256 differs from the recorded
    one (written by another version of the schema), is not attached: a warning says why.
    """
    from ..errors import ScenarioError
    from ..scenario import validate_scenario

    text = meta.get("scenario") or ""
    if not text:
        return None
    try:
        scenario = validate_scenario(json.loads(text))
    except (ScenarioError, ValueError) as exc:
        warnings.warn(f"{where}: the recorded scenario does not validate ({exc}); the trace is "
                      "read without it", stacklevel=3)
        return None
    if scenario.sha256() != meta.get("scenario_sha256"):
        warnings.warn(f"{where}: the recorded scenario's SHA-256 {scenario.sha256()[:12]}... "
                      f"differs from the recorded scenario_sha256 "
                      f"{str(meta.get('scenario_sha256'))[:12]}...; the trace is read without it",
                      stacklevel=3)
        return None
    return scenario


def trace_from_parts(data: np.ndarray, meta: dict, where: str):
    """A :class:`~bilateral.trace.Trace` from its columns and metadata."""
    from ..trace import Trace

    check_version(meta, where)
    last = np.asarray(meta.get("last_state") or [float("nan")] * 12, dtype=float)
    return Trace(data=data, status=str(meta.get("status", "ok")),
                 cause=str(meta.get("cause", "")),
                 t_fail=float(meta.get("t_fail", float("nan"))), last_state=last,
                 scenario=scenario_from_metadata(meta, where),
                 wall_time_s=float(meta.get("wall_time_s", float("nan"))),
                 columns=list(meta["columns"]))
