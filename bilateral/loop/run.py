"""The closed loop's template: one function for every controller pair, compiled once per pair.

:func:`run_loop` calls the global names ``master_step`` and ``slave_step``; they name stubs
here, and :mod:`bilateral.loop.assembly` compiles a copy of the loop for each controller pair
with those names bound to the pair's compiled steps (no dispatch, nothing compiled that the
scenario does not use). :func:`run_batch` runs many loops of one pair over threads.

Arguments are grouped as tuples (numba passes them unboxed):

``grid = (n_steps, dt, substeps, log_every, max_speed, sing_tol)``
    ticks, control period [s], RK4 steps per tick, ticks per logged row, the joint speed that
    stops a run [rad/s], the ``|sin q2|`` below which an arm is singular;
``plant = (kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s)``
    the true arms: link lengths [m], base parameters [kg m^2], home pose;
``forces = (op, env)``
    the operator's and the environment's parameter arrays;
``ctrl = (mp, mstate, sp, sstate)``
    the controllers' packed parameters and states (updated in place);
``chan = (rows_ms, ncs_ms, ip_ms, fp_ms, rows_sm, ncs_sm, ip_sm, fp_sm)``
    each direction of the channel (master -> slave, slave -> master): ring-buffer rows,
    integer-state entries and parameters (:mod:`bilateral.channels.registry`).

The channel's kernels are the global names ``channel_send``, ``channel_receive``,
``channel_decode`` (the receiving side's decoding, a no-op for most channels; the three are
called by :func:`_through_channel`) and ``channel_end_tick`` (the sides' exchange and the
channel's own trace columns, a no-op for most channels), and the operator's and environment's
``operator_drive``, ``operator_force``, ``environment_force`` (here and in
:mod:`.planar_plant`), bound per part like the controllers' steps.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..controllers.layout import (
    MASTER_OUT_AM, MASTER_OUT_FM, N_MASTER_IN, N_MASTER_OUT, N_SLAVE_IN, N_SLAVE_OUT, SLAVE_OUT_FS,
)
from ..controllers.vectors import vec3
from .kernels import log_estimates, log_row, master_inputs_into, slave_inputs_into
from .planar_plant import (
    arm_task, environment_force, joint_torque, mass_factor, master_qdd_factored,
    operator_drive, operator_force, plant_rhs, rk4_step, slave_qdd_factored, tuple3, tuple6,
    tuple12,
)
from .status import STATUS_OK, check_measured
from ..channels.registry import no_decode as channel_decode  # noqa: F401  (rebound per channel)
from ..channels.registry import no_end_tick as channel_end_tick  # noqa: F401  (rebound per channel)


# Stubs the assembly replaces (bilateral.loop.assembly): they raise when called, and are
# typed like the kernels they stand for, so that the template compiles.
@njit(cache=True)
def channel_send(k, buf, cs, packet, ip, fp):
    if k >= 0:
        raise ValueError("run_loop is a template: compile it for a channel "
                         "(bilateral.loop.assembly.compiled_loop)")


@njit(cache=True)
def channel_receive(k, buf, cs, ip, fp):
    if k >= 0:
        raise ValueError("run_loop is a template: compile it for a channel "
                         "(bilateral.loop.assembly.compiled_loop)")
    return 0


@njit(cache=True)
def master_step(t, state, inputs, params, dt, out, meas):
    raise ValueError("run_loop is a template: compile it for a controller pair "
                     "(bilateral.loop.assembly.compiled_loop)")


@njit(cache=True)
def slave_step(t, state, inputs, params, dt, out, meas):
    raise ValueError("run_loop is a template: compile it for a controller pair "
                     "(bilateral.loop.assembly.compiled_loop)")


@njit(cache=True, inline="always")
def _alpha_at(t, t_alpha, alpha, op):
    """The operator's drive at ``t`` and the time it is for, evaluated anew only if ``t`` is
    another time than ``t_alpha``."""
    if t != t_alpha:
        return operator_drive(t, op), t
    return alpha, t_alpha


@njit(cache=True, inline="always")
def _integrate_tick(y, t, h, substeps, tau_m, tau_s, par, tr_m, L_m, jac_m, fh, tr_s, L_s,
                    jac_s, fe, t_alpha, alpha):
    """``substeps`` RK4 steps of both arms over one tick with the commands held.

    Stage 1 of the first step is the measured state at ``t``: its kinematics (``tr_*``,
    ``jac_*``), mass-matrix factors ``L_*`` and forces ``fh``, ``fe`` are reused. Returns the
    new state and the last ``alpha_0`` evaluation ``(t_alpha, alpha)``.
    """
    theta_m, theta_s, op = par[1], par[4], par[6]
    h2 = 0.5 * h
    h6 = h / 6.0
    for sub in range(substeps):
        ts = t + sub * h
        if sub == 0:
            qdd1_m = master_qdd_factored(theta_m, tr_m, L_m, jac_m, fh, y[3], y[4], y[5], tau_m)
            qdd1_s = slave_qdd_factored(theta_s, tr_s, L_s, jac_s, fe, y[9], y[10], y[11],
                                        tau_s)
        else:
            alpha, t_alpha = _alpha_at(ts, t_alpha, alpha, op)
            k1 = plant_rhs(ts, alpha, y, tau_m, tau_s, par)
            qdd1_m = (k1[3], k1[4], k1[5])
            qdd1_s = (k1[9], k1[10], k1[11])
        t_mid = ts + 0.5 * h
        alpha, t_alpha = _alpha_at(t_mid, t_alpha, alpha, op)
        alpha_mid = alpha
        t_end = ts + h
        alpha, t_alpha = _alpha_at(t_end, t_alpha, alpha, op)
        y = rk4_step(y, qdd1_m, qdd1_s, t_mid, alpha_mid, t_end, alpha, h, h2, h6, tau_m, tau_s,
                     par)
    return y, t_alpha, alpha


@njit(cache=True, inline="always")
def _through_channel(k, buf, cs, packet, ip, fp, own):
    """One direction of the channel at tick ``k``: ``packet`` sent, what arrives read and
    decoded with the receiving side's ``own`` quantities. ``buf``, ``cs``, ``ip``, ``fp`` are
    the direction's ring buffer, integer state and parameters. Returns the row read."""
    channel_send(k, buf, cs, packet, ip, fp)
    rd = channel_receive(k, buf, cs, ip, fp)
    return channel_decode(k, buf, rd, cs, ip, fp, own)


