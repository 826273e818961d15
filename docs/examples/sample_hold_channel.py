"""A channel in one file: packets at a lower rate than the control loop, held by the receiver.

Each side sends one packet every ``period`` control ticks (the first at ``t = 0``); in between,
the receiver keeps the last packet it got (zero-order hold). ``period = 1`` is the ideal channel.
Load it with ``bilateral --plugin docs/examples/sample_hold_channel.py run ...
--set channel.kind=sample-hold --set channel.period=10``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit
from pydantic import StrictInt, field_validator

from bilateral.channels import (
    Channel, ChannelSetup, ChannelSpec, DirectionSetup, register_channel)


class SampleHoldSpec(ChannelSpec):
    """``[channel]`` with ``kind = "sample-hold"``: ``period`` ticks between packets, >= 1."""

    kind: Literal["sample-hold"] = "sample-hold"
    period: StrictInt = 10

    @field_validator("period")
    @classmethod
    def _at_least_one(cls, v):
        if v < 1:
            raise ValueError(f"expected an integer >= 1, got {v}")
        return v


@njit(cache=True)
def send(k, buf, cs, packet, ip, fp):
    if k % ip[0] == 0:          # a packet leaves every period ticks
        for i in range(len(packet)):
            buf[0, i] = packet[i]


@njit(cache=True)
def receive(k, buf, cs, ip, fp):
    return 0                    # the receiver holds the last packet that arrived


def build(spec, simulation) -> ChannelSetup:
    one = DirectionSetup(rows=1, int_state=1, ip=np.array([spec.period]), fp=np.zeros(0))
    return ChannelSetup(one, one)


register_channel(Channel(
    name="sample-hold", summary="one packet every `period` ticks, held by the receiver",
    spec=SampleHoldSpec, build=build, send=send, receive=receive, docs="docs/extending.md",
    module=__name__))
