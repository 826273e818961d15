"""``trace.csv``: a header row and ``%.17g`` numbers, the bytes ``Trace.csv_text`` gives.

CSV has no place for metadata. :func:`read` takes the status and the scenario from the run
folder instead, when the file is one that folder's ``metrics.json`` lists.
"""

from __future__ import annotations

import json
from pathlib import Path

from .metadata import decode_float


def to_bytes(trace, meta: dict) -> bytes:
    return trace.csv_text().encode("utf-8")


def _sidecar(path: Path):
    """``(metrics, scenario)`` of the run folder holding ``path``, or ``(None, None)``."""
    from ..errors import ScenarioError
    from ..scenario import load_scenario

    metrics_path = path.parent / "metrics.json"
    try:
        metrics = json.loads(metrics_path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None, None
    if not isinstance(metrics, dict) or path.name not in (metrics.get("files") or []):
        return None, None
    scenario = None
    prov = metrics.get("provenance") if isinstance(metrics.get("provenance"), dict) else {}
    toml = path.parent / "scenario.toml"
    if toml.is_file():
        try:
            candidate = load_scenario(toml)
        except ScenarioError:
            candidate = None
        if candidate is not None and candidate.sha256() == prov.get("scenario_sha256"):
            scenario = candidate
    return metrics, scenario


def read(path: Path, sidecar: bool = True):
    """Read a trace CSV; with ``sidecar``, status, cause, ``t_fail``, wall time and scenario
    come from the ``metrics.json`` and ``scenario.toml`` beside it when that ``metrics.json``
    lists the file (the scenario only when its SHA-256 matches the recorded one)."""
    from dataclasses import replace

    from ..trace import read_trace_csv

    trace = read_trace_csv(path)
    if not sidecar:
        return trace
    metrics, scenario = _sidecar(Path(path))
    if metrics is None:
        return trace
    return replace(trace, status=str(metrics.get("status", "ok")),
                   cause=str(metrics.get("cause", "")),
                   t_fail=decode_float(metrics.get("t_fail")),
                   wall_time_s=decode_float(metrics.get("wall_time_s")), scenario=scenario)
