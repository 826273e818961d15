"""The time-domain passivity approach over the packet network (``channel.kind = "tdpa"``).

The channel is the two-port between the master's port (flow: the master's velocity ``xd_m``,
effort: the force ``F_m`` the master receives, in place of ``f_e``) and the slave's port (flow:
the velocity command ``xd_sd`` the slave receives, effort: the slave's measured ``f_e``). The
packets travel exactly as on the ``network`` channel (:mod:`.network`, the same schedules from
the same seed); each side adds, per task axis, the energy that has entered and left the channel
at its own port, and sends it with its packets (Ryu, Artigas, Preusche, "A passive bilateral
control scheme for a teleoperator with time-varying communication delay", Mechatronics 20(7),
2010; the energy-based observer of Ryu, Kwon, Hannaford, IEEE TRA 20(2), 2004)::

    power into the channel at the master:   P_m = F_m xd_m
    power out of the channel at the slave:  P_s = f_e xd_sd
    E_in_m += dt max(P_m, 0)    E_out_m += dt max(-P_m, 0)      (master's counters)
    E_out_s += dt max(P_s, 0)   E_in_s += dt max(-P_s, 0)       (slave's counters)
    W_s(k) = E_in_m(received) - E_out_s(k)     W_m(k) = E_in_s(received) - E_out_m(k)

The observers ``W`` use the newest counters received (a counter only grows: a lost, late or
repeated packet only makes the observer more cautious). When an observer would go below zero,
its passivity controller (Hannaford & Ryu, IEEE TRA 18(1), 2002) dissipates exactly the
deficit: at the slave (admittance causality) a parallel element on the velocity,
``xd_sd = v - beta f_e``, ``beta = -W' / (dt f_e^2)``; at the master (impedance causality) a
series element on the force, ``F_m = f_r + alpha xd_m``, ``alpha = -W' / (dt xd_m^2)``, with
``W'`` the observed energy before it acts. The slave's position command ``x_sd`` is the integral
of ``xd_sd``; the drift it builds up against the master's position received ``x_r`` is fed back
before the passivity controller, ``v = xd_r + drift_gain (x_r - x_sd)``, so that the correction
spends only energy the observer holds (Artigas, Ryu, Preusche, "Position drift compensation in
time domain passivity based teleoperation", IROS 2010). docs/channels.md has the derivation.

Each direction's buffer: the network's ring and its three rows (:mod:`.network`), then
``ring`` rows of the counters sent with each packet (by send slot), and the rows named by
``ROW_*`` below (offsets from ``2 ring + 3``). ``ip`` is the network's, then ``[side, pc]``
(side 0: the master receives; 1: the slave); ``fp`` is ``[dt, drift_gain]``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit
from pydantic import field_validator

from ..specs import nonnegative_finite
from ..trace_layout import N_COLUMNS
from .network import (
    EXTRA_ROWS, IP_RING, IP_SCHEDULE, POLICIES, network_receive, network_send,
)
from .network_schedule import network_schedules
from .network_spec import DIRECTIONS, NetworkSpec, check_network
from .registry import Channel, ChannelSetup, DirectionSetup, register_channel

ROW_RECEIVED, ROW_LOCAL, ROW_OBSERVED, ROW_DISSIPATED, ROW_POSITION, ROW_OUT, ROW_OUTGOING = (
    0, 1, 2, 3, 4, 5, 6)
"""Rows after the counters' ring (offsets from ``2 ring + 3``): the other side's counters
received (``E_in`` per axis, then ``E_out``); this side's counters; the observed energy ``W'``
before the passivity controller acts [J] and the port's power after it [W]; the energy the
passivity controller has dissipated [J]; the slave's position command ``x_sd``; the decoded
packet; the other side's counters to send with this direction's next packet."""
STATE_ROWS = 7
FP_DT, FP_DRIFT = 0, 1
"""Offsets in ``fp``: the control period [s], the drift gain [1/s]."""

COLUMNS = (
    ("port_power_m", 3, "power into the channel at the master's port, F_m . xd_m, per axis [W]"),
    ("port_power_s", 3, "power out of the channel at the slave's port, f_e . xd_sd, per axis [W]"),
    ("port_energy_m", 3, "energy into the channel at the master's port, E_in_m - E_out_m [J]"),
    ("port_energy_s", 3, "energy out of the channel at the slave's port, E_out_s - E_in_s [J]"),
    ("observed_m", 3, "passivity observer at the master W_m, before its controller acts [J]"),
    ("observed_s", 3, "passivity observer at the slave W_s, before its controller acts [J]"),
    ("dissipated_m", 3, "energy dissipated by the master's passivity controller [J]"),
    ("dissipated_s", 3, "energy dissipated by the slave's passivity controller [J]"),
)
"""The trace columns of a ``tdpa`` channel (after the trace's own)."""


class TdpaSpec(NetworkSpec):
    """``[channel]`` with ``kind = "tdpa"``: the ``network`` channel's keys (per direction
    too, :class:`~.network_spec.NetworkSpec`) and the passivity layer's.

    Attributes
    ----------
    passivity_controller : bool
        Let the passivity controllers act (``false``: observers only, the energy is logged and
        the packets are those of ``network``).
    drift_gain : float
        Gain of the slave's position-drift compensation [1/s], >= 0.
    """

    kind: Literal["tdpa"] = "tdpa"
    passivity_controller: bool = True
    drift_gain: float = 1.0

    _drift = field_validator("drift_gain")(classmethod(lambda cls, v: nonnegative_finite(v)))


@njit(cache=True, inline="always")
def _base(ip):
    return 2 * ip[IP_RING] + EXTRA_ROWS


@njit(cache=True, inline="always")
def tdpa_send(k, buf, cs, packet, ip, fp):
    """The network's send, and this side's counters (as of the tick before) with the packet;
    at the first tick every row of the layer is zeroed."""
    ring = ip[IP_RING]
    base = _base(ip)
    if k == 0:
        for j in range(ring + EXTRA_ROWS, base + STATE_ROWS):
            for i in range(buf.shape[1]):
                buf[j, i] = 0.0
    network_send(k, buf, cs, packet, ip, fp)
    slot = ring + EXTRA_ROWS + k % ring
    for i in range(6):
        buf[slot, i] = buf[base + ROW_OUTGOING, i]


@njit(cache=True, inline="always")
def tdpa_receive(k, buf, cs, ip, fp):
    """The network's receive; the counters of a packet that arrives raise those held."""
    ring = ip[IP_RING]
    src = ip[IP_SCHEDULE + k]
    if src >= 0:
        slot = ring + EXTRA_ROWS + src % ring
        got = _base(ip) + ROW_RECEIVED
        for i in range(6):
            if buf[slot, i] > buf[got, i]:
                buf[got, i] = buf[slot, i]
    return network_receive(k, buf, cs, ip, fp)


@njit(cache=True, inline="always")
def tdpa_decode(k, buf, row, cs, ip, fp, local):
    """Observer and controller at the receiving side's port (module doc); the decoded row."""
    base = _base(ip)
    side, pc = ip[ip.shape[0] - 2], ip[ip.shape[0] - 1]
    dt, drift = fp[FP_DT], fp[FP_DRIFT]
    got, own, obs = base + ROW_RECEIVED, base + ROW_LOCAL, base + ROW_OBSERVED
    diss, pos, out = base + ROW_DISSIPATED, base + ROW_POSITION, base + ROW_OUT
    if side == 1 and k == 0:
        for i in range(3):
            buf[pos, i] = buf[row, i]
    for i in range(3):
        if side == 0:
            # master: receives (x_s, f_e); local (x_m, xd_m, f_h); energy leaves when P_m < 0
            xd = local[3 + i]
            f = buf[row, 3 + i]
            p = f * xd
            w = buf[got, i] - buf[own, 3 + i] - dt * max(-p, 0.0)
            if pc != 0 and w < 0.0 and xd != 0.0:
                f = f - w / (dt * xd)
                buf[diss, i] += -w
            p = f * xd
            buf[own, i] += dt * max(p, 0.0)
            buf[own, 3 + i] += dt * max(-p, 0.0)
            buf[out, i] = buf[row, i]
            buf[out, 3 + i] = f
        else:
            # slave: receives (x_m, xd_m, a_m); local (x_s, xd_s, f_e); energy leaves when P_s > 0
            fe = local[6 + i]
            x = buf[pos, i]
            v = buf[row, 3 + i] + drift * (buf[row, i] - x)
            p = fe * v
            w = buf[got, i] - buf[own, 3 + i] - dt * max(p, 0.0)
            if pc != 0 and w < 0.0 and fe != 0.0:
                v = v + w / (dt * fe)
                buf[diss, i] += -w
            p = fe * v
            buf[own, 3 + i] += dt * max(p, 0.0)
            buf[own, i] += dt * max(-p, 0.0)
            buf[out, i] = x
            buf[out, 3 + i] = v
            buf[out, 6 + i] = buf[row, 6 + i]   # the feed-forward a_m, as received
            buf[pos, i] = x + dt * v
        buf[obs, i] = w
        buf[obs, 3 + i] = p
    return out


@njit(cache=True, inline="always")
def tdpa_end_tick(k, buf_sm, ip_sm, buf_ms, ip_ms, flat, base, logging):
    """Each side's counters to go with its next packet; the layer's trace columns."""
    bm, bs = _base(ip_sm), _base(ip_ms)   # the master's state is in buf_sm, the slave's in buf_ms
    for i in range(6):
        buf_ms[bs + ROW_OUTGOING, i] = buf_sm[bm + ROW_LOCAL, i]
        buf_sm[bm + ROW_OUTGOING, i] = buf_ms[bs + ROW_LOCAL, i]
    if logging:
        c = base + N_COLUMNS
        for i in range(3):
            flat[c + i] = buf_sm[bm + ROW_OBSERVED, 3 + i]
            flat[c + 3 + i] = buf_ms[bs + ROW_OBSERVED, 3 + i]
            flat[c + 6 + i] = buf_sm[bm + ROW_LOCAL, i] - buf_sm[bm + ROW_LOCAL, 3 + i]
            flat[c + 9 + i] = buf_ms[bs + ROW_LOCAL, 3 + i] - buf_ms[bs + ROW_LOCAL, i]
            flat[c + 12 + i] = buf_sm[bm + ROW_OBSERVED, i]
            flat[c + 15 + i] = buf_ms[bs + ROW_OBSERVED, i]
            flat[c + 18 + i] = buf_sm[bm + ROW_DISSIPATED, i]
            flat[c + 21 + i] = buf_ms[bs + ROW_DISSIPATED, i]


def build_tdpa(spec: TdpaSpec, simulation, seed: int = 0) -> ChannelSetup:
    """Both directions' schedules drawn from ``seed`` (those of ``network``), packed with the
    layer's rows and settings."""
    schedules = network_schedules(spec, simulation, seed)
    fp = np.array([simulation.dt, spec.drift_gain], dtype=float)
    pc = int(spec.passivity_controller)

    def one(direction, side):
        s = schedules[direction]
        link = spec.link(direction)
        horizon = int(np.floor(link.horizon / simulation.dt + 1e-9))
        ip = np.concatenate([[s.ring_rows, POLICIES[link.receive], horizon], s.accepted,
                             [side, pc]]).astype(np.int64)
        return DirectionSetup(rows=2 * s.ring_rows + EXTRA_ROWS + STATE_ROWS, int_state=3,
                              ip=ip, fp=fp.copy())
    return ChannelSetup(one(DIRECTIONS[0], 1), one(DIRECTIONS[1], 0))


TDPA = register_channel(Channel(
    name="tdpa", summary="time-domain passivity (observer and controller per port, energy sent "
    "with the packets, drift compensation) over the network channel's links",
    spec=TdpaSpec, build=build_tdpa, send=tdpa_send, receive=tdpa_receive, decode=tdpa_decode,
    end_tick=tdpa_end_tick, columns=COLUMNS, check=check_network, docs="docs/channels.md",
    module=__name__))
