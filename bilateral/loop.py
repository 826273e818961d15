"""The compiled closed loop: both arms, operator, environment, channel and controllers.

Every control tick ``k`` (period ``dt``, zero-order hold):

1. measure both arms (task pose from home, task velocity) and the interaction forces;
2. the slave's packet ``(x_s, f_e)`` passes the channel to the master;
3. the master controller gives ``f_m``, ``a_m``; its packet ``(x_m, xd_m, a_m)`` passes the
   channel to the slave; the slave controller gives ``f_s``;
4. the joint torques ``J^T f_m``, ``J^T f_s`` are held while both arms, with the operator's
   and environment's forces evaluated continuously, are integrated over ``[t_k, t_k + dt)``
   by ``substeps`` RK4 steps;
5. one row is logged every ``log_every`` ticks; the new state is checked (finite, away from
   the singularity, joint speeds below ``max_speed``) and the loop stops at the first failure.

The channel delays each direction by ``delay_steps`` ticks (0: ideal).

Speed (docs/performance.md). Nothing in a tick allocates: the arm kernels work on floats and
tuples of floats (:func:`~bilateral.robots.planar3r_kernels.arm_trig` and friends), so LLVM keeps
them in registers, and no kernel called in a tick can raise, so no array is reference-counted.
Work that a tick would otherwise repeat is done once, without changing a single rounding: the
sines and cosines of the measured joint angles serve the measurement, the paper's two
controllers (called directly, not through the dispatch, which would cost the reference
counting of four arrays per call), RK4 stage 1 (same state, same time) and the singularity
check; ``alpha_0(t)`` is evaluated once per distinct stage time (stages 2 and 3 share
``t + h/2``; the last stage's time is usually the next tick's). The results are bit-identical to
the straightforward loop, which evaluates everything anew at every stage (``tests/perf``).

:func:`run_batch` runs many closed loops in one compiled call, spread over threads; each run
executes exactly :func:`run_loop`, so a run gives the same bits alone or in a batch.
:data:`run_loop_paper` and :data:`run_batch_paper` are the same functions compiled for the
paper's controller pair only (see :func:`loop_for`).
"""

from __future__ import annotations

import math
import types

import numpy as np
from numba import njit, prange

from .controllers.dispatch import MASTER_IMPEDANCE, SLAVE_SLIDING_MODE, master_step, slave_step
from .controllers.layout import N_MASTER_IN, N_MASTER_OUT, N_SLAVE_IN, N_SLAVE_OUT
from .controllers.master_impedance import master_impedance_step_trig
from .controllers.slave_sliding_mode import sliding_mode_step_trig
from .interaction.models import alpha_0_tuple, environment_force_tuple, operator_force_alpha
from .robots.planar3r_kernels import (
    arm_trig,
    forward_dynamics_factored,
    forward_dynamics_trig,
    mass_factor_trig,
    pose_jacobian_trig,
)
from .trace_layout import (
    COL_AM, COL_FE, COL_FH, COL_FM, COL_FS, COL_QDM, COL_QDS, COL_QM, COL_QS, COL_S,
    COL_T, COL_THETA, COL_VM, COL_VS, COL_XM, COL_XR, COL_XS,
)

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_SINGULAR_MASTER = 2
STATUS_SINGULAR_SLAVE = 3
STATUS_SPEED = 4
STATUS_MESSAGES = {
    STATUS_OK: "ok",
    STATUS_NONFINITE: "the state became NaN or infinite",
    STATUS_SINGULAR_MASTER: "the master arm reached its singularity (|sin q2| below tolerance)",
    STATUS_SINGULAR_SLAVE: "the slave arm reached its singularity (|sin q2| below tolerance)",
    STATUS_SPEED: "a joint speed exceeded max_joint_speed",
}


@njit(cache=True)
def _arm_task(q0, q1, q2, w0, w1, w2, kin, xhome):
    """Kinematics of one arm at joint angles ``q`` [rad] and velocities ``w`` [rad/s].

    Returns ``(trig, jac, x, xd)``: :func:`arm_trig`'s 12 sines and cosines, rows 0-1 of the
    Jacobian (row 2 is ones), the task pose from home ``x`` and the task velocity ``xd``.
    ``kin`` and ``xhome`` are 3-tuples.
    """
    tr = arm_trig(q0, q1, q2)
    px, py, j00, j01, j02, j10, j11, j12 = pose_jacobian_trig(kin, tr[0], tr[1], tr[2],
                                                              tr[3], tr[4], tr[5])
    x = (px - xhome[0], py - xhome[1], q0 + q1 + q2 - xhome[2])
    xd = (j00 * w0 + j01 * w1 + j02 * w2, j10 * w0 + j11 * w1 + j12 * w2, w0 + w1 + w2)
    return tr, (j00, j01, j02, j10, j11, j12), x, xd