@njit(cache=True, inline="always")
def _measure(y, par):
    """Both arms' kinematics at the plant state ``y``: the master's ``(trig, jac, x, xd)``
    (:func:`~.planar_plant.arm_task`), then the slave's, as one 8-tuple (``par`` as
    :func:`run_loop` has it)."""
    tr_m, jac_m, xm, xdm = arm_task(y[0], y[1], y[2], y[3], y[4], y[5], par[0], par[2])
    tr_s, jac_s, xs, xds = arm_task(y[6], y[7], y[8], y[9], y[10], y[11], par[3], par[5])
    return tr_m, jac_m, xm, xdm, tr_s, jac_s, xs, xds


@njit(cache=True)
def work_buffers(chan):
    """The controllers' input and output vectors, and each direction's ring buffer and integer
    state: the loop's state besides the plant and the controllers', allocated once per run and
    kept from one span of ticks to the next."""
    rows_ms, ncs_ms, ip_ms, fp_ms, rows_sm, ncs_sm, ip_sm, fp_sm = chan
    return (np.empty(N_MASTER_IN), np.empty(N_MASTER_OUT), np.empty(N_SLAVE_IN),
            np.empty(N_SLAVE_OUT),
            np.empty((rows_sm, 6)),   # slave -> master: x_s, f_e
            np.empty((rows_ms, 9)),   # master -> slave: x_m, xd_m, a_m
            np.zeros(ncs_sm, dtype=np.int64), np.zeros(ncs_ms, dtype=np.int64))


