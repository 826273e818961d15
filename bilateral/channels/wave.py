"""Wave variables over a constant delay (``channel.kind = "wave"``): Niemeyer and Slotine's
scattering transform, with wave filtering and position-drift correction.

Per task axis, with wave impedance ``b`` (Niemeyer & Slotine, IJRR 23(9), 2004, eqs. 3-6;
Anderson & Spong, IEEE TAC 34(5), 1989)::

    master:  u_m = sqrt(2 b) xd_m - v_m,       F_m  = b xd_m - sqrt(2 b) v_m
    slave:   xd_sd = (sqrt(2 b) u_s - F_s) / b, v_s = u_s - sqrt(2 / b) F_s
    channel: u_s(t) = u_m(t - T),  v_m(t) = v_s(t - T)

``xd_m`` is the master's measured velocity, ``F_s = f_e`` the slave's measured force. The
slave's controller receives ``(x_sd, xd_sd, a_sd)``: the decoded velocity command, its
integral ``x_sd`` pulled towards the delayed master position by ``drift_gain`` (the drift
correction), and the master's ``a_m`` as sent (a feed-forward, delayed: a backward
difference of ``xd_sd`` would feed the chattering of a sliding-mode slave's force through
``F_s / b`` back to it amplified by ``1 / dt``); the master's receives ``(x_sh, F_m)``: the slave's
velocity decoded from the waves, ``xd_s(t - T) = (u_s + v_s)(t - T) / sqrt(2 b)``, integrated
and corrected alike, and the wave force ``F_m`` in place of ``f_e``. Each side's incoming wave
may pass a first-order low-pass filter (cut-off ``filter_cutoff``; gain <= 1: passive).

The packets on the link are the raw ones (each side's measurements, delayed by ``delay``);
each side computes the wave it receives from them and from the history of the wave it sent,
which for a constant delay is the same number the wave link would deliver (``u_s(t) =
sqrt(2 b) xd_m(t - T) - v_m(t - T)`` and ``v_m(t - T) = LPF(v_s)(t - 2 T)``, and the
same for ``v_m``): this is what lets every controller pair use the layer, the raw positions
being available for the drift correction. :func:`wave_energy` replays the transform from a
trace and gives the energy stored in the channel.
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

import numpy as np
from numba import njit
from pydantic import field_validator

from ..specs import VectorOrScalar, nonnegative_finite, vec3_or_scalar
from ..trace_layout import N_COLUMNS
from .registry import Channel, ChannelSetup, ChannelSpec, DirectionSetup, register_channel

IP_DELAY, IP_ROUND_TRIP, IP_SIDE = 0, 1, 2
"""Offsets in a direction's ``ip``: its delay [ticks], the round trip [ticks], the receiving
side (0: master, 1: slave)."""
FP_B, FP_ALPHA, FP_DRIFT, FP_DT = 0, 3, 4, 5
"""Offsets in ``fp``: ``b`` per axis, the filter's ``alpha``, ``drift_gain`` [1/s], ``dt``."""
STATE_ROWS = 6
"""Rows after the ring and the history: own filter, the other side's filter (replayed), the
position estimate, the decoded packet, the port's power per axis [W] and the energy that has
crossed the port per axis [J] (the trace's columns, :func:`wave_end_tick`)."""
COLUMNS = (
    ("port_power_m", 3, "power into the channel at the master's port, F_m . xd_m, per axis [W]"),
    ("port_power_s", 3, "power out of the channel at the slave's port, F_s . xd_sd, per axis [W]"),
    ("port_energy_m", 3, "energy into the channel at the master's port [J]"),
    ("port_energy_s", 3, "energy out of the channel at the slave's port [J]"),
)
"""The trace columns of a ``wave`` channel (after the trace's own)."""