@njit(cache=True)
def _jT(jac, f):
    """``J^T f`` [N m] for Jacobian rows 0-1 ``jac`` (row 2 is ones) and a task wrench ``f``."""
    return (jac[0] * f[0] + jac[3] * f[1] + f[2],
            jac[1] * f[0] + jac[4] * f[1] + f[2],
            jac[2] * f[0] + jac[5] * f[1] + f[2])


@njit(cache=True)
def _qdd(theta, tr, w0, w1, w2, tau):
    """Joint accelerations [rad/s^2] of an arm (``tr`` from :func:`arm_trig`)."""
    return forward_dynamics_trig(theta, tr[6], tr[7], tr[8], tr[9], tr[10], tr[11],
                                 w0, w1, w2, tau[0], tau[1], tau[2])


@njit(cache=True)
def _master_qdd(theta, tr, jac, fh, w0, w1, w2, tau_cmd):
    """Master: joint torque ``tau_cmd + J^T f_h``."""
    tf = _jT(jac, fh)
    return _qdd(theta, tr, w0, w1, w2, (tau_cmd[0] + tf[0], tau_cmd[1] + tf[1],
                                        tau_cmd[2] + tf[2]))


@njit(cache=True)
def _slave_qdd(theta, tr, jac, fe, w0, w1, w2, tau_cmd):
    """Slave: joint torque ``tau_cmd - J^T f_e``."""
    tf = _jT(jac, fe)
    return _qdd(theta, tr, w0, w1, w2, (tau_cmd[0] - tf[0], tau_cmd[1] - tf[1],
                                        tau_cmd[2] - tf[2]))


@njit(cache=True)
def _factor(theta, tr):
    """Cholesky factor of the arm's mass matrix (``tr`` from :func:`arm_trig`)."""
    return mass_factor_trig(theta, tr[7], tr[9], tr[11])


@njit(cache=True)
def _master_qdd_f(theta, tr, L, jac, fh, w0, w1, w2, tau_cmd):
    """:func:`_master_qdd` with the mass matrix's factor ``L`` given."""
    tf = _jT(jac, fh)
    return forward_dynamics_factored(theta, L, tr[6], tr[8], tr[10], w0, w1, w2,
                                     tau_cmd[0] + tf[0], tau_cmd[1] + tf[1], tau_cmd[2] + tf[2])


@njit(cache=True)
def _slave_qdd_f(theta, tr, L, jac, fe, w0, w1, w2, tau_cmd):
    """:func:`_slave_qdd` with the mass matrix's factor ``L`` given."""
    tf = _jT(jac, fe)
    return forward_dynamics_factored(theta, L, tr[6], tr[8], tr[10], w0, w1, w2,
                                     tau_cmd[0] - tf[0], tau_cmd[1] - tf[1], tau_cmd[2] - tf[2])


@njit(cache=True)
def _dydt(y, qdd_m, qdd_s):
    return (y[3], y[4], y[5], qdd_m[0], qdd_m[1], qdd_m[2],
            y[9], y[10], y[11], qdd_s[0], qdd_s[1], qdd_s[2])


@njit(cache=True)
def _rhs(alpha, y, tau_m, tau_s, par):
    """Plant derivative of the 12-tuple ``y`` with ``alpha = alpha_0(t)`` given.

    ``par = (kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, inter)`` as tuples.
    """
    kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, inter = par
    tr, jac, x, xd = _arm_task(y[0], y[1], y[2], y[3], y[4], y[5], kin_m, xhome_m)
    fh = operator_force_alpha(alpha, x[0], x[1], x[2], xd[0], xd[1], xd[2], inter)
    qdd_m = _master_qdd(theta_m, tr, jac, fh, y[3], y[4], y[5], tau_m)
    tr, jac, x, xd = _arm_task(y[6], y[7], y[8], y[9], y[10], y[11], kin_s, xhome_s)
    fe = environment_force_tuple(x[0], x[1], x[2], xd[0], xd[1], xd[2], inter)
    qdd_s = _slave_qdd(theta_s, tr, jac, fe, y[9], y[10], y[11], tau_s)
    return _dydt(y, qdd_m, qdd_s)


