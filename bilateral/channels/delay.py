"""A constant delay in each direction (``channel.kind = "delay"``), and the ideal channel
(``"ideal"``), which is the delay channel with no delay.

A packet sent at tick ``k`` is received at tick ``k + delay / dt``. Until the first delayed
packet arrives, the receiver gets the first packet sent (the channel starts out holding it),
which is what a receiver that holds its last packet sees on a link that starts up at ``t = 0``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit
from pydantic import field_validator

from ..specs import nonnegative_finite
from .registry import Channel, ChannelSetup, ChannelSpec, DirectionSetup, register_channel


@njit(cache=True, inline="always")
def ring_send(k, buf, cs, packet, ip, fp):
    """Write ``packet`` into the ring buffer's current row ``cs[0]``; at the first tick into
    every row."""
    slot = cs[0]
    for i in range(len(packet)):
        buf[slot, i] = packet[i]
    if k == 0:
        for j in range(buf.shape[0]):
            for i in range(len(packet)):
                buf[j, i] = packet[i]


@njit(cache=True, inline="always")
def ring_receive(k, buf, cs, ip, fp):
    """The row holding the packet sent ``ip[0]`` ticks ago (the first packet while ``k <
    ip[0]``); then advance the ring buffer's row ``cs[0]``."""
    slot = cs[0]
    nxt = slot + 1 if slot + 1 < buf.shape[0] else 0
    cs[0] = nxt
    if k < ip[0]:
        return 0
    return nxt


class DelaySpec(ChannelSpec):
    """``[channel]`` with ``kind = "delay"``: ``delay`` [s] in each direction, a whole
    number of control periods ``dt``, >= 0 and less than the run."""

    kind: Literal["delay"] = "delay"
    delay: float = 0.0

    _delay = field_validator("delay")(classmethod(lambda cls, v: nonnegative_finite(v)))


class IdealSpec(ChannelSpec):
    """``[channel]`` with ``kind = "ideal"``: every packet arrives at once; ``delay`` must be 0
    (kept so that a resolved scenario lists it)."""

    kind: Literal["ideal"] = "ideal"
    delay: float = 0.0

    @field_validator("delay")
    @classmethod
    def _zero(cls, v):
        if v != 0:
            raise ValueError(f"expected 0 for kind = 'ideal', got {v} (use kind = 'delay')")
        return v


def delay_steps(spec, simulation) -> int:
    """The constant delay of a channel in control ticks (0 for a channel without one)."""
    return int(round(getattr(spec, "delay", 0.0) / simulation.dt))


def check_delay(spec, simulation) -> None:
    """The delay fits the time grid: shorter than the run, a whole number of ticks."""
    if spec.delay >= simulation.duration:
        raise ValueError(f"delay: expected less than simulation.duration = "
                         f"{simulation.duration:g} s, got {spec.delay:g} s")
    d = spec.delay / simulation.dt
    if abs(d - round(d)) > 1e-6 * max(1.0, d):
        raise ValueError(f"delay: expected a whole number of control periods dt = "
                         f"{simulation.dt}, got delay/dt = {d:.6g}")


def build_delay(spec, simulation) -> ChannelSetup:
    """``delay / dt + 1`` rows in each direction, the delay in ticks as ``ip[0]``."""
    n = delay_steps(spec, simulation)
    one = DirectionSetup(rows=n + 1, int_state=1, ip=np.array([n], dtype=np.int64),
                         fp=np.zeros(0))
    return ChannelSetup(one, one)


IDEAL = register_channel(Channel(
    name="ideal", summary="every packet arrives in the tick it is sent",
    spec=IdealSpec, build=build_delay, send=ring_send, receive=ring_receive,
    check=None, docs="docs/scenarios.md", module=__name__))

DELAY = register_channel(Channel(
    name="delay", summary="a constant delay in each direction (a whole number of ticks)",
    spec=DelaySpec, build=build_delay, send=ring_send, receive=ring_receive,
    check=check_delay, docs="docs/scenarios.md", module=__name__))
