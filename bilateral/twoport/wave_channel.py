"""The wave channel (``channel.kind = "wave"``) as a linear discrete-time system.

Scattering is linear (:mod:`bilateral.channels.wave`): at each side the wave received is a
linear function of the raw packet sent ``n`` ticks ago and of the history of the wave this
side sent (``2 n`` ticks, the round trip), passed through a first-order filter, and the decoded
packet a linear function of that, of the side's own measurement (``xd_m`` at the master,
``f_e`` at the slave) and of the drift-corrected position estimate. So the channel is, per
direction:

- the raw packets' delay of ``n`` ticks, ``z^-n`` (the shift register the delay channel also
  has, :func:`~.linearise.assemble`);
- a decoder with state ``w = (filter (3), the replayed filter of the other side (3), the sent
  history (2 n x 3, newest first), position estimate (3))``::

      w[k+1] = A_d w[k] + B_d (raw[k], local[k]),   out[k] = C_d w[k] + D_d (raw[k], local[k])

  where ``raw[k]`` is the packet sent at ``k - n`` and ``local[k]`` the receiving side's
  ``(x, xd, f)`` at ``k``; ``out`` is what its controller receives: ``(x_sh, F_m)`` at the
  master, ``(x_sd, xd_sd, a_sd)`` at the slave.

``A_d`` ... ``D_d`` are the derivatives of the loop's own kernel (``wave_decode``), evaluated
with the ring buffer laid out in that canonical order at a tick past the start-up (``k >=
n``); the kernel is linear in these arguments, so the central differences are exact to
rounding (checked: the model's response equals the kernel's, ``tests/twoport/test_wave.py``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..channels.wave import STATE_ROWS, build_wave, wave_decode


class Decoder(NamedTuple):
    """One direction's decoder (module doc): ``w' = A w + B u``, ``out = C w + D u`` with
    ``u = (raw (width), local (9))``."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    width: int


def _map(ip, fp, n, width, w, u):
    """One call of the kernel on the canonical state ``w`` and inputs ``u``: ``(w', out)``."""
    trip = 2 * n
    hist = n + 1
    filt, copy, xhat = hist + trip, hist + trip + 1, hist + trip + 2
    rows = n + 1 + 2 * n + STATE_ROWS
    k0 = 10 * trip   # past the start-up; the history's slots are read modulo the round trip
    buf = np.zeros((rows, width))
    buf[0] = u[:width]
    buf[filt, :3], buf[copy, :3] = w[0:3], w[3:6]
    for j in range(trip):
        buf[hist + (k0 - 1 - j) % trip, :3] = w[6 + 3 * j:9 + 3 * j]
    buf[xhat, :3] = w[6 + 3 * trip:9 + 3 * trip]
    cs = np.zeros(1, dtype=np.int64)
    local = tuple(float(v) for v in u[width:width + 9])
    row = wave_decode(k0, buf, 0, cs, ip, fp, local)
    out = buf[row, :width].copy()
    w2 = np.empty_like(w)
    w2[0:3], w2[3:6] = buf[filt, :3], buf[copy, :3]
    for j in range(trip):
        w2[6 + 3 * j:9 + 3 * j] = buf[hist + (k0 - j) % trip, :3]
    w2[6 + 3 * trip:] = buf[xhat, :3]
    return w2, out


def wave_decoders(scenario) -> tuple[Decoder, Decoder, int]:
    """``(slave-to-master decoder, master-to-slave decoder, n)`` of a wave scenario."""
    from .linearise import _jacobian

    setup = build_wave(scenario.channel, scenario.simulation)
    out = []
    n = int(setup.slave_to_master.ip[0])
    for direction, width in ((setup.slave_to_master, 6), (setup.master_to_slave, 9)):
        ip, fp = direction.ip, direction.fp
        nw = 3 * (3 + 2 * n)
        x0 = np.zeros(nw + width + 9)

        def f(x, ip=ip, fp=fp, width=width):
            w2, o = _map(ip, fp, n, width, x[:nw], x[nw:])
            return np.concatenate([w2, o])

        _, J = _jacobian(f, x0)
        out.append(Decoder(J[:nw, :nw], J[:nw, nw:], J[nw:, :nw], J[nw:, nw:], width))
    return out[0], out[1], n