@njit(cache=True, error_model="numpy")
def _lin3(a, c, b):
    """``a + c b`` for 3-tuples."""
    return a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2]


@njit(cache=True, error_model="numpy")
def _rk4_combine(a, c, b1, b2, b3, b4):
    """``a + c (b1 + 2 b2 + 2 b3 + b4)`` for 3-tuples."""
    return (a[0] + c * (b1[0] + 2.0 * b2[0] + 2.0 * b3[0] + b4[0]),
            a[1] + c * (b1[1] + 2.0 * b2[1] + 2.0 * b3[1] + b4[1]),
            a[2] + c * (b1[2] + 2.0 * b2[2] + 2.0 * b3[2] + b4[2]))


@njit(cache=True)
def _stage_prep(q, theta):
    """Sines, cosines and mass-matrix factor of an arm at joint angles ``q``."""
    tr = arm_trig(q[0], q[1], q[2])
    return tr, _factor(theta, tr)


@njit(cache=True, inline="always")
def _stage_qdd(prep_m, prep_s, qm, vm, qs, vs, alpha, tau_m, tau_s, par):
    """Joint accelerations of both arms at an RK4 stage prepared by :func:`_stage_prep`.

    Inlined (numba IR level) with :func:`_rk4_step` into the loop: passing the parameter tuples
    through calls costs more than the work (about 8 % of a tick).
    """
    kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, inter = par
    tr_m, L_m = prep_m
    tr_s, L_s = prep_s
    px, py, j00, j01, j02, j10, j11, j12 = pose_jacobian_trig(kin_m, tr_m[0], tr_m[1], tr_m[2],
                                                              tr_m[3], tr_m[4], tr_m[5])
    fh = operator_force_alpha(alpha, px - xhome_m[0], py - xhome_m[1],
                              qm[0] + qm[1] + qm[2] - xhome_m[2],
                              j00 * vm[0] + j01 * vm[1] + j02 * vm[2],
                              j10 * vm[0] + j11 * vm[1] + j12 * vm[2], vm[0] + vm[1] + vm[2],
                              inter)
    qdd_m = _master_qdd_f(theta_m, tr_m, L_m, (j00, j01, j02, j10, j11, j12), fh,
                          vm[0], vm[1], vm[2], tau_m)
    px, py, j00, j01, j02, j10, j11, j12 = pose_jacobian_trig(kin_s, tr_s[0], tr_s[1], tr_s[2],
                                                              tr_s[3], tr_s[4], tr_s[5])
    fe = environment_force_tuple(px - xhome_s[0], py - xhome_s[1],
                                 qs[0] + qs[1] + qs[2] - xhome_s[2],
                                 j00 * vs[0] + j01 * vs[1] + j02 * vs[2],
                                 j10 * vs[0] + j11 * vs[1] + j12 * vs[2], vs[0] + vs[1] + vs[2],
                                 inter)
    qdd_s = _slave_qdd_f(theta_s, tr_s, L_s, (j00, j01, j02, j10, j11, j12), fe,
                         vs[0], vs[1], vs[2], tau_s)
    return qdd_m, qdd_s


