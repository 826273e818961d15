"""The linearised loop with its delays out of the state: a delay-free python-control model and
the channel's ``z^-d`` (:class:`~.delayed.DelayedLTI`).

The same tick as :func:`~.linearise.assemble` (the plant as RK4 integrates it, the
controllers' Jacobian, the channel), but a packet that crosses the channel with ``d >= 1``
ticks of delay leaves the model as an output (the packet sent) and comes back as an input
(the packet received), ``r = z^-d p``, instead of running through a shift register of ``d``
states. The wave channel's decoders keep their filters and position estimates (9 states a
side) and lose their round-trip history, which becomes one more delay (``2 n - 1`` ticks on
the replayed filter, :func:`~.wave_channel.reduced_decoders`). A delay of 0 ticks closes within
the tick, as in :func:`~.linearise.assemble`. At a 100 ms delay sampled at 1 kHz the delay-free
part of ``wave-link`` has 42 states where the shift-register model has about 2,800.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from .delayed import DelayedLTI
from .linearise import IN, N_IN, OUT, check_wave_delays, port_outputs, rk4_map


def delayed_loop(lin, delay_ms: int, delay_sm: int, terminated: bool) -> DelayedLTI:
    """The loop of :func:`~.linearise.assemble` (same arguments, same inputs and outputs)
    with the delays kept as ``z^-d`` factors (module doc).

    Returns
    -------
    DelayedLTI
        Its ``free`` part is a discrete python-control model: inputs ``f_h``, ``f_e`` (or
        ``alpha_0``) then the packets received (``packet_sm[i]``, ``packet_ms[i]``) and, over
        waves, each side's replayed wave of a round trip ago (``wave_past_m[i]``,
        ``wave_past_s[i]``); outputs ``x_m`` ... (as :func:`~.linearise.assemble`) then the
        signals sent into the delays (``..._sent[i]``).

    Raises
    ------
    ParameterError
        A delay that is not a whole number of ticks >= 0, or a wave channel with unequal
        delays or none.
    """
    import control as ct

    for name, d in (("delay_ms", delay_ms), ("delay_sm", delay_sm)):
        if int(d) != d or d < 0:
            raise ParameterError(f"{name}: expected a whole number of ticks >= 0, got {d}")
    delay_ms, delay_sm = int(delay_ms), int(delay_sm)
    decoders = None
    if lin.scenario.channel.kind == "wave":
        from .wave_channel import COPY, reduced_decoders

        check_wave_delays(delay_ms, delay_sm)
        decoders = reduced_decoders(lin.scenario.replace(
            **{"channel.delay": delay_ms * lin.dt}))[:2]
    km, ks = lin.kept_m, lin.kept_s
    nm, ns = len(km), len(ks)
    iy, im, is_ = 0, 12, 12 + nm
    iw_sm = is_ + ns
    nwv = 0 if decoders is None else 9
    iw_ms = iw_sm + nwv
    n = iw_ms + nwv
    nw = 3 if terminated else 6
    # the delayed signals: (name, width, lag), and their columns among the inputs
    delayed = []
    if delay_sm:
        delayed.append(("packet_sm", 6, delay_sm))
    if delay_ms:
        delayed.append(("packet_ms", 9, delay_ms))
    if decoders is not None:
        delayed += [("wave_past_m", 3, decoders[0].lag), ("wave_past_s", 3, decoders[1].lag)]
    col, c = {}, nw
    for name, width, _ in delayed:
        col[name] = slice(c, c + width)
        c += width
    nu = c
    # the core's inputs as c = Cz z + Cu u, u = (w, received)
    Cz, Cu = np.zeros((N_IN, n)), np.zeros((N_IN, nu))
    Cz[IN["y"], iy:iy + 12] = np.eye(12)
    Cz[IN["ms"].start + km, im + np.arange(nm)] = 1.0
    Cz[IN["ss"].start + ks, is_ + np.arange(ns)] = 1.0
    if terminated:
        Cz[IN["fh"], iy:iy + 12] = lin.op_y
        Cu[IN["fh"], :3] = lin.op_a
        Cz[IN["fe"], iy:iy + 12] = lin.env_y
        A_c = lin.A_open + lin.B_f[:, :3] @ lin.op_y + lin.B_f[:, 3:] @ lin.env_y
        Bw_c = lin.B_f[:, :3] @ lin.op_a
    else:
        Cu[IN["fh"], 0:3] = np.eye(3)
        Cu[IN["fe"], 3:6] = np.eye(3)
        A_c, Bw_c = lin.A_open, lin.B_f
    J = lin.core
    if delay_sm > 0:
        Cu[IN["rsm"], col["packet_sm"]] = np.eye(6)
    else:   # p_sm reads no received packet
        Cz[IN["rsm"]], Cu[IN["rsm"]] = J[OUT["psm"]] @ Cz, J[OUT["psm"]] @ Cu
    if delay_ms > 0:
        Cu[IN["rms"], col["packet_ms"]] = np.eye(9)
    else:   # p_ms reads r_sm, set above, not r_ms
        Cz[IN["rms"]], Cu[IN["rms"]] = J[OUT["pms"]] @ Cz, J[OUT["pms"]] @ Cu
    wave_rows = []
    if decoders is not None:
        # each side's decoder reads the raw packet received, its own (x, xd, f) at the tick
        # and its replayed wave of a round trip ago
        Y = Cz[IN["y"]]
        for dec, key, iw, (rx, rv), fkey, past in (
                (decoders[0], "rsm", iw_sm, (0, 6), "fh", "wave_past_m"),
                (decoders[1], "rms", iw_ms, (3, 9), "fe", "wave_past_s")):
            w = dec.width
            raw_z, raw_u = Cz[IN[key]].copy(), Cu[IN[key]].copy()
            loc_z = np.vstack([lin.out_y[rx:rx + 3] @ Y, lin.out_y[rv:rv + 3] @ Y,
                               Cz[IN[fkey]]])
            loc_u = np.vstack([np.zeros((6, nu)), Cu[IN[fkey]]])
            past_u = np.zeros((3, nu))
            past_u[:, col[past]] = np.eye(3)
            sel = np.zeros((nwv, n))
            sel[:, iw:iw + nwv] = np.eye(nwv)
            Cz[IN[key]] = dec.C @ sel + dec.D[:, :w] @ raw_z + dec.D[:, w:w + 9] @ loc_z
            Cu[IN[key]] = (dec.D[:, :w] @ raw_u + dec.D[:, w:w + 9] @ loc_u
                           + dec.D[:, w + 9:] @ past_u)
            wave_rows.append((iw, dec.A @ sel + dec.B[:, :w] @ raw_z + dec.B[:, w:w + 9] @ loc_z,
                              dec.B[:, :w] @ raw_u + dec.B[:, w:w + 9] @ loc_u
                              + dec.B[:, w + 9:] @ past_u))
    Oz, Ou = J @ Cz, J @ Cu
    Phi, G = rk4_map(A_c, np.hstack([lin.B_tau, Bw_c]), lin.dt, lin.substeps)
    G_tau, G_w = G[:, :6], G[:, 6:]
    A, B = np.zeros((n, n)), np.zeros((n, nu))
    A[iy:iy + 12] = Phi @ Cz[IN["y"]] + G_tau @ Oz[OUT["tau"]]
    B[iy:iy + 12] = G_tau @ Ou[OUT["tau"]]
    B[iy:iy + 12, :nw] += G_w
    A[im:im + nm], B[im:im + nm] = Oz[OUT["ms"].start + km], Ou[OUT["ms"].start + km]
    A[is_:is_ + ns], B[is_:is_ + ns] = Oz[OUT["ss"].start + ks], Ou[OUT["ss"].start + ks]
    for iw, Az, Au in wave_rows:
        A[iw:iw + nwv], B[iw:iw + nwv] = Az, Au
    C, D, outs, ins = port_outputs(lin, Cz, Cu, iy, n, terminated)
    n_y = C.shape[0]
    sent_C, sent_D, lags = [], [], []
    for name, width, lag in delayed:
        if name.startswith("packet"):
            key = "psm" if name == "packet_sm" else "pms"
            sent_C.append(Oz[OUT[key]])
            sent_D.append(Ou[OUT[key]])
        else:   # the replayed filter, a state of the decoder
            iw = iw_sm if name == "wave_past_m" else iw_ms
            rows = np.zeros((3, n))
            rows[:, iw + COPY.start:iw + COPY.stop] = np.eye(3)
            sent_C.append(rows)
            sent_D.append(np.zeros((3, nu)))
        ins += [f"{name}[{i}]" for i in range(width)]
        outs += [f"{name}_sent[{i}]" for i in range(width)]
        lags += [lag] * width
    if sent_C:
        C, D = np.vstack([C] + sent_C), np.vstack([D] + sent_D)
    states = ([f"q_m[{i}]" for i in range(3)] + [f"qd_m[{i}]" for i in range(3)]
              + [f"q_s[{i}]" for i in range(3)] + [f"qd_s[{i}]" for i in range(3)]
              + [f"master_state[{j}]" for j in km] + [f"slave_state[{j}]" for j in ks]
              + [f"wave_{side}[{j}]" for side in ("sm", "ms") for j in range(nwv)])
    name = f"{lin.scenario.name} {'closed loop' if terminated else 'two-port'} (delay-free part)"
    free = ct.ss(A, B, C, D, lin.dt, inputs=ins, outputs=outs, states=states, name=name)
    return DelayedLTI(free, nw, n_y, tuple(lags))