class WaveSpec(ChannelSpec):
    """``[channel]`` with ``kind = "wave"``.

    Attributes
    ----------
    delay : float
        One-way delay in each direction [s], a whole number >= 1 of ``dt``.
    impedance : float or list of 3
        Wave impedance ``b`` per task axis [N s/m] (rotational axis [N m s/rad]), > 0.
    filter_cutoff : float
        Cut-off of the first-order low-pass filter on each incoming wave [Hz], >= 0; 0: none.
    drift_gain : float
        Gain pulling each side's integrated position towards the delayed measured one [1/s].
    """

    kind: Literal["wave"] = "wave"
    delay: float = 0.02
    impedance: VectorOrScalar = 10.0
    filter_cutoff: float = 2.0
    drift_gain: float = 1.0

    _nonneg = field_validator("delay", "filter_cutoff", "drift_gain")(
        classmethod(lambda cls, v: nonnegative_finite(v)))

    @field_validator("impedance")
    @classmethod
    def _impedance(cls, v):
        vec3_or_scalar(v)
        if np.any(np.asarray(v, dtype=float) <= 0):
            raise ValueError(f"expected values > 0 [N s/m], got {v}")
        return v


def check_wave(spec: WaveSpec, simulation) -> None:
    """The delay is a whole number >= 1 of ticks and shorter than the run."""
    d = spec.delay / simulation.dt
    if abs(d - round(d)) > 1e-6 * max(1.0, d) or round(d) < 1:
        raise ValueError(f"delay: expected a whole number >= 1 of control periods dt = "
                         f"{simulation.dt} (the waves need a round trip of at least one "
                         f"tick), got delay/dt = {d:.6g}")
    if spec.delay >= simulation.duration:
        raise ValueError(f"delay: expected less than simulation.duration = "
                         f"{simulation.duration:g} s, got {spec.delay:g} s")


def filter_alpha(cutoff: float, dt: float) -> float:
    """The first-order filter's ``alpha`` (``y += alpha (u - y)``): ``1 - exp(-2 pi fc dt)``;
    1 (no filter) for ``cutoff = 0``."""
    return 1.0 if cutoff <= 0 else 1.0 - math.exp(-2.0 * math.pi * cutoff * dt)


@njit(cache=True, inline="always")
def wave_send(k, buf, cs, packet, ip, fp):
    """The raw packet into the delay ring (rows ``0 .. delay``); at the first tick, every
    row."""
    ring = ip[IP_DELAY] + 1
    slot = cs[0]
    for i in range(len(packet)):
        buf[slot, i] = packet[i]
    if k == 0:
        for j in range(ring):
            for i in range(len(packet)):
                buf[j, i] = packet[i]


@njit(cache=True, inline="always")
def wave_receive(k, buf, cs, ip, fp):
    """The row of the packet sent ``delay`` ticks ago (the first packet before)."""
    ring = ip[IP_DELAY] + 1
    slot = cs[0]
    nxt = slot + 1 if slot + 1 < ring else 0
    cs[0] = nxt
    if k < ip[IP_DELAY]:
        return 0
    return nxt