@njit(cache=True, inline="always")
def _rk4_step(y, qdd1_m, qdd1_s, alpha_mid, alpha_end, h, h2, h6, tau_m, tau_s, par):
    """Stages 2-4 of one RK4 step of the 12-tuple ``y`` and the update; stage 1's joint
    accelerations ``qdd1_*`` are given.

    The arithmetic is that of ``y + h/6 (k1 + 2 k2 + 2 k3 + k4)`` with ``k_i = rhs(y_i)``, in an
    order that overlaps work. A stage's joint angles depend only on the previous stage's
    velocities, so its sines, cosines and mass-matrix factorisation (square roots and
    divisions: the longest dependency chain) are issued before the previous stage's solve and
    execute under its latency; only the triangular solves remain on the critical path.
    """
    theta_m, theta_s = par[1], par[4]
    qm, vm = (y[0], y[1], y[2]), (y[3], y[4], y[5])
    qs, vs = (y[6], y[7], y[8]), (y[9], y[10], y[11])
    # stage 2: angles q + h/2 qd need no acceleration
    q2m, q2s = _lin3(qm, h2, vm), _lin3(qs, h2, vs)
    p2m, p2s = _stage_prep(q2m, theta_m), _stage_prep(q2s, theta_s)
    v2m, v2s = _lin3(vm, h2, qdd1_m), _lin3(vs, h2, qdd1_s)
    # stage 3: angles q + h/2 v2
    q3m, q3s = _lin3(qm, h2, v2m), _lin3(qs, h2, v2s)
    p3m, p3s = _stage_prep(q3m, theta_m), _stage_prep(q3s, theta_s)
    qdd2_m, qdd2_s = _stage_qdd(p2m, p2s, q2m, v2m, q2s, v2s, alpha_mid, tau_m, tau_s, par)
    v3m, v3s = _lin3(vm, h2, qdd2_m), _lin3(vs, h2, qdd2_s)
    # stage 4: angles q + h v3
    q4m, q4s = _lin3(qm, h, v3m), _lin3(qs, h, v3s)
    p4m, p4s = _stage_prep(q4m, theta_m), _stage_prep(q4s, theta_s)
    qdd3_m, qdd3_s = _stage_qdd(p3m, p3s, q3m, v3m, q3s, v3s, alpha_mid, tau_m, tau_s, par)
    v4m, v4s = _lin3(vm, h, qdd3_m), _lin3(vs, h, qdd3_s)
    qdd4_m, qdd4_s = _stage_qdd(p4m, p4s, q4m, v4m, q4s, v4s, alpha_end, tau_m, tau_s, par)
    # k_i = (v_i, qdd_i) with v_1 = qd
    nqm = _rk4_combine(qm, h6, vm, v2m, v3m, v4m)
    nvm = _rk4_combine(vm, h6, qdd1_m, qdd2_m, qdd3_m, qdd4_m)
    nqs = _rk4_combine(qs, h6, vs, v2s, v3s, v4s)
    nvs = _rk4_combine(vs, h6, qdd1_s, qdd2_s, qdd3_s, qdd4_s)
    return (nqm[0], nqm[1], nqm[2], nvm[0], nvm[1], nvm[2],
            nqs[0], nqs[1], nqs[2], nvs[0], nvs[1], nvs[2])


@njit(cache=True)
def _tuple3(a):
    return a[0], a[1], a[2]


@njit(cache=True)
def _tuple6(a):
    return a[0], a[1], a[2], a[3], a[4], a[5]


@njit(cache=True)
def _tuple12(a):
    return (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11])


@njit(cache=True)
def _tuple_inter(p):
    return (p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], p[12],
            p[13], p[14], p[15], p[16], p[17], p[18], p[19], p[20], p[21], p[22])


@njit(cache=True)
def plant_rhs_into(t, y, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s,
                   inter, work, dy):
    """Time derivative of the plant state ``y = (q_m, qd_m, q_s, qd_s)``, shape (12,).

    ``tau_m``, ``tau_s``: joint torques commanded [N m], held; the operator's and the
    environment's forces are evaluated at ``(t, y)``. ``work`` is unused (kept for callers).
    """
    par = (_tuple3(kin_m), _tuple6(theta_m), _tuple3(xhome_m), _tuple3(kin_s),
           _tuple6(theta_s), _tuple3(xhome_s), _tuple_inter(inter))
    d = _rhs(alpha_0_tuple(t, inter), _tuple12(y), _tuple3(tau_m), _tuple3(tau_s), par)
    for i in range(12):
        dy[i] = d[i]


@njit(cache=True)
def _check_state(y, max_speed, sing_tol):
    """``STATUS_*`` of the plant state ``y`` (array or 12-tuple)."""
    for i in range(12):
        if not math.isfinite(y[i]):
            return STATUS_NONFINITE
    if abs(math.sin(y[1])) < sing_tol:
        return STATUS_SINGULAR_MASTER
    if abs(math.sin(y[7])) < sing_tol:
        return STATUS_SINGULAR_SLAVE
    for i in range(3):
        if abs(y[3 + i]) > max_speed or abs(y[9 + i]) > max_speed:
            return STATUS_SPEED
    return STATUS_OK