@njit(cache=True)
def run_loop(grid, y0, plant, forces, ctrl, chan, log, span, work):
    """Run the closed loop over ticks ``span = (k_start, k_stop)``, writing rows into ``log``.

    ``y0`` is the plant state at tick ``k_start``; ``work`` (:func:`work_buffers`) and the
    controller states carry over from the span before, so consecutive spans give the bits of
    one call over all of them. ``log`` (C-contiguous) has at least ``n_steps // log_every +
    1`` rows (every logged tick from 0 to ``n_steps`` inclusive: the state at the end of the
    run is the last row when ``n_steps`` is a multiple of ``log_every``); rows that are not
    reached are left untouched. Returns ``(rows, status, t_fail, y)``: rows written since
    tick 0, a ``STATUS_*`` code, the time of the failure [s] (NaN if none) and the plant state
    at ``k_stop`` (the last good one after a failure).
    """
    n_steps, dt, substeps, log_every, max_speed, sing_tol = grid
    # every array is taken out of its tuple here, once: taken out inside the loop, each would
    # cost a reference count per tick
    mp, mstate, sp, sstate = ctrl
    rows_ms, ncs_ms, ip_ms, fp_ms, rows_sm, ncs_sm, ip_sm, fp_sm = chan
    op, env = forces
    par = (tuple3(plant[0]), tuple6(plant[1]), tuple3(plant[2]), tuple3(plant[3]),
           tuple6(plant[4]), tuple3(plant[5]), op, env)
    theta_mt, theta_st = par[1], par[4]
    min_, mout, sin_, sout, buf_sm, buf_ms, cs_sm, cs_ms = work
    flat = log.reshape(log.size)   # one row is N_COLUMNS consecutive values
    ncol = log.shape[1]
    h = dt / substeps
    y = y_prev = tuple12(y0)
    rows = (span[0] + log_every - 1) // log_every   # rows written before the span
    next_log = rows * log_every    # the next tick to log
    t_alpha, alpha = np.nan, (0.0, 0.0, 0.0)   # the operator's drive, last evaluated at t_alpha
    # kinematics of the state at t_k (later computed right after each step, where the
    # divergence check reuses sin q2)
    tr_m, jac_m, xm, xdm, tr_s, jac_s, xs, xds = _measure(y, par)
    # the last span also measures and logs tick n_steps, the state at the end of the run (the
    # commands of its row are those the controllers would apply next), without integrating
    for k in range(span[0], span[1] + (1 if span[1] == n_steps else 0)):
        t = k * dt
        # 1. measurements; RK4 stage 1's mass-matrix factors need only the measured angles:
        # issued now, they execute under the controllers
        alpha, t_alpha = _alpha_at(t, t_alpha, alpha, op)
        fh = operator_force(alpha, xm, xdm, op)
        fe = environment_force(t, xs, xds, env)
        L_m = mass_factor(theta_mt, tr_m)
        L_s = mass_factor(theta_st, tr_s)
        # 2. slave -> master through the channel; 3. the controllers, the master's estimates
        # logged before their update
        rd_sm = _through_channel(k, buf_sm, cs_sm, xs + fe, ip_sm, fp_sm, xm + xdm + fh)
        master_inputs_into(min_, xm, xdm, y, fh, buf_sm, rd_sm)
        logging = log_every > 0 and k == next_log
        base = rows * ncol
        if logging:
            log_estimates(flat, base, mstate)
        master_step(t, mstate, min_, mp, dt, mout, tr_m)
        rd_ms = _through_channel(k, buf_ms, cs_ms, xm + xdm + vec3(mout, MASTER_OUT_AM), ip_ms,
                                 fp_ms, xs + xds + fe)
        slave_inputs_into(sin_, xs, xds, y, fe, buf_ms, rd_ms)
        slave_step(t, sstate, sin_, sp, dt, sout, tr_s)
        channel_end_tick(k, buf_sm, ip_sm, buf_ms, ip_ms, flat, base, logging)
        tau_m = joint_torque(jac_m, vec3(mout, MASTER_OUT_FM))   # held over the tick
        tau_s = joint_torque(jac_s, vec3(sout, SLAVE_OUT_FS))
        # 4. log (state at t_k and the commands applied over the tick)
        if logging:
            log_row(flat, base, t, y, xm, xs, xdm, xds, fh, fe, mout, sout)
            rows += 1
            next_log += log_every
        if k == n_steps:
            break
        # 5. integrate the plant; the new state's kinematics are the next tick's measurement,
        # and give sin q2 for the check
        y_prev = y
        y, t_alpha, alpha = _integrate_tick(y, t, h, substeps, tau_m, tau_s, par, tr_m, L_m,
                                            jac_m, fh, tr_s, L_s, jac_s, fe, t_alpha, alpha)
        tr_m, jac_m, xm, xdm, tr_s, jac_s, xs, xds = _measure(y, par)
        status = check_measured(y, tr_m[6], tr_s[6], max_speed, sing_tol)
        if status != STATUS_OK:
            return rows, status, (k + 1) * dt, np.array(y_prev)
    return rows, STATUS_OK, np.nan, np.array(y)


