"""A tick of the dimension-generic loop allocates nothing.

The compiled loop of ``puma560-fig4`` (two PUMA 560 arms, pose task, the paper's pair with its
adaptation on) run over 1 and over 200 ticks makes the same number of NRT allocations (the
call boundary's own, when the arguments are unboxed, and none per tick); a negative control
that allocates one array per call is counted. In a subprocess: the counters need
``NUMBA_NRT_STATS=1`` when numba starts.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

CODE = """
import numpy as np
from numba import njit
from numba.core.runtime import rtsys
from bilateral import load_scenario
from bilateral.loop.nd import loop_args, loop_of, pack_nd

run = pack_nd(load_scenario("puma560-fig4", {"simulation.duration": 0.5}))
loop = loop_of(run)
grid, plant, forces, ctrl, chan, work = loop_args(run)
log = np.empty((run.n_rows, len(run.columns)))
loop(grid, plant, forces, ctrl, chan, log, (0, 1), work)

@njit
def control(count):  # negative control: one array per call
    s = 0.0
    for _ in range(count):
        s += np.empty(3).shape[0]
    return s

control(1)
counts = []
for span in ((1, 2), (2, 202)):
    s0 = rtsys.get_allocation_stats().alloc
    loop(grid, plant, forces, ctrl, chan, log, span, work)
    counts.append(rtsys.get_allocation_stats().alloc - s0)
for count in (1, 200):
    s0 = rtsys.get_allocation_stats().alloc
    control(count)
    counts.append(rtsys.get_allocation_stats().alloc - s0)
print(*counts)
"""


@pytest.mark.slow  # a subprocess that loads (or compiles) the 6-DOF loop
@pytest.mark.timeout(1200)
def test_a_tick_of_the_6dof_loop_allocates_nothing():
    env = dict(os.environ, NUMBA_NRT_STATS="1")
    out = subprocess.run([sys.executable, "-c", CODE], env=env, capture_output=True,
                         text=True, check=True, timeout=1200)
    one, many, one_ctl, many_ctl = (int(v) for v in out.stdout.split())
    assert many_ctl - one_ctl == 199, (one_ctl, many_ctl)  # the counters count
    assert one == many, (one, many)
