"""Where numba keeps compiled code: one folder per version of this package's sources.

numba's on-disk cache (``cache=True``) checks only the modification time of the file that
defines each function, not of the functions it calls in other files, so an edited kernel can
leave a caller's stale machine code in use. Keying the cache folder on a hash of every source
file of the package rules that out. The base folder is ``$BILATERAL_NUMBA_CACHE_BASE``, else
``$NUMBA_CACHE_DIR``, else ``~/.cache/bilateral/numba`` (or ``$XDG_CACHE_HOME/bilateral/numba``).

A folder that cannot be created, read and written would cost every run its compilation (about
9 s) or end it in numba's ``RuntimeError: cannot cache function``; then the cache goes to a
per-user folder under the system's temporary folder instead, and one line on stderr says so
(``docs/performance.md``).

This module must run before numba reads its configuration, so ``bilateral/__init__.py``
imports it first.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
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


def unusable(folder: str) -> str | None:
    """Why ``folder`` cannot hold the cache (it is created if missing), or ``None`` if it can:
    it must be a folder this process may list, read and write."""
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:  # a file of that name ("File exists"), a file above it, ...
        return exc.strerror or str(exc)
    if not os.access(folder, os.R_OK | os.W_OK | os.X_OK):
        return "no permission to read and write it"
    return None


def fallback_base() -> str:
    """The per-user cache base under the system's temporary folder, ``bilateral-numba-<uid>``,
    private to this user (mode 0700); if another user owns that name, or may write to it, a
    new private folder (compiled code is loaded from the cache, so nobody else may write it)."""
    getuid = getattr(os, "getuid", None)
    user = str(getuid()) if getuid else os.environ.get("USERNAME", "user")
    base = Path(tempfile.gettempdir()) / f"bilateral-numba-{user}"
    try:
        base.mkdir(mode=0o700, exist_ok=True)
        st = base.lstat()
        private = base.is_dir() and not base.is_symlink() and not st.st_mode & 0o022 and (
            getuid is None or st.st_uid == getuid())
    except OSError:
        private = False
    return str(base) if private else tempfile.mkdtemp(prefix="bilateral-numba-")


def configure() -> str:
    """Point ``NUMBA_CACHE_DIR`` at ``<base>/<source hash>``; returns that folder.

    A base whose folder cannot be used (:func:`unusable`) is replaced by
    :func:`fallback_base`, with one warning line on stderr; children (subprocesses, workers)
    inherit the choice through ``$BILATERAL_NUMBA_CACHE_BASE`` and say nothing.
    """
    base = os.environ.get(_BASE_VAR) or os.environ.get("NUMBA_CACHE_DIR")
    if not base:
        xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        base = str(Path(xdg) / "bilateral" / "numba")
    digest = source_hash()
    folder = str(Path(base) / digest)
    reason = unusable(folder)
    if reason is not None:
        fallback = fallback_base()
        if unusable(str(Path(fallback) / digest)) is not None:
            fallback = tempfile.mkdtemp(prefix="bilateral-numba-")
        print(f"bilateral: warning: numba cache folder {folder} cannot be used ({reason}); "
              f"caching compiled code in {fallback} instead (set {_BASE_VAR} to choose)",
              file=sys.stderr)
        base, folder = fallback, str(Path(fallback) / digest)
    os.environ[_BASE_VAR] = base  # children (subprocesses, workers) key on the same base
    os.environ["NUMBA_CACHE_DIR"] = folder
    if "numba" in sys.modules:  # numba already read its configuration: make it read it again
        from numba.core import config

        config.reload_config()
    return folder


CACHE_DIR = configure()
