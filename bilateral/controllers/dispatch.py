"""Compiled dispatch from a controller kind code to its step function.

Each controller pair registers a code here; the simulator loop calls :func:`master_step` and
:func:`slave_step` with the code, so adding a controller touches this file and its own module.

Codes (master and slave alike): 0 the proposed pair (adaptive impedance master, sliding-mode
slave), 1 model-based impedance, 2 position-position, 3 position-force, 4 four-channel.
"""

from __future__ import annotations

from numba import njit

from .four_channel import four_channel_master_step, four_channel_slave_step
from .master_impedance import master_impedance_step
from .model_based import model_based_master_step, model_based_slave_step
from .position_force import position_force_master_step, position_force_slave_step
from .position_position import position_position_master_step, position_position_slave_step
from .slave_sliding_mode import sliding_mode_step

MASTER_IMPEDANCE = 0
SLAVE_SLIDING_MODE = 0
MASTER_MODEL_BASED = 1
SLAVE_MODEL_BASED = 1
MASTER_POSITION_POSITION = 2
SLAVE_POSITION_POSITION = 2
MASTER_POSITION_FORCE = 3
SLAVE_POSITION_FORCE = 3
MASTER_FOUR_CHANNEL = 4
SLAVE_FOUR_CHANNEL = 4


@njit(cache=True)
def master_step(kind, t, state, inputs, p, dt, out):
    """Run the master controller ``kind`` for one tick (see :mod:`.layout`)."""
    if kind == MASTER_IMPEDANCE:
        master_impedance_step(t, state, inputs, p, dt, out)
    elif kind == MASTER_MODEL_BASED:
        model_based_master_step(t, state, inputs, p, dt, out)
    elif kind == MASTER_POSITION_POSITION:
        position_position_master_step(t, state, inputs, p, dt, out)
    elif kind == MASTER_POSITION_FORCE:
        position_force_master_step(t, state, inputs, p, dt, out)
    elif kind == MASTER_FOUR_CHANNEL:
        four_channel_master_step(t, state, inputs, p, dt, out)


@njit(cache=True)
def slave_step(kind, t, state, inputs, p, dt, out):
    """Run the slave controller ``kind`` for one tick (see :mod:`.layout`)."""
    if kind == SLAVE_SLIDING_MODE:
        sliding_mode_step(t, state, inputs, p, dt, out)
    elif kind == SLAVE_MODEL_BASED:
        model_based_slave_step(t, state, inputs, p, dt, out)
    elif kind == SLAVE_POSITION_POSITION:
        position_position_slave_step(t, state, inputs, p, dt, out)
    elif kind == SLAVE_POSITION_FORCE:
        position_force_slave_step(t, state, inputs, p, dt, out)
    elif kind == SLAVE_FOUR_CHANNEL:
        four_channel_slave_step(t, state, inputs, p, dt, out)
