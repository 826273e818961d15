"""The assembled loop is compiled once per combination of parts and reused by every run.

``_compile`` keys its cache on the bound values. Offsets above 256 are distinct ``int``
objects each time a layout is built (CPython shares only -5 .. 256), so a key on their
``id`` missed on every run with a long parameter layout (a master's full ``Gamma^-1`` over
34 base parameters put the offsets past 1,156): each ``simulate`` then made a new dispatcher
and loaded the loop from the disk cache again, about 0.2 s per call, and a freed offset's
``id`` could have been taken by another value.
"""

from __future__ import annotations

import bilateral
from bilateral.loop.nd import assembly, loop_of, pack_nd


def _template(x):
    return x + BIG  # noqa: F821  (bound by _compile)


def test_equal_offsets_above_256_give_the_same_compiled_function():
    # (the assembly names each specialisation after its values, as numba's disk cache needs;
    # not cached here, so that the test's functions stay out of the cache folder)
    opts = {"cache": False}
    a = assembly._compile(_template, "loop_reuse_test_1000", opts, BIG=int("1000"))
    b = assembly._compile(_template, "loop_reuse_test_1000", opts, BIG=int("1000"))
    c = assembly._compile(_template, "loop_reuse_test_1001", opts, BIG=int("1001"))
    assert a is b
    assert c is not a
    assert a(1) == 1001 and c(1) == 1002


def test_two_runs_of_a_scenario_share_one_loop():
    s = bilateral.load_scenario("puma560-fig4", {"simulation.duration": 0.01})
    assert loop_of(pack_nd(s)) is loop_of(pack_nd(s))
