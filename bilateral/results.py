"""Writing results so that nothing incomplete ever looks complete.

Every file is written to a temporary name in the same folder and renamed into place
(``os.replace`` is atomic on POSIX). A run's ``metrics.json`` is written last: a folder whose
``metrics.json`` says ``"status": "ok"`` holds a complete result.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from .errors import ScenarioError


def atomic_write_bytes(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def atomic_write_text(path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path, data) -> Path:
    """Write ``data`` as indented JSON atomically (NaN is written as null by the caller)."""
    return atomic_write_text(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def save_figure(fig, path, **kwargs) -> Path:
    """Save a matplotlib figure atomically (format from the suffix) and close it."""
    import io

    import matplotlib.pyplot as plt

    path = Path(path)
    buf = io.BytesIO()
    fig.savefig(buf, format=path.suffix.lstrip(".") or "png", dpi=kwargs.pop("dpi", 120),
                bbox_inches="tight", **kwargs)
    plt.close(fig)
    return atomic_write_bytes(path, buf.getvalue())


def prepare_out_dir(out, scenario, force: bool = False) -> Path:
    """Create ``out``; refuse (``ScenarioError``) to reuse a folder holding another scenario's
    result unless ``force``. An earlier result of the same scenario is marked stale first."""
    out = Path(out)
    metrics = out / "metrics.json"
    if metrics.exists() and not force:
        try:
            old = json.loads(metrics.read_text(encoding="utf-8"))
            old_sha = old.get("provenance", {}).get("scenario_sha256")
        except (OSError, ValueError):
            old_sha = None
        if old_sha != scenario.sha256():
            raise ScenarioError(
                f"--out {str(out)!r}: holds the result of another scenario "
                f"({old.get('provenance', {}).get('scenario') if old_sha else 'unreadable'}); "
                "expected an empty folder, the same scenario, or --force")
    out.mkdir(parents=True, exist_ok=True)
    if metrics.exists():
        metrics.unlink()  # until the new run completes, the folder holds no complete result
    return out
