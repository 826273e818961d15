"""The channel registry: what each side sends, and what the other side receives, per tick.

A channel carries two streams of packets per control tick: slave -> master ``(x_s, f_e)`` and
master -> slave ``(x_m, xd_m, a_m)``. Each direction has a ring buffer ``buf`` (float64, one
packet per row), a small integer state ``cs`` (int64) and the channel's parameters ``ip``
(int64) and ``fp`` (float64), and two compiled kernels:

``send(k, buf, cs, packet, ip, fp)``
    tick ``k`` (time ``k dt``) hands the channel ``packet`` (a tuple of floats);
``receive(k, buf, cs, ip, fp) -> row``
    called once per tick, after ``send``: the row of ``buf`` that holds what the other side
    receives at tick ``k`` (a channel that transforms packets writes its result into a row of
    its own and returns that row);
``decode(k, buf, row, cs, ip, fp, local) -> row`` (optional)
    called right after ``receive`` with its row and the receiving side's own measurements
    ``local`` (the master's ``(x_m, xd_m, f_h)``, the slave's ``(x_s, xd_s, f_e)``, 9 floats):
    for channels whose decoding needs them (wave variables, :mod:`.wave`); the row to read.
    Without one, the row of ``receive`` is read as it is (:func:`no_decode`, inlined: no cost).
``end_tick(k, buf_sm, ip_sm, buf_ms, ip_ms, flat, base, logging)`` (optional)
    called once per tick after both controllers, with both directions' buffers: for channels
    whose sides exchange state with their next packets (the time-domain passivity approach's
    energies, :mod:`.tdpa`) and that log columns of their own; when ``logging`` it writes the
    channel's columns (``columns``) into ``flat[base + N_COLUMNS:]``, after the trace's own
    columns. Without one (:func:`no_end_tick`, inlined) the trace has no channel columns.

A channel's record: ``name`` (the value of ``channel.kind``), ``summary``, ``spec`` (its
``[channel]`` table, a subclass of :class:`ChannelSpec` whose ``kind`` is a ``Literal`` of its
name), ``build(spec, simulation) -> ChannelSetup`` (or ``build(spec, simulation, seed)``: a
builder with a ``seed`` parameter gets the scenario's seed, for channels that draw random
packets), ``send``, ``receive``, optionally ``decode`` and ``end_tick``, ``columns`` (the
trace columns ``end_tick`` logs: ``(name, width, description)`` as
:data:`bilateral.trace_layout.GROUPS`), and ``check(spec, simulation)``, the consistency checks
with the time grid (raise ``ValueError("delay: ...")`` naming the key). The loop is compiled
once per (controller pair, channel).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from ..errors import ParameterError, ParameterTypeError
from ..registry import Registry, check_kernel
from ..specs import Spec

KERNEL_PARAMETERS = {"send": ("k", "buf", "cs", "packet", "ip", "fp"),
                     "receive": ("k", "buf", "cs", "ip", "fp"),
                     "decode": ("k", "buf", "row", "cs", "ip", "fp", "local"),
                     "end_tick": ("k", "buf_sm", "ip_sm", "buf_ms", "ip_ms", "flat", "base",
                                  "logging")}


@njit(cache=True, inline="always")
def no_decode(k, buf, row, cs, ip, fp, local):
    """The decoding of a channel that has none: the row ``receive`` returned."""
    return row


@njit(cache=True, inline="always")
def no_end_tick(k, buf_sm, ip_sm, buf_ms, ip_ms, flat, base, logging):
    """The end of a tick of a channel that has nothing to exchange or log."""
    return None


class ChannelSpec(Spec):
    """Base of every channel's ``[channel]`` table."""

    kind: str = "ideal"


class DirectionSetup(NamedTuple):
    """One direction of a channel, ready for the loop.

    Attributes
    ----------
    rows : int
        Rows of the ring buffer (packets held at once), >= 1.
    int_state : int
        Entries of the integer state ``cs``, >= 1 (zeros at ``t = 0``).
    ip : ndarray of int64
        Integer parameters.
    fp : ndarray of float64
        Float parameters.
    """

    rows: int
    int_state: int
    ip: np.ndarray
    fp: np.ndarray


