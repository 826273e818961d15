"""The master site's mapping, compiled around a channel's kernels: scaling and the clutch.

The mapping wraps a channel (:mod:`.channel`): the master site maps what it sends and what it
receives, the channel in between is unchanged. Per task axis ``i``, with the offset
``b = o_s - s_p o_m`` (origins ``o_m``, ``o_s`` in task coordinates, scale ``s_p``):

``master -> slave`` (at the master, before the channel)
    ``x_ref = s_p x_m + b``, ``xd_ref = s_p xd_m``, ``a_ref = s_p a_m``; while the clutch is
    engaged, ``x_ref`` is held (its value at the engaging tick), ``xd_ref = a_ref = 0``;
``slave -> master`` (at the master, after the channel)
    ``x_s -> (x_s - b) / s_p``, ``f_e -> s_f f_e``; while engaged, ``x_s -> x_m`` and
    ``f_e -> 0`` (the master moves freely, with no force fed back).

While engaged, ``b = x_held - s_p x_m`` follows the master, so that on release the reference
``s_p x_m + b`` continues from ``x_held``: the re-indexing. Each direction keeps its own copy of
``b`` and advances it from the same measurement ``x_m(t_k)`` at the same tick (the sending
master's packet, the receiving master's ``local``): the copies are equal to the bit.

A direction's arrays are laid out as the inner channel's plus a block of the mapping's own:
``ip = [side, d, n_intervals, fp_inner, state_row] + inner ip``; ``fp = [s_p (d), s_f (d),
o_m (d), o_s (d), dt, intervals (2 n)] + inner fp``; ``cs = [cursor, engaged] + inner cs``;
``buf`` rows: the inner channel's, then the state row ``[b (d), x_held (d)]`` and the row the
mapped packet is written to. The inner kernels see their own slices only (views: nothing is
allocated per tick).
"""

from __future__ import annotations

from numba import njit

from ..channels.registry import no_decode

IP_SIDE, IP_D, IP_N, IP_FP_INNER, IP_STATE_ROW = 0, 1, 2, 3, 4
"""Offsets in a mapped direction's ``ip``: the side the mapping works on (0: the master
sends, 1: the master receives), task dimension, clutch intervals, where the inner ``fp``
starts, the state row of ``buf``."""
N_IP = 5
"""Entries of the mapping's own ``ip`` block (the inner channel's ``ip`` follows)."""
N_CS = 2
"""Entries of the mapping's own integer state: the clutch cursor, engaged at the last tick."""
EXTRA_ROWS = 2
"""Rows of ``buf`` the mapping adds: its state and the mapped packet."""
SIDE_MASTER_SENDS, SIDE_MASTER_RECEIVES = 0, 1

# the inner channel's kernels, bound per channel (bilateral.mapping.channel)
inner_send = inner_receive = None
inner_decode = no_decode


@njit(cache=True, inline="always")
def advance_offset(k, x, buf, cs, ip, fp):
    """Advance the offset ``b`` and the held reference at tick ``k`` from the master's
    position ``x`` (its first ``d`` entries) and return whether the clutch is engaged.

    Intervals ``[t0, t1)`` are sorted and disjoint; ``cs[0]`` is the first that has not ended.
    """
    d, n, row = ip[IP_D], ip[IP_N], ip[IP_STATE_ROW]
    sp, om, os, dt, iv = 0, 2 * d, 3 * d, 4 * d, 4 * d + 1
    if k == 0:
        for i in range(d):
            buf[row, i] = fp[os + i] - fp[sp + i] * fp[om + i]
            buf[row, d + i] = 0.0
        cs[0] = 0
        cs[1] = 0
    t = k * fp[dt]
    c = cs[0]
    while c < n and t >= fp[iv + 2 * c + 1]:
        c += 1
    cs[0] = c
    engaged = c < n and t >= fp[iv + 2 * c]
    if engaged:
        if cs[1] == 0:   # engaging: hold the reference of this tick
            for i in range(d):
                buf[row, d + i] = fp[sp + i] * x[i] + buf[row, i]
        for i in range(d):
            buf[row, i] = buf[row, d + i] - fp[sp + i] * x[i]
    cs[1] = 1 if engaged else 0
    return engaged


@njit(cache=True, inline="always")
def mapped_send(k, buf, cs, packet, ip, fp):
    """The inner channel's ``send``; the master's packet ``(x_m, xd_m, a_m)`` is first mapped
    to the slave's reference (module doc)."""
    nrow = ip[IP_STATE_ROW]
    inner_buf, inner_cs = buf[:nrow], cs[N_CS:]
    inner_ip, inner_fp = ip[N_IP:], fp[ip[IP_FP_INNER]:]
    if ip[IP_SIDE] != SIDE_MASTER_SENDS:
        inner_send(k, inner_buf, inner_cs, packet, inner_ip, inner_fp)
        return
    d = ip[IP_D]
    engaged = advance_offset(k, packet, buf, cs, ip, fp)
    out = nrow + 1
    for i in range(d):
        s = fp[i]
        if engaged:
            buf[out, i] = buf[nrow, d + i]
            buf[out, d + i] = 0.0
            buf[out, 2 * d + i] = 0.0
        else:
            buf[out, i] = s * packet[i] + buf[nrow, i]
            buf[out, d + i] = s * packet[d + i]
            buf[out, 2 * d + i] = s * packet[2 * d + i]
    inner_send(k, inner_buf, inner_cs, buf[out, :3 * d], inner_ip, inner_fp)


@njit(cache=True, inline="always")
def mapped_receive(k, buf, cs, ip, fp):
    """The inner channel's ``receive``."""
    nrow = ip[IP_STATE_ROW]
    return inner_receive(k, buf[:nrow], cs[N_CS:], ip[N_IP:], fp[ip[IP_FP_INNER]:])


@njit(cache=True, inline="always")
def mapped_decode(k, buf, row, cs, ip, fp, local):
    """The inner channel's ``decode``; at the master, the slave's packet ``(x_s, f_e)`` is
    then mapped to the master's side, from the master's position ``local[0:d]`` (module
    doc). Returns the row to read."""
    nrow = ip[IP_STATE_ROW]
    row = inner_decode(k, buf[:nrow], row, cs[N_CS:], ip[N_IP:], fp[ip[IP_FP_INNER]:], local)
    if ip[IP_SIDE] != SIDE_MASTER_RECEIVES:
        return row
    d = ip[IP_D]
    engaged = advance_offset(k, local, buf, cs, ip, fp)
    out = nrow + 1
    for i in range(d):
        if engaged:
            buf[out, i] = local[i]
            buf[out, d + i] = 0.0
        else:
            buf[out, i] = (buf[row, i] - buf[nrow, i]) / fp[i]
            buf[out, d + i] = fp[d + i] * buf[row, d + i]
    return out