@njit(cache=True, parallel=True)
def run_batch(order, grid, y, plant, forces, mp, mp_len, mstate, sp, sp_len, sstate, chan, log,
              log_start, span, work, rows_out, status_out, t_fail_out):
    """Advance many closed loops of one combination of parts over ticks ``span`` in one call,
    over numba's threads.

    Run ``r`` has the scalars ``grid[i][r]`` and the rows ``y[r]``, ``plant[i][r]``, ... of the
    2-D arrays (``mp[r, :mp_len[r]]``: controller parameters of varying length); it logs into
    ``log[log_start[r]:log_start[r + 1]]``; its state ``y[r]``, controller states ``mstate[r]``,
    ``sstate[r]`` and buffers ``work[i][r]`` are updated in place. A run that has stopped
    (``status_out[r] != 0``) or ended before the span is skipped. Runs start in the order
    ``order`` (longest first: with a chunk size of 1, see :func:`bilateral.simulate_batch`,
    each thread takes the next run when it is free). ``chan`` holds, per direction, ``rows``,
    ``ncs`` (one value per run), ``ip``, its lengths, ``fp``, its lengths.
    """
    n_steps, dt, substeps, log_every, max_speed, sing_tol = grid
    kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s = plant
    op, op_len, env, env_len = forces
    rows_ms, ncs_ms, ip_ms, ip_ms_len, fp_ms, fp_ms_len = chan[0:6]
    rows_sm, ncs_sm, ip_sm, ip_sm_len, fp_sm, fp_sm_len = chan[6:12]
    min_, mout, sin_, sout, buf_sm, buf_ms, cs_sm, cs_ms = work
    for j in prange(order.shape[0]):
        r = order[j]
        stop = min(span[1], n_steps[r])
        if status_out[r] != 0 or span[0] >= stop:
            continue
        rows, status, t_fail, y_r = run_loop(
            (n_steps[r], dt[r], substeps[r], log_every[r], max_speed[r], sing_tol), y[r],
            (kin_m[r], theta_m[r], xhome_m[r], kin_s[r], theta_s[r], xhome_s[r]),
            (op[r, :op_len[r]], env[r, :env_len[r]]),
            (mp[r, :mp_len[r]], mstate[r], sp[r, :sp_len[r]], sstate[r]),
            (rows_ms[r], ncs_ms[r], ip_ms[r, :ip_ms_len[r]], fp_ms[r, :fp_ms_len[r]],
             rows_sm[r], ncs_sm[r], ip_sm[r, :ip_sm_len[r]], fp_sm[r, :fp_sm_len[r]]),
            log[log_start[r]:log_start[r + 1]], (span[0], stop),
            (min_[r], mout[r], sin_[r], sout[r], buf_sm[r, :rows_sm[r]], buf_ms[r, :rows_ms[r]],
             cs_sm[r, :ncs_sm[r]], cs_ms[r, :ncs_ms[r]]))
        rows_out[r] = rows
        status_out[r] = status
        t_fail_out[r] = t_fail
        for i in range(y_r.shape[0]):
            y[r, i] = y_r[i]
