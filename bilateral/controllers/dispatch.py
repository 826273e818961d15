"""Compiled dispatch from a controller kind code to its step function.

Each controller pair registers a code here; the simulator loop calls :func:`master_step` and
:func:`slave_step` with the code, so adding a controller touches this file and its own module.
"""

from __future__ import annotations

from numba import njit

from .master_impedance import master_impedance_step
from .slave_sliding_mode import sliding_mode_step

MASTER_IMPEDANCE = 0
SLAVE_SLIDING_MODE = 0


@njit(cache=True)
def master_step(kind, t, state, inputs, p, dt, out):
    """Run the master controller ``kind`` for one tick (see :mod:`.layout`)."""
    if kind == MASTER_IMPEDANCE:
        master_impedance_step(t, state, inputs, p, dt, out)


@njit(cache=True)
def slave_step(kind, t, state, inputs, p, dt, out):
    """Run the slave controller ``kind`` for one tick (see :mod:`.layout`)."""
    if kind == SLAVE_SLIDING_MODE:
        sliding_mode_step(t, state, inputs, p, dt, out)