@njit(cache=True)
def _check_measured(y, sin_q2_m, sin_q2_s, max_speed, sing_tol):
    """:func:`_check_state` with ``sin q2`` of both arms already computed (bit-identical)."""
    for i in range(12):
        if not math.isfinite(y[i]):
            return STATUS_NONFINITE
    if abs(sin_q2_m) < sing_tol:
        return STATUS_SINGULAR_MASTER
    if abs(sin_q2_s) < sing_tol:
        return STATUS_SINGULAR_SLAVE
    for i in range(3):
        if abs(y[3 + i]) > max_speed or abs(y[9 + i]) > max_speed:
            return STATUS_SPEED
    return STATUS_OK


@njit(cache=True)
def run_loop(n_steps, dt, substeps, log_every, max_speed, sing_tol, y0,
             kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, inter,
             mkind, mp, mstate, skind, sp, sstate, delay_steps, log):
    """Run the closed loop for ``n_steps`` ticks, writing rows into ``log``.

    ``log`` (C-contiguous) has at least ``ceil(n_steps / log_every)`` rows; rows that are not
    reached (the run stopped early) are left untouched. ``mstate`` and ``sstate`` (controller
    states) are updated in place. Returns ``(rows, status, t_fail, y_last)``: rows written, a
    ``STATUS_*`` code, the time of the failure [s] (NaN if none) and the last good plant state.
    """
    par = (_tuple3(kin_m), _tuple6(theta_m), _tuple3(xhome_m), _tuple3(kin_s),
           _tuple6(theta_s), _tuple3(xhome_s), _tuple_inter(inter))
    theta_mt = par[1]
    theta_st = par[4]
    kin_mt, xhome_mt, kin_st, xhome_st, inter_t = par[0], par[2], par[3], par[5], par[6]
    y = _tuple12(y0)
    y_prev = y
    min_ = np.empty(N_MASTER_IN)
    mout = np.empty(N_MASTER_OUT)
    sin_ = np.empty(N_SLAVE_IN)
    sout = np.empty(N_SLAVE_OUT)
    nbuf = delay_steps + 1
    buf_sm = np.empty((nbuf, 6))   # slave -> master: x_s, f_e
    buf_ms = np.empty((nbuf, 9))   # master -> slave: x_m, xd_m, a_m
    flat = log.reshape(log.size)   # one row is N_COLUMNS consecutive values
    ncol = log.shape[1]
    h = dt / substeps
    h2 = 0.5 * h
    h6 = h / 6.0
    rows = 0
    status = STATUS_OK
    t_fail = np.nan
    # alpha_0 at the last time it was evaluated (a stage time repeats: no recomputation)
    t_alpha = np.nan
    alpha = (0.0, 0.0, 0.0)
    slot = 0            # channel slot written at tick k: k % nbuf
    next_log = 0        # next tick to log: a multiple of log_every
    # kinematics of the state at t_k (here k = 0; later computed right after each step,
    # where the divergence check reuses sin q2)
    tr_m, jac_m, xm, xdm = _arm_task(y[0], y[1], y[2], y[3], y[4], y[5], kin_mt, xhome_mt)
    tr_s, jac_s, xs, xds = _arm_task(y[6], y[7], y[8], y[9], y[10], y[11], kin_st, xhome_st)
    for k in range(n_steps):
        t = k * dt
        # 1. measurements
        if t != t_alpha:
            alpha = alpha_0_tuple(t, inter_t)
            t_alpha = t
        fh = operator_force_alpha(alpha, xm[0], xm[1], xm[2], xdm[0], xdm[1], xdm[2], inter_t)
        fe = environment_force_tuple(xs[0], xs[1], xs[2], xds[0], xds[1], xds[2], inter_t)
        # the mass-matrix factors of RK4 stage 1 need only the measured angles: start them
        # now, they execute under the controllers
        L_m = _factor(theta_mt, tr_m)
        L_s = _factor(theta_st, tr_s)
        # 2. slave -> master through the channel; read slot (k - delay_steps) % nbuf
        for i in range(3):
            buf_sm[slot, i] = xs[i]
            buf_sm[slot, 3 + i] = fe[i]
        if k == 0:
            for j in range(nbuf):
                for i in range(6):
                    buf_sm[j, i] = buf_sm[slot, i]
        rd = 0
        if k >= delay_steps:
            rd = slot + 1 if slot + 1 < nbuf else 0
        # 3. master controller
        for i in range(3):
            min_[i] = xm[i]
            min_[3 + i] = xdm[i]
            min_[6 + i] = y[i]
            min_[9 + i] = y[3 + i]
            min_[12 + i] = fh[i]
            min_[15 + i] = buf_sm[rd, i]
            min_[18 + i] = buf_sm[rd, 3 + i]
        logging = log_every > 0 and k == next_log
        base = rows * ncol
        if logging:
            for i in range(6):
                flat[base + COL_THETA + i] = mstate[i]
            for i in range(3):
                flat[base + COL_XR + i] = mstate[6 + i]
        # the paper's controllers directly (see the module doc), every other kind through
        # the dispatch
        if mkind == MASTER_IMPEDANCE:
            master_impedance_step_trig(t, mstate, min_, mp, dt, mout, tr_m)
        else:
            master_step(mkind, t, mstate, min_, mp, dt, mout)
        for i in range(3):
            buf_ms[slot, i] = xm[i]
            buf_ms[slot, 3 + i] = xdm[i]
            buf_ms[slot, 6 + i] = mout[3 + i]
        if k == 0:
            for j in range(nbuf):
                for i in range(9):
                    buf_ms[j, i] = buf_ms[slot, i]
        for i in range(3):
            sin_[i] = xs[i]
            sin_[3 + i] = xds[i]
            sin_[6 + i] = y[6 + i]
            sin_[9 + i] = y[9 + i]
            sin_[12 + i] = fe[i]
            sin_[15 + i] = buf_ms[rd, i]
            sin_[18 + i] = buf_ms[rd, 3 + i]
            sin_[21 + i] = buf_ms[rd, 6 + i]
        if skind == SLAVE_SLIDING_MODE:
            sliding_mode_step_trig(t, sstate, sin_, sp, dt, sout, tr_s)
        else:
            slave_step(skind, t, sstate, sin_, sp, dt, sout)
        slot = slot + 1 if slot + 1 < nbuf else 0
        # joint torques held over the tick
        tau_m = _jT(jac_m, (mout[0], mout[1], mout[2]))
        tau_s = _jT(jac_s, (sout[0], sout[1], sout[2]))
        # 5. log (state at t_k and the commands applied over the tick)
        if logging:
            flat[base + COL_T] = t
            for i in range(3):
                flat[base + COL_QM + i] = y[i]
                flat[base + COL_QDM + i] = y[3 + i]
                flat[base + COL_QS + i] = y[6 + i]
                flat[base + COL_QDS + i] = y[9 + i]
                flat[base + COL_XM + i] = xm[i]
                flat[base + COL_XS + i] = xs[i]
                flat[base + COL_VM + i] = xdm[i]
                flat[base + COL_VS + i] = xds[i]
                flat[base + COL_FH + i] = fh[i]
                flat[base + COL_FE + i] = fe[i]
                flat[base + COL_FM + i] = mout[i]
                flat[base + COL_FS + i] = sout[i]
                flat[base + COL_AM + i] = mout[3 + i]
                flat[base + COL_S + i] = sout[3 + i]
            rows += 1
            next_log += log_every
        # 4. integrate the plant
        y_prev = y
        for sub in range(substeps):
            ts = t + sub * h
            if sub == 0:
                # the state and time of the measurement: reuse its kinematics and forces
                qdd1_m = _master_qdd_f(theta_mt, tr_m, L_m, jac_m, fh, y[3], y[4], y[5], tau_m)
                qdd1_s = _slave_qdd_f(theta_st, tr_s, L_s, jac_s, fe, y[9], y[10], y[11],
                                      tau_s)
            else:
                if ts != t_alpha:
                    alpha = alpha_0_tuple(ts, inter_t)
                    t_alpha = ts
                k1 = _rhs(alpha, y, tau_m, tau_s, par)
                qdd1_m = (k1[3], k1[4], k1[5])
                qdd1_s = (k1[9], k1[10], k1[11])
            tm_ = ts + 0.5 * h
            if tm_ != t_alpha:
                alpha = alpha_0_tuple(tm_, inter_t)
                t_alpha = tm_
            alpha_mid = alpha
            te = ts + h
            if te != t_alpha:
                alpha = alpha_0_tuple(te, inter_t)
                t_alpha = te
            y = _rk4_step(y, qdd1_m, qdd1_s, alpha_mid, alpha, h, h2, h6, tau_m, tau_s, par)
        # kinematics of the new state: the next tick's measurement, and sin q2 for the check
        tr_m, jac_m, xm, xdm = _arm_task(y[0], y[1], y[2], y[3], y[4], y[5], kin_mt, xhome_mt)
        tr_s, jac_s, xs, xds = _arm_task(y[6], y[7], y[8], y[9], y[10], y[11], kin_st,
                                         xhome_st)
        status = _check_measured(y, tr_m[6], tr_s[6], max_speed, sing_tol)
        if status != STATUS_OK:
            t_fail = (k + 1) * dt
            return rows, status, t_fail, np.array(y_prev)
    return rows, status, t_fail, np.array(y)


