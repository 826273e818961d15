"""The digest that names a plug-in's cached loop depends on the code alone.

``marshal.dumps`` of the same code object changes with the reference counts of its names
(CPython writes a back-reference only for an object with more than one reference), so a loop
named after it got a new name whenever the process held its names elsewhere, and a warm cache
missed (seen on the example profile operator's sweep: two tags for one unchanged file).
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

from bilateral.code_digest import code_digest
from bilateral.loop.assembly import _source_tag

ROOT = Path(__file__).resolve().parent.parent


def _example_drive():
    spec = importlib.util.spec_from_file_location(
        "profile_operator_digest", ROOT / "docs" / "examples" / "profile_operator.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.drive


def test_the_tag_of_a_plugin_kernel_does_not_move_with_reference_counts():
    drive = _example_drive()
    code = drive.py_func.__code__
    before_digest, before_tag = code_digest(code), _source_tag(drive)
    # more references to the code's names: on CPython 3.11, marshal.dumps(code) of this
    # function then changes (the tag's old key; the same check on it failed)
    held = list(code.co_names) + list(code.co_varnames) + list(code.co_consts)  # noqa: F841
    assert code_digest(code) == before_digest
    assert _source_tag(drive) == before_tag


_SET_CONSTANT = (
    "from bilateral.code_digest import code_digest\n"
    "def f(x):\n"
    "    return x in {'alpha', 'beta', 'gamma', 'delta', 'epsilon'}\n"
    "print(code_digest(f.__code__))\n"
)


def test_a_set_constant_gives_one_digest_under_every_hash_seed():
    digests = set()
    for seed in ("1", "2", "3"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        out = subprocess.run([sys.executable, "-c", _SET_CONSTANT], env=env, check=True,
                             capture_output=True, text=True, timeout=120)
        digests.add(out.stdout.strip())
    assert len(digests) == 1, digests


def test_different_code_gives_a_different_digest():
    def one(x):
        return x + 1.0

    def two(x):
        return x + 2.0

    def three(x):
        return x - 1.0

    assert len({code_digest(f.__code__) for f in (one, two, three)}) == 3
