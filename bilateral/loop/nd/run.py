"""The dimension-generic closed loop's templates: any two chain arms, any task dimension.

The tick is that of :mod:`bilateral.loop.run` (measure, slave -> master through the channel,
master controller, master -> slave, slave controller, log, integrate with the commands held by
``substeps`` RK4 steps, check), over arrays: every buffer is allocated once per run
(:func:`bilateral.loop.nd.assembly.nd_work`), so a tick allocates nothing.

The templates read globals that :mod:`bilateral.loop.nd.assembly` binds per combination of
parts and dimensions: the dimensions ``D``, ``NM``, ``NS``, ``BM`` (task, joints, master's base
parameters), the controllers' input offsets ``MI_*``, ``SI_*``, output offsets ``MO_*``,
``SO_*``, the master state's ``MS_THETA``, ``MS_XR``, the trace's ``COL_*``, and the parts'
kernels ``master_step``, ``slave_step``, ``channel_send``, ``channel_receive``,
``channel_decode`` (with the receiving side's position as ``local``; bound only for a channel
composed with ``[mapping]``, :mod:`bilateral.mapping`, a no-op otherwise),
``nd_operator_force(t, x, xd, params, out)``, ``nd_environment_force(t, x, xd, params, out)``.

Arguments: ``grid = (n_steps, dt, substeps, log_every, max_speed, sing_tol)``, ``plant =
(arm_m, arm_s)`` (:class:`~bilateral.controllers.nd.arm.NdArm`), ``forces = (op, env)``,
``ctrl = (mp, mstate, sp, sstate)``, ``chan`` as in :mod:`bilateral.loop.run`, ``work`` an
:class:`~bilateral.loop.nd.assembly.NdWork`.
"""

from __future__ import annotations

import numpy as np

from ...controllers.nd.arm import kinematics_into, measure_into
from ...robots.chain.aba import aba_forward_dynamics_into
from .status import (
    STATUS_SINGULAR_TASK_MASTER, STATUS_SINGULAR_TASK_SLAVE, check_nd_state,
)
from ..status import STATUS_OK
from ...channels.registry import no_decode as channel_decode  # noqa: F401  (rebound per channel)
from .rk4 import rk4_stages  # noqa: F401  (rebound to a copy bound to plant_deriv)
from .plant_view import plant_view, stage_view


def _arm_qdd(q, qd, tau, f, sign, arm, out):
    """Joint accelerations of an arm under ``tau + sign J^T f`` (``J`` and the link frames
    in ``arm.work`` from :func:`kinematics_into` at ``(q, qd)``), into ``out``, by the
    articulated-body algorithm (:mod:`bilateral.robots.chain.aba`)."""
    d, n = arm.J.shape
    for j in range(n):
        s = tau[j]
        for i in range(d):
            s += sign * arm.J[i, j] * f[i]
        arm.fq[j] = s
    aba_forward_dynamics_into(q, qd, arm.fq, arm.ch, arm.work, out, False)


def plant_deriv(t, y, plant, forces, w, dy):
    """``dy/dt`` of ``y = (q_m, qd_m, q_s, qd_s)`` at ``t`` with the commands ``w.tau_m``,
    ``w.tau_s`` held and the operator's and environment's forces evaluated at ``(t, y)``."""
    arm_m, arm_s = plant
    op, env = forces
    qm, qdm = y[0:NM], y[NM:2 * NM]
    qs, qds = y[2 * NM:2 * NM + NS], y[2 * NM + NS:2 * NM + 2 * NS]
    kinematics_into(qm, qdm, arm_m)
    nd_operator_force(t, arm_m.x, arm_m.xd, op, w.f_stage)
    _arm_qdd(qm, qdm, w.tau_m, w.f_stage, 1.0, arm_m, dy[NM:2 * NM])
    kinematics_into(qs, qds, arm_s)
    nd_environment_force(t, arm_s.x, arm_s.xd, env, w.f_stage)
    _arm_qdd(qs, qds, w.tau_s, w.f_stage, -1.0, arm_s, dy[2 * NM + NS:2 * NM + 2 * NS])
    for i in range(NM):
        dy[i] = qdm[i]
    for i in range(NS):
        dy[2 * NM + i] = qds[i]


