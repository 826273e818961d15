"""Where numba keeps compiled code: one folder per version of this package's sources.

numba's on-disk cache (``cache=True``) checks only the modification time of the file that
defines each function, not of the functions it calls in other files, so an edited kernel can
leave a caller's stale machine code in use. Keying the cache folder on a hash of every source
file of the package rules that out. The base folder is ``$NUMBA_CACHE_DIR`` if set, else
``~/.cache/bilateral/numba`` (or ``$XDG_CACHE_HOME/bilateral/numba``).

This module must run before numba reads its configuration, so ``bilateral/__init__.py``
imports it first.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

_BASE_VAR = "BILATERAL_NUMBA_CACHE_BASE"


def source_hash() -> str:
    """SHA-1 (first 16 hex digits) of every ``.py`` file of the package, in path order."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha1()
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def configure() -> str:
    """Point ``NUMBA_CACHE_DIR`` at ``<base>/<source hash>``; returns that folder."""
    base = os.environ.get(_BASE_VAR) or os.environ.get("NUMBA_CACHE_DIR")
    if not base:
        xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        base = str(Path(xdg) / "bilateral" / "numba")
    os.environ[_BASE_VAR] = base  # children (subprocesses, workers) key on the same base
    folder = str(Path(base) / source_hash())
    os.environ["NUMBA_CACHE_DIR"] = folder
    if "numba" in sys.modules:  # numba already read its configuration: make it read it again
        from numba.core import config

        config.reload_config()
    return folder


CACHE_DIR = configure()