def channel_hybrid(scenario, w, axis: int = 0) -> np.ndarray:
    """The hybrid matrix of the wave channel alone on one task axis, at ``z = exp(j w dt)``:
    ``[F_m; -xd_sd] = H [xd_m; F_s]`` (the master's velocity and the slave's force in, the
    force the master's controller receives and the velocity command the slave's receives
    out), shape (n, 2, 2), complex. Compare :func:`closed_form_hybrid`."""
    dec_sm, dec_ms, n = wave_decoders(scenario)
    dt = float(scenario.simulation.dt)
    out = np.empty((len(np.atleast_1d(w)), 2, 2), dtype=complex)
    for i, wi in enumerate(np.atleast_1d(w)):
        z = np.exp(1j * wi * dt)
        delay = z ** (-n)

        def response(dec, raw_entry, local_entry, raw_gain):
            G = dec.C @ np.linalg.solve(z * np.eye(dec.A.shape[0]) - dec.A, dec.B) + dec.D
            # the decoded entry 3 + axis (F_m at the master, xd_sd at the slave)
            row = G[3 + axis]
            return row[raw_entry] * raw_gain, row[dec.width + local_entry]

        # master: raw (x_s, f_e) sent n ticks ago, local (x_m, xd_m, f_h)
        fm_from_fs, fm_from_xd = response(dec_sm, 3 + axis, 3 + axis, delay)
        # slave: raw (x_m, xd_m, a_m) sent n ticks ago, local (x_s, xd_s, f_e)
        xd_from_xd, xd_from_fs = response(dec_ms, 3 + axis, 6 + axis, delay)
        out[i] = [[fm_from_xd, fm_from_fs], [-xd_from_xd, -xd_from_fs]]
    return out


def closed_form_hybrid(b: float, n: int, z) -> np.ndarray:
    """The lossless wave channel's hybrid matrix (no filter), delay ``D = z^-n``::

        h11 = b (1 - D^2) / (1 + D^2)        h12 = 2 D / (1 + D^2)
        h21 = -2 D / (1 + D^2)               h22 = (1 - D^2) / ((1 + D^2) b)

    i.e. ``b tanh(s T)``, ``sech(s T)``, ``-sech(s T)``, ``tanh(s T) / b`` with ``D = e^-sT``
    (Anderson and Spong 1989; Niemeyer and Slotine 1991). Derived from the transform of
    :mod:`bilateral.channels.wave`: ``v_m = D v_s``, ``u_s = D u_m`` give ``u_m (1 + D^2) =
    sqrt(2 b) xd_m + 2 D F_s / sqrt(2 b)``, and ``F_m = -b xd_m + sqrt(2 b) u_m``,
    ``xd_sd = (sqrt(2 b) D u_m - F_s) / b``. On the unit circle ``Re h11 = Re h22 = 0`` and
    ``h12 h21 = -|h12|^2``: Llewellyn's ``eta = 1`` at every frequency (lossless, passive for
    any delay). Shape (n, 2, 2)."""
    D = np.asarray(z, dtype=complex) ** (-int(n))
    q = 1.0 + D * D
    return np.moveaxis(np.array([[b * (1 - D * D) / q, 2 * D / q],
                                 [-2 * D / q, (1 - D * D) / (q * b)]]), -1, 0)


class ReducedDecoder(NamedTuple):
    """One direction's decoder with its round-trip history taken out of the state:
    ``s' = A s + B u``, ``out = C s + D u`` with ``s = (filter, replayed filter, position
    estimate)`` (9) and ``u = (raw (width), local (9), past (3))``, where ``past`` is the
    replayed filter ``s[3:6]`` of ``lag = 2 n - 1`` ticks before (``z^-lag``): the wave this
    side sent a round trip ago, which is all the kernel reads of its history."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    width: int
    lag: int


COPY = slice(3, 6)
"""The replayed filter's entries in a :class:`ReducedDecoder`'s state (the delayed signal)."""


def _reduced_map(ip, fp, n, width, s, u):
    """:func:`_map` with the history zero but for the slot the kernel reads (``past``)."""
    trip = 2 * n
    w = np.zeros(3 * (3 + trip))
    w[0:6] = s[0:6]
    w[6 + 3 * (trip - 1):9 + 3 * (trip - 1)] = u[width + 9:width + 12]   # a round trip ago
    w[6 + 3 * trip:] = s[6:9]
    w2, out = _map(ip, fp, n, width, w, u[:width + 9])
    return np.concatenate([w2[0:6], w2[6 + 3 * trip:]]), out


def reduced_decoders(scenario) -> tuple[ReducedDecoder, ReducedDecoder, int]:
    """``(slave-to-master, master-to-slave, n)`` as :class:`ReducedDecoder` (the history a
    delay of ``2 n - 1`` ticks on the replayed filter, :mod:`.delayed`). Exact: the kernel is
    linear and reads one slot of its history (``tests/twoport/test_delayed.py`` checks the
    transfer functions against :func:`wave_decoders`)."""
    from .linearise import _jacobian

    setup = build_wave(scenario.channel, scenario.simulation)
    n = int(setup.slave_to_master.ip[0])
    out = []
    for direction, width in ((setup.slave_to_master, 6), (setup.master_to_slave, 9)):
        ip, fp = direction.ip, direction.fp

        def f(x, ip=ip, fp=fp, width=width):
            s2, o = _reduced_map(ip, fp, n, width, x[:9], x[9:])
            return np.concatenate([s2, o])

        _, J = _jacobian(f, np.zeros(9 + width + 12))
        out.append(ReducedDecoder(J[:9, :9], J[:9, 9:], J[9:, :9], J[9:, 9:], width,
                                  2 * n - 1))
    return out[0], out[1], n