def measured_deriv(y, plant, w, dy):
    """:func:`plant_deriv` at the tick's own time and state, from its measurement (the arms'
    ``J``, their joint transforms and the forces ``w.fh``, ``w.fe`` evaluated at the tick):
    the same numbers without the kinematics evaluated again."""
    arm_m, arm_s = plant
    qm, qdm = y[0:NM], y[NM:2 * NM]
    qs, qds = y[2 * NM:2 * NM + NS], y[2 * NM + NS:2 * NM + 2 * NS]
    _arm_qdd(qm, qdm, w.tau_m, w.fh, 1.0, arm_m, dy[NM:2 * NM])
    _arm_qdd(qs, qds, w.tau_s, w.fe, -1.0, arm_s, dy[2 * NM + NS:2 * NM + 2 * NS])
    for i in range(NM):
        dy[i] = qdm[i]
    for i in range(NS):
        dy[2 * NM + i] = qds[i]


def integrate_tick(t, h, substeps, plant, forces, w):
    """``substeps`` classical RK4 steps of ``w.y`` (in place) over one tick (stage 1 of the
    first from the tick's measurement, :func:`measured_deriv`; the other stages
    :func:`~bilateral.loop.nd.rk4.rk4_stages` of :func:`plant_deriv`)."""
    y, k1 = w.y, w.k1
    m = y.shape[0]
    for sub in range(substeps):
        ts = t + sub * h
        if sub == 0:
            measured_deriv(y, plant, w, k1)
        else:
            plant_deriv(ts, y, plant, forces, w, k1)
        rk4_stages(ts, h, m, plant, forces, w)


def exchange(k, t, dt, plant, ctrl, chan, w):
    """Steps 2-3 of a tick: the packets through the channel and both controllers; ``w.tau_m``,
    ``w.tau_s`` receive ``J^T f_m``, ``J^T f_s``."""
    arm_m, arm_s = plant
    mp, mstate, sp, sstate = ctrl
    rows_ms, ncs_ms, ip_ms, fp_ms, rows_sm, ncs_sm, ip_sm, fp_sm = chan
    y, mi, si = w.y, w.min_, w.sin_
    for i in range(D):
        w.pk_sm[i] = arm_s.x[i]
        w.pk_sm[D + i] = w.fe[i]
    channel_send(k, w.buf_sm, w.cs_sm, w.pk_sm, ip_sm, fp_sm)
    rd = channel_receive(k, w.buf_sm, w.cs_sm, ip_sm, fp_sm)
    rd = channel_decode(k, w.buf_sm, rd, w.cs_sm, ip_sm, fp_sm, arm_m.x)
    for i in range(D):
        mi[MI_X + i], mi[MI_XD + i], mi[MI_FH + i] = arm_m.x[i], arm_m.xd[i], w.fh[i]
        mi[MI_XS + i], mi[MI_FE + i] = w.buf_sm[rd, i], w.buf_sm[rd, D + i]
    for i in range(NM):
        mi[MI_Q + i], mi[MI_QD + i] = y[i], y[NM + i]
    master_step(t, mstate, mi, mp, dt, w.mout, arm_m)
    for i in range(D):
        w.pk_ms[i], w.pk_ms[D + i] = arm_m.x[i], arm_m.xd[i]
        w.pk_ms[2 * D + i] = w.mout[MO_AM + i]
    channel_send(k, w.buf_ms, w.cs_ms, w.pk_ms, ip_ms, fp_ms)
    rd = channel_receive(k, w.buf_ms, w.cs_ms, ip_ms, fp_ms)
    rd = channel_decode(k, w.buf_ms, rd, w.cs_ms, ip_ms, fp_ms, arm_s.x)
    for i in range(D):
        si[SI_X + i], si[SI_XD + i], si[SI_FE + i] = arm_s.x[i], arm_s.xd[i], w.fe[i]
        si[SI_XM + i], si[SI_XDM + i] = w.buf_ms[rd, i], w.buf_ms[rd, D + i]
        si[SI_AM + i] = w.buf_ms[rd, 2 * D + i]
    for i in range(NS):
        si[SI_Q + i], si[SI_QD + i] = y[2 * NM + i], y[2 * NM + NS + i]
    slave_step(t, sstate, si, sp, dt, w.sout, arm_s)
    for j in range(NM):
        s = 0.0
        for i in range(D):
            s += arm_m.J[i, j] * w.mout[MO_FM + i]
        w.tau_m[j] = s
    for j in range(NS):
        s = 0.0
        for i in range(D):
            s += arm_s.J[i, j] * w.sout[SO_FS + i]
        w.tau_s[j] = s


