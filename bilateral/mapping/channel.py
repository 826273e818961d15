"""A channel composed with the master site's mapping: its record and its setup.

:func:`mapped_channel` is the record the loops are compiled with: the inner channel's kernels
wrapped by :mod:`.kernels` (compiled once per inner channel, cached on disk under the inner
channel's name). :func:`mapped_setup` is the inner channel's setup with the mapping's
parameters and state added to each direction. A scenario whose ``[mapping]`` is the identity
gets its channel as it is (:func:`channel_of`, :func:`setup_of`): the loop, and its trace,
are those of a scenario without ``[mapping]``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numba import njit

from .._specialise import respecialise
from ..channels import CHANNELS, ChannelSetup, DirectionSetup
from ..channels.registry import Channel
from ..errors import ParameterError
from . import kernels as _k
from .schedule import clutch_intervals
from .spec import MappingSpec

_CACHE: dict = {}
SUFFIX = "+mapped"
"""Ending of a mapped channel record's name (``"delay+mapped"``)."""


def _ident(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name)


def _wrap(template, channel: Channel):
    from ..loop.assembly import _source_tag  # the loop's rule for parts defined elsewhere

    kernels = (channel.send, channel.receive) + (
        () if channel.decode is None else (channel.decode,))
    name = f"{template.__name__}__{_ident(channel.name)}{_source_tag(*kernels)}"
    key = (name, tuple(id(f) for f in kernels))
    func = _CACHE.get(key)
    if func is None:
        func = njit(cache=True, inline="always")(respecialise(
            template, name, inner_send=channel.send, inner_receive=channel.receive,
            inner_decode=channel.decoder))
        _CACHE[key] = func
    return func


def mapped_channel(channel: Channel) -> Channel:
    """The record of ``channel`` composed with the mapping (not registered: the loops are
    compiled with it as with any channel)."""
    return dataclasses.replace(
        channel, name=channel.name + SUFFIX,
        summary=f"{channel.summary}, with the master site's scaling and clutch",
        send=_wrap(_k.mapped_send, channel), receive=_wrap(_k.mapped_receive, channel),
        decode=_wrap(_k.mapped_decode, channel))


def is_mapped(channel: Channel) -> bool:
    """True for a record made by :func:`mapped_channel`."""
    return channel.name.endswith(SUFFIX)


def channel_named(name: str) -> Channel:
    """The record a packed run names: a registered channel, or one composed with the mapping
    (``"<kind>+mapped"``)."""
    if name.endswith(SUFFIX):
        return mapped_channel(CHANNELS.get(name[:-len(SUFFIX)]))
    return CHANNELS.get(name)


def _axes(key: str, value, d: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(d, float(arr))
    if arr.shape != (d,):
        raise ParameterError(f"{key}: expected a number or a list of {d} (one per axis of the "
                             f"arms' {d}-dimensional task), got {arr.size} values {list(value)}")
    return arr


def mapping_params(spec: MappingSpec, d: int, dt: float) -> np.ndarray:
    """The mapping's ``fp`` block ``[s_p, s_f, o_m, o_s, dt, intervals]`` for a task of ``d``
    dimensions and control period ``dt`` [s].

    Raises
    ------
    ParameterError
        A vector of another length than ``d``, naming its key; a bad ``clutch_csv``.
    """
    parts = [_axes(f"mapping.{key}", getattr(spec, key), d) for key in
             ("position_scale", "force_scale", "master_origin", "slave_origin")]
    intervals = clutch_intervals(spec)
    return np.concatenate([*parts, [dt], np.asarray(intervals, dtype=float).reshape(-1)])


def _direction(inner: DirectionSetup, side: int, d: int, fp_map: np.ndarray) -> DirectionSetup:
    n = (fp_map.size - 4 * d - 1) // 2
    ip = np.concatenate([[side, d, n, fp_map.size, inner.rows], inner.ip]).astype(np.int64)
    return DirectionSetup(rows=inner.rows + _k.EXTRA_ROWS, int_state=inner.int_state + _k.N_CS,
                          ip=ip, fp=np.concatenate([fp_map, inner.fp]))


def mapped_setup(inner: ChannelSetup, spec: MappingSpec, d: int, dt: float) -> ChannelSetup:
    """``inner`` (a channel's setup) with the mapping's block added to each direction."""
    fp_map = mapping_params(spec, d, dt)
    return ChannelSetup(_direction(inner.master_to_slave, _k.SIDE_MASTER_SENDS, d, fp_map),
                        _direction(inner.slave_to_master, _k.SIDE_MASTER_RECEIVES, d, fp_map))


def check_channel(spec: MappingSpec, channel_kind: str) -> None:
    """Refuse a mapping on a channel that decodes what it receives (the wave variables: their
    transform mixes both sides' measurements, which a mapping outside it would not see).

    Raises
    ------
    ParameterError
        ``mapping: ... channel.kind = 'wave' ...``.
    """
    if spec.is_identity:
        return
    if CHANNELS.get(channel_kind).decode is not None:
        raise ParameterError(
            f"mapping: scaling or a clutch with channel.kind = {channel_kind!r} is not "
            "supported (its decoding transforms the packets with both sides' own measurements); "
            "expected a channel without decoding (ideal, delay, network) or an identity "
            "[mapping]")


def channel_of(scenario) -> Channel:
    """The record of the scenario's channel, composed with its mapping unless that is the
    identity."""
    channel = CHANNELS.get(scenario.channel.kind)
    spec = scenario.mapping
    if spec.is_identity:
        return channel
    check_channel(spec, scenario.channel.kind)
    return mapped_channel(channel)


def setup_of(scenario, inner: ChannelSetup, d: int) -> ChannelSetup:
    """The loop's channel setup of a scenario: ``inner`` (its channel's setup) with the
    mapping's block, unless that is the identity; ``d`` the arms' task dimension."""
    spec = scenario.mapping
    for key in ("position_scale", "force_scale", "master_origin", "slave_origin"):
        _axes(f"mapping.{key}", getattr(spec, key), d)   # lengths, even of an identity
    if spec.is_identity:
        return inner
    check_channel(spec, scenario.channel.kind)
    return mapped_setup(inner, spec, d, float(scenario.simulation.dt))