class ChannelSetup(NamedTuple):
    """Both directions of a channel: master -> slave and slave -> master."""

    master_to_slave: DirectionSetup
    slave_to_master: DirectionSetup


@dataclass(frozen=True)
class Channel:
    """One registered channel model (see the module doc for each field)."""

    name: str
    summary: str
    spec: type
    build: Callable
    send: object
    receive: object
    check: Callable | None = None
    docs: str = ""
    module: str = ""
    decode: object = None
    end_tick: object = None
    columns: tuple = ()

    @property
    def decoder(self):
        """The compiled ``decode`` kernel the loop calls (:func:`no_decode` if none)."""
        return no_decode if self.decode is None else self.decode

    @property
    def finisher(self):
        """The compiled ``end_tick`` kernel the loop calls (:func:`no_end_tick` if none)."""
        return no_end_tick if self.end_tick is None else self.end_tick

    @property
    def n_columns(self) -> int:
        """Trace columns the channel logs after the trace's own (0: none)."""
        return sum(width for _, width, _ in self.columns)

    def column_names(self) -> list[str]:
        """Names of the channel's trace columns (``<group>_<i>``, as the trace's own)."""
        return [name if width == 1 else f"{name}_{i}" for name, width, _ in self.columns
                for i in range(width)]


CHANNELS: Registry[Channel] = Registry("channel", "channel.kind")
"""Every registered channel model, by ``channel.kind``."""


def register_channel(channel: Channel, *, replace: bool = False) -> Channel:
    """Register a channel model; returns it.

    Raises
    ------
    ParameterError, ParameterTypeError
        Kernels not compiled or with the wrong parameters, a spec that is not a
        :class:`ChannelSpec` or whose ``kind`` default is not the channel's name, a taken name.
    """
    if not isinstance(channel, Channel):
        raise ParameterTypeError(f"register_channel: expected a Channel, got "
                                 f"{type(channel).__name__}")
    check_kernel("channel", channel.name, "send", channel.send, KERNEL_PARAMETERS["send"])
    check_kernel("channel", channel.name, "receive", channel.receive,
                 KERNEL_PARAMETERS["receive"])
    if channel.decode is not None:
        check_kernel("channel", channel.name, "decode", channel.decode,
                     KERNEL_PARAMETERS["decode"])
    if channel.end_tick is not None:
        check_kernel("channel", channel.name, "end_tick", channel.end_tick,
                     KERNEL_PARAMETERS["end_tick"])
    if channel.columns and channel.end_tick is None:
        raise ParameterError(f"channel {channel.name!r}: columns need an end_tick kernel that "
                             "logs them")
    if not (isinstance(channel.spec, type) and issubclass(channel.spec, ChannelSpec)):
        raise ParameterTypeError(f"channel {channel.name!r}: spec must be a subclass of "
                                 "ChannelSpec")
    if channel.spec.model_fields["kind"].default != channel.name:
        raise ParameterError(f"channel {channel.name!r}: its spec's kind must default to "
                             f"{channel.name!r}")
    return CHANNELS.register(channel, replace=replace)


def build_channel(spec: ChannelSpec, simulation, seed: int = 0) -> ChannelSetup:
    """The loop's setup of the channel ``spec`` (its record's builder, shapes checked);
    ``seed`` (the scenario's) goes to a builder that has a ``seed`` parameter."""
    channel = CHANNELS.get(spec.kind)
    try:
        seeded = "seed" in inspect.signature(channel.build).parameters
    except (TypeError, ValueError):
        seeded = False
    setup = (channel.build(spec, simulation, seed=seed) if seeded
             else channel.build(spec, simulation))
    for direction in setup:
        if direction.rows < 1 or direction.int_state < 1:
            raise ParameterError(f"channel {channel.name!r}: build returned rows = "
                                 f"{direction.rows}, int_state = {direction.int_state}; "
                                 "expected both >= 1")
    return ChannelSetup(*(DirectionSetup(int(d.rows), int(d.int_state),
                                         np.ascontiguousarray(d.ip, dtype=np.int64),
                                         np.ascontiguousarray(d.fp, dtype=np.float64))
                          for d in setup))