def log_row(flat, base, t, plant, mstate, w):
    """One row: the state at ``t_k``, its measurement, the forces, the commands of the tick,
    ``S`` and the master's estimates (before their update: ``w.theta_log``)."""
    arm_m, arm_s = plant
    y = w.y
    flat[base + COL_T] = t
    for i in range(NM):
        flat[base + COL_QM + i] = y[i]
        flat[base + COL_QDM + i] = y[NM + i]
    for i in range(NS):
        flat[base + COL_QS + i] = y[2 * NM + i]
        flat[base + COL_QDS + i] = y[2 * NM + NS + i]
    for i in range(D):
        flat[base + COL_XM + i] = arm_m.x[i]
        flat[base + COL_XS + i] = arm_s.x[i]
        flat[base + COL_VM + i] = arm_m.xd[i]
        flat[base + COL_VS + i] = arm_s.xd[i]
        flat[base + COL_FH + i] = w.fh[i]
        flat[base + COL_FE + i] = w.fe[i]
        flat[base + COL_FM + i] = w.mout[MO_FM + i]
        flat[base + COL_FS + i] = w.sout[SO_FS + i]
        flat[base + COL_AM + i] = w.mout[MO_AM + i]
        flat[base + COL_S + i] = w.sout[SO_S + i]
        flat[base + COL_XR + i] = w.theta_log[BM + i]
    for i in range(BM):
        flat[base + COL_THETA + i] = w.theta_log[i]


def run_nd_loop(grid, plant, forces, ctrl, chan, log, span, work):
    """Run the loop over ticks ``span = (k_start, k_stop)``, rows into ``log``; the plant
    state is ``work.y`` (updated in place; ``work.y_prev`` the state a tick before). Returns
    ``(rows, status, t_fail)`` as :func:`bilateral.loop.run.run_loop` does."""
    n_steps, dt, substeps, log_every, max_speed, sing_tol = grid
    arm_m, arm_s = plant
    mstate = ctrl[1]
    w = work
    op, env = forces
    flat = log.reshape(log.size)
    ncol = log.shape[1]
    slim, sw = (plant_view(arm_m), plant_view(arm_s)), stage_view(w)  # what the integration reads
    h = dt / substeps
    rows = (span[0] + log_every - 1) // log_every
    next_log = rows * log_every
    for k in range(span[0], span[1] + (1 if span[1] == n_steps else 0)):
        t = k * dt
        y = w.y
        pm = measure_into(y[0:NM], y[NM:2 * NM], arm_m)
        ps = measure_into(y[2 * NM:2 * NM + NS], y[2 * NM + NS:2 * NM + 2 * NS], arm_s)
        if pm < sing_tol or ps < sing_tol:
            for i in range(y.shape[0]):
                y[i] = w.y_prev[i]
            return rows, (STATUS_SINGULAR_TASK_MASTER if pm < sing_tol
                          else STATUS_SINGULAR_TASK_SLAVE), t
        nd_operator_force(t, arm_m.x, arm_m.xd, op, w.fh)
        nd_environment_force(t, arm_s.x, arm_s.xd, env, w.fe)
        logging = log_every > 0 and k == next_log
        if logging:
            for i in range(BM):
                w.theta_log[i] = mstate[MS_THETA + i]
            for i in range(D):
                w.theta_log[BM + i] = mstate[MS_XR + i]
        exchange(k, t, dt, plant, ctrl, chan, w)
        if logging:
            log_row(flat, rows * ncol, t, plant, mstate, w)
            rows += 1
            next_log += log_every
        if k == n_steps:
            break
        for i in range(y.shape[0]):
            w.y_prev[i] = y[i]
        integrate_tick(t, h, substeps, slim, forces, sw)
        status = check_nd_state(y, NM, arm_m.lower, arm_m.upper, arm_s.lower,
                                arm_s.upper, max_speed)
        if status != STATUS_OK:
            for i in range(y.shape[0]):
                y[i] = w.y_prev[i]
            return rows, status, (k + 1) * dt
    return rows, STATUS_OK, np.nan