@njit(cache=True, parallel=True)
def run_batch(order, n_steps, dt, substeps, log_every, max_speed, sing_tol, y0,
              kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, inter,
              mkind, mp, mp_len, mstate, skind, sp, sp_len, sstate, delay_steps,
              log, log_start, rows_out, status_out, t_fail_out, y_last_out):
    """Run many closed loops in one call, over numba's threads (a ``prange`` over runs).

    Run ``r`` has the scalars ``n_steps[r]``, ``dt[r]``, ... and the rows ``y0[r]``,
    ``kin_m[r]``, ... of the 2-D parameter arrays (``mp[r, :mp_len[r]]``: controller
    parameters of varying length); it logs into ``log[log_start[r]:log_start[r + 1]]`` and
    its controller states ``mstate[r]``, ``sstate[r]`` are updated in place. Runs start in the
    order ``order`` (longest first: with a chunk size of 1, see :func:`bilateral.simulate_batch`,
    each thread takes the next run when it is free, which balances the load). Writes
    ``rows_out``, ``status_out``, ``t_fail_out``, ``y_last_out``.
    """
    for j in prange(order.shape[0]):
        r = order[j]
        rows, status, t_fail, y_last = run_loop(
            n_steps[r], dt[r], substeps[r], log_every[r], max_speed[r], sing_tol, y0[r],
            kin_m[r], theta_m[r], xhome_m[r], kin_s[r], theta_s[r], xhome_s[r], inter[r],
            mkind[r], mp[r, :mp_len[r]], mstate[r], skind[r], sp[r, :sp_len[r]], sstate[r],
            delay_steps[r], log[log_start[r]:log_start[r + 1]])
        rows_out[r] = rows
        status_out[r] = status
        t_fail_out[r] = t_fail
        for i in range(12):
            y_last_out[r, i] = y_last[i]


