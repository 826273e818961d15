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