@njit(cache=True, inline="always")
def wave_decode(k, buf, row, cs, ip, fp, local):
    """The wave transform at the receiving side (module doc); the row of the decoded packet."""
    n, trip, side = ip[IP_DELAY], ip[IP_ROUND_TRIP], ip[IP_SIDE]
    hist = n + 1
    filt, copy, xhat, out = hist + trip, hist + trip + 1, hist + trip + 2, hist + trip + 3
    power, energy = hist + trip + 4, hist + trip + 5
    alpha, drift, dt = fp[FP_ALPHA], fp[FP_DRIFT], fp[FP_DT]
    if k == 0:
        for i in range(buf.shape[1]):
            buf[filt, i] = 0.0
            buf[copy, i] = 0.0
            buf[energy, i] = 0.0
            for j in range(trip):
                buf[hist + j, i] = 0.0
        for i in range(3):
            buf[xhat, i] = buf[row, i]
    slot = hist + k % trip
    arrived = k >= n
    for i in range(3):
        b = fp[FP_B + i]
        sb = math.sqrt(2.0 * b)
        past = buf[slot, i]   # the wave this side sent, as the other side filtered it, trip ago
        if side == 0:
            # master: receives (x_s, f_e); local (x_m, xd_m, f_h)
            xd = local[3 + i]
            vraw = past - 2.0 / sb * buf[row, 3 + i] if arrived else 0.0
            v = buf[filt, i] + alpha * (vraw - buf[filt, i])
            buf[filt, i] = v
            u = sb * xd - v
            buf[copy, i] = buf[copy, i] + alpha * (u - buf[copy, i])
            buf[slot, i] = buf[copy, i]
            remote = (past + vraw) / sb if arrived else 0.0
            x = buf[xhat, i]
            buf[out, i] = x
            buf[out, 3 + i] = b * xd - sb * v
            buf[xhat, i] = x + dt * (remote + drift * (buf[row, i] - x))
            p = xd * buf[out, 3 + i]
        else:
            # slave: receives (x_m, xd_m, a_m); local (x_s, xd_s, f_e)
            fs = local[6 + i]
            uraw = sb * buf[row, 3 + i] - past if arrived else 0.0
            u = buf[filt, i] + alpha * (uraw - buf[filt, i])
            buf[filt, i] = u
            xd = (sb * u - fs) / b
            v = u - 2.0 / sb * fs
            buf[copy, i] = buf[copy, i] + alpha * (v - buf[copy, i])
            buf[slot, i] = buf[copy, i]
            x = buf[xhat, i]
            buf[out, i] = x
            buf[out, 3 + i] = xd
            buf[out, 6 + i] = buf[row, 6 + i]   # the feed-forward a_m, delayed
            buf[xhat, i] = x + dt * (xd + drift * (buf[row, i] - x))
            p = xd * fs
        buf[power, i] = p
        buf[energy, i] += dt * p
    return out


@njit(cache=True, inline="always")
def wave_end_tick(k, buf_sm, ip_sm, buf_ms, ip_ms, flat, base, logging):
    """The ports' power and energy into the trace's columns (:data:`COLUMNS`)."""
    if logging:
        rm = ip_sm[IP_DELAY] + 1 + ip_sm[IP_ROUND_TRIP] + 4   # the master's port (buf_sm)
        rs = ip_ms[IP_DELAY] + 1 + ip_ms[IP_ROUND_TRIP] + 4   # the slave's port (buf_ms)
        c = base + N_COLUMNS
        for i in range(3):
            flat[c + i] = buf_sm[rm, i]
            flat[c + 3 + i] = buf_ms[rs, i]
            flat[c + 6 + i] = buf_sm[rm + 1, i]
            flat[c + 9 + i] = buf_ms[rs + 1, i]


def build_wave(spec: WaveSpec, simulation) -> ChannelSetup:
    """Both directions: the delay ring, the round trip's history, the state rows."""
    n = int(round(spec.delay / simulation.dt))
    b = np.broadcast_to(np.asarray(spec.impedance, dtype=float), (3,))
    fp = np.concatenate([b, [filter_alpha(spec.filter_cutoff, simulation.dt),
                             spec.drift_gain, simulation.dt]])
    rows = n + 1 + 2 * n + STATE_ROWS

    def one(side):
        return DirectionSetup(rows=rows, int_state=1,
                              ip=np.array([n, 2 * n, side], dtype=np.int64), fp=fp.copy())
    return ChannelSetup(master_to_slave=one(1), slave_to_master=one(0))


class WaveEnergy(NamedTuple):
    """The wave channel's power and energy over a run, replayed from its trace.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time [s].
    power_master : ndarray, shape (n,)
        Power into the channel at the master's port, ``xd_m . F_m`` [W].
    power_slave : ndarray, shape (n,)
        Power out of the channel at the slave's port, ``xd_sd . F_s`` [W].
    energy : ndarray, shape (n,)
        Energy in the channel, ``dt sum (power_master - power_slave)`` up to each tick [J];
        >= 0 for a passive channel.
    force_master : ndarray, shape (n, 3)
        ``F_m``, the force the master's controller received [N].
    velocity_slave : ndarray, shape (n, 3)
        ``xd_sd``, the velocity command the slave's controller received [m/s].
    """

    t: np.ndarray
    power_master: np.ndarray
    power_slave: np.ndarray
    energy: np.ndarray
    force_master: np.ndarray
    velocity_slave: np.ndarray