# ------------------------------------------------- the loop specialised to the paper's pair


@njit(cache=True)
def _not_the_papers_master(kind, t, state, inputs, p, dt, out):
    raise ValueError("run_loop_paper runs only the paper's controller pair; use run_loop")


@njit(cache=True)
def _not_the_papers_slave(kind, t, state, inputs, p, dt, out):
    raise ValueError("run_loop_paper runs only the paper's controller pair; use run_loop")


def _respecialise(func, name, **rebind):
    """A copy of the Python function ``func`` named ``name``, whose global names in ``rebind``
    refer to other objects (numba resolves globals when it compiles, so the copy compiles
    without ever touching what they referred to). Caches under its own name, in this file."""
    func = getattr(func, "py_func", func)
    scope = dict(func.__globals__)
    scope.update(rebind)
    out = types.FunctionType(func.__code__, scope, name, func.__defaults__, func.__closure__)
    out.__qualname__ = name
    out.__module__ = func.__module__
    out.__doc__ = func.__doc__
    return out


# The paper's pair never reaches the dispatch, so a loop whose dispatch is a stub is the same
# loop, bit for bit (tests/perf), and compiles without compiling every other controller the
# dispatch knows (most of a cold start: tens of seconds as baselines are added).
run_loop_paper = njit(cache=True)(_respecialise(
    run_loop, "run_loop_paper", master_step=_not_the_papers_master,
    slave_step=_not_the_papers_slave))
run_batch_paper = njit(cache=True, parallel=True)(_respecialise(
    run_batch, "run_batch_paper", run_loop=run_loop_paper))


def is_paper_pair(master_kind: int, slave_kind: int) -> bool:
    """True for the paper's controller pair, which :data:`run_loop_paper` runs."""
    return int(master_kind) == MASTER_IMPEDANCE and int(slave_kind) == SLAVE_SLIDING_MODE


def loop_for(master_kind: int, slave_kind: int):
    """:data:`run_loop_paper` for the paper's pair, :func:`run_loop` for any other."""
    return run_loop_paper if is_paper_pair(master_kind, slave_kind) else run_loop
