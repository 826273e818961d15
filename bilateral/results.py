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
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)  # as open() would create it, not mkstemp's 0600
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


RUN_FILES = ("metrics.json", "trace.csv", "trace.parquet", "trace.npz", "trace.mat",
             "scenario.toml", "position.png", "error.png", "velocity.png", "force.png", "xy.png",
             "theta.png", "sliding.png", "storage.png")
"""Every file ``bilateral run`` may write; ``metrics.json`` first, since it marks completion."""


def _read_json_dict(path: Path):
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def prepare_out_dir(out, scenario, force: bool = False) -> Path:
    """Create ``out`` for a run of ``scenario`` and clear the previous run's files.

    Refuses (``ScenarioError``) a folder holding another scenario's result unless ``force``.
    Every file an earlier run wrote is removed, ``metrics.json`` first, so until the new run
    completes the folder holds nothing that looks like a result.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ScenarioError(f"--out {str(out)!r}: is a file; expected a folder")
    metrics = out / "metrics.json"
    old = _read_json_dict(metrics) if metrics.exists() else None
    if metrics.exists() and not force:
        prov = old.get("provenance") if old else None
        old_sha = prov.get("scenario_sha256") if isinstance(prov, dict) else None
        if old_sha != scenario.sha256():
            which = prov.get("scenario") if isinstance(prov, dict) else "unreadable"
            raise ScenarioError(
                f"--out {str(out)!r}: holds the result of another scenario ({which}); "
                "expected an empty folder, the same scenario, or --force")
    out.mkdir(parents=True, exist_ok=True)
    listed = old.get("files", []) if old else []
    names = list(RUN_FILES) + [n for n in listed if isinstance(n, str) and "/" not in n
                                and n not in RUN_FILES]
    for name in names:
        target = out / name
        if target.is_file():
            target.unlink()
    return out
