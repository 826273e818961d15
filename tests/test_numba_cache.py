"""The compiled-code cache is keyed on the package's sources, so an edited kernel can never
run with a caller's stale machine code."""

import os
import subprocess
import sys
from pathlib import Path

import bilateral
from bilateral import _numba_cache


def test_cache_folder_is_keyed_on_the_sources():
    folder = Path(_numba_cache.CACHE_DIR)
    assert folder.name == _numba_cache.source_hash()
    assert len(folder.name) == 16
    import numba

    assert Path(numba.config.CACHE_DIR) == folder


def test_hash_changes_with_any_source_file(tmp_path, monkeypatch):
    # a copy of the package with one kernel edited hashes differently
    import shutil

    pkg = Path(bilateral.__file__).parent
    copy = tmp_path / "bilateral"
    shutil.copytree(pkg, copy, ignore=shutil.ignore_patterns("__pycache__"))
    code = ("import importlib.util, sys; spec = importlib.util.spec_from_file_location("
            "'h', sys.argv[1]); m = importlib.util.module_from_spec(spec); "
            "spec.loader.exec_module(m); print(m.source_hash())")
    run = lambda: subprocess.run([sys.executable, "-c", code, str(copy / "_numba_cache.py")],
                                 capture_output=True, text=True, check=True).stdout.strip()
    before = run()
    assert before == _numba_cache.source_hash()
    kernel = copy / "robots" / "planar3r_kernels.py"
    kernel.write_text(kernel.read_text() + "\n# edited\n")
    assert run() != before


def test_subprocesses_use_the_same_folder():
    out = subprocess.run([sys.executable, "-c", "import bilateral, numba; "
                          "print(numba.config.CACHE_DIR)"], capture_output=True, text=True,
                         check=True, env=dict(os.environ)).stdout.strip()
    assert out == _numba_cache.CACHE_DIR


def _configure_in_child(tmp_path, base):
    """Import the package in a child whose cache base is ``base``; returns (cache folder, its
    child's cache folder, stderr). Only the import runs: nothing is compiled."""
    env = dict(os.environ, BILATERAL_NUMBA_CACHE_BASE=base, TMPDIR=str(tmp_path))
    env.pop("NUMBA_CACHE_DIR", None)
    code = ("import subprocess, sys, bilateral, numba; print(numba.config.CACHE_DIR); "
            "print(subprocess.run([sys.executable, '-c', 'import bilateral, numba; "
            "print(numba.config.CACHE_DIR)'], capture_output=True, text=True).stdout.strip())")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=120, check=True)
    folder, child = proc.stdout.split()
    return folder, child, proc.stderr


def test_an_unusable_cache_folder_falls_back_with_one_warning(tmp_path):
    # as root every folder is writable, so the base is made unusable the way permissions cannot
    # bypass: its parent is a regular file
    blocker = tmp_path / "file"
    blocker.write_text("")
    folder, child, err = _configure_in_child(tmp_path, str(blocker / "cache"))
    expected = tmp_path / f"bilateral-numba-{os.getuid()}" / _numba_cache.source_hash()
    assert Path(folder) == expected and Path(child) == expected  # the child inherits it
    assert err == (f"bilateral: warning: numba cache folder {blocker / 'cache'}/"
                   f"{_numba_cache.source_hash()} cannot be used (Not a directory); caching "
                   f"compiled code in {expected.parent} instead (set BILATERAL_NUMBA_CACHE_BASE "
                   "to choose)\n")
    assert expected.parent.stat().st_mode & 0o777 == 0o700


def test_a_usable_cache_folder_is_used_without_a_word(tmp_path):
    folder, child, err = _configure_in_child(tmp_path, str(tmp_path / "cache"))
    assert Path(folder) == tmp_path / "cache" / _numba_cache.source_hash() == Path(child)
    assert err == ""


def test_unusable_reports_why(tmp_path, monkeypatch):
    (tmp_path / "f").write_text("")
    assert _numba_cache.unusable(str(tmp_path / "f")) == "File exists"
    assert _numba_cache.unusable(str(tmp_path / "f" / "x")) == "Not a directory"
    assert _numba_cache.unusable(str(tmp_path / "ok")) is None
    # a folder this user may not write (os.access false: what a non-root user meets)
    monkeypatch.setattr(_numba_cache.os, "access", lambda path, mode: False)
    assert _numba_cache.unusable(str(tmp_path / "ok")) == "no permission to read and write it"


def test_a_fallback_name_that_someone_else_may_write_is_not_used(tmp_path, monkeypatch):
    monkeypatch.setattr(_numba_cache.tempfile, "tempdir", str(tmp_path))
    shared = tmp_path / f"bilateral-numba-{os.getuid()}"
    shared.mkdir()
    shared.chmod(0o777)
    base = Path(_numba_cache.fallback_base())
    assert base != shared and base.parent == tmp_path and base.name.startswith("bilateral-numba-")
    assert base.stat().st_mode & 0o777 == 0o700