def replay(xd_m: np.ndarray, f_s: np.ndarray, n: int, b, alpha: float, dt: float) -> WaveEnergy:
    """The wave transform over ticks, in numpy, independent of the loop's kernel.

    Parameters
    ----------
    xd_m : ndarray, shape (n_ticks, 3)
        The master's velocity at each tick [m/s].
    f_s : ndarray, shape (n_ticks, 3)
        The slave's force ``F_s = f_e`` at each tick [N].
    n : int
        One-way delay [ticks], >= 1.
    b : float or array-like, shape (3,)
        Wave impedance [N s/m].
    alpha : float
        The incoming waves' filter (:func:`filter_alpha`).
    dt : float
        Control period [s].

    Returns
    -------
    WaveEnergy
    """
    b = np.broadcast_to(np.asarray(b, dtype=float), (3,))
    sb = np.sqrt(2 * b)
    rows = xd_m.shape[0]
    u_m, v_s = np.zeros((rows, 3)), np.zeros((rows, 3))
    fm, fu_s = np.zeros(3), np.zeros(3)   # the filters of the wave each side receives
    xd_sd, f_m = np.zeros((rows, 3)), np.zeros((rows, 3))
    for k in range(rows):
        # slave -> master: v_s sent at k - n, filtered at the master
        vin = v_s[k - n] if k >= n else np.zeros(3)
        fm = fm + alpha * (vin - fm)
        f_m[k] = b * xd_m[k] - sb * fm
        u_m[k] = sb * xd_m[k] - fm
        # master -> slave: u_m sent at k - n, filtered at the slave
        uin = u_m[k - n] if k >= n else np.zeros(3)
        fu_s = fu_s + alpha * (uin - fu_s)
        xd_sd[k] = (sb * fu_s - f_s[k]) / b
        v_s[k] = fu_s - 2 / sb * f_s[k]
    p_m = np.sum(xd_m * f_m, axis=1)
    p_s = np.sum(xd_sd * f_s, axis=1)
    return WaveEnergy(dt * np.arange(rows), p_m, p_s, dt * np.cumsum(p_m - p_s), f_m, xd_sd)


def wave_energy(trace) -> WaveEnergy:
    """The port powers and stored energy of a ``wave`` channel, replayed (:func:`replay`) from
    its trace's ``vm`` (``xd_m``) and ``fe`` (``F_s``) columns.

    Raises
    ------
    ValueError
        The trace's channel is not ``wave``, or it does not log every tick.
    """
    s = trace.scenario
    spec, sim = s.channel, s.simulation
    if spec.kind != "wave":
        raise ValueError(f"channel.kind: expected 'wave' for the wave channel's energy, got "
                         f"{spec.kind!r}")
    if sim.log_every != 1:
        raise ValueError(f"simulation.log_every: expected 1 (the replay needs every tick), got "
                         f"{sim.log_every}")
    out = replay(np.asarray(trace["vm"]), np.asarray(trace["fe"]),
                 int(round(spec.delay / sim.dt)), spec.impedance,
                 filter_alpha(spec.filter_cutoff, sim.dt), sim.dt)
    return out._replace(t=np.asarray(trace["t"]))


WAVE = register_channel(Channel(
    name="wave", summary="wave variables (scattering) over a constant delay, with filtering "
    "and drift correction",
    spec=WaveSpec, build=build_wave, send=wave_send, receive=wave_receive, decode=wave_decode,
    end_tick=wave_end_tick, columns=COLUMNS, check=check_wave, docs="docs/channels.md",
    module=__name__))
