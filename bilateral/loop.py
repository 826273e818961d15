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
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .controllers.dispatch import master_step, slave_step
from .controllers.layout import N_MASTER_IN, N_MASTER_OUT, N_SLAVE_IN, N_SLAVE_OUT
from .interaction.models import environment_force_into, operator_force_into
from .robots.planar3r_kernels import (
    forward_dynamics_into,
    forward_kinematics_into,
    jacobian_into,
    matTvec3_into,
    matvec3_into,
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
def _task_state_into(q, qd, kin, xhome, J, x, xd):
    forward_kinematics_into(q, kin, x)
    for i in range(3):
        x[i] -= xhome[i]
    jacobian_into(q, kin, J)
    matvec3_into(J, qd, xd)


@njit(cache=True)
def _arm_accel_into(t, q, qd, tau_cmd, kin, theta, xhome, inter, is_master,
                    J, m, c, dm, x, xd, f, tau, tmp, qdd):
    _task_state_into(q, qd, kin, xhome, J, x, xd)
    if is_master:
        operator_force_into(t, x, xd, inter, f)
        matTvec3_into(J, f, tau)
        for i in range(3):
            tau[i] = tau_cmd[i] + tau[i]
    else:
        environment_force_into(x, xd, inter, f)
        matTvec3_into(J, f, tau)
        for i in range(3):
            tau[i] = tau_cmd[i] - tau[i]
    forward_dynamics_into(q, qd, tau, theta, m, c, dm, tmp, qdd)


@njit(cache=True)
def plant_rhs_into(t, y, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s,
                   inter, work, dy):
    """Time derivative of the plant state ``y = (q_m, qd_m, q_s, qd_s)``, shape (12,)."""
    J, m, c, dm, x, xd, f, tau, tmp, qdd = work
    _arm_accel_into(t, y[0:3], y[3:6], tau_m, kin_m, theta_m, xhome_m, inter, True,
                    J, m, c, dm, x, xd, f, tau, tmp, qdd)
    for i in range(3):
        dy[i] = y[3 + i]
        dy[3 + i] = qdd[i]
    _arm_accel_into(t, y[6:9], y[9:12], tau_s, kin_s, theta_s, xhome_s, inter, False,
                    J, m, c, dm, x, xd, f, tau, tmp, qdd)
    for i in range(3):
        dy[6 + i] = y[9 + i]
        dy[9 + i] = qdd[i]


@njit(cache=True)
def _check_state(y, max_speed, sing_tol):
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
def run_loop(n_steps, dt, substeps, log_every, max_speed, sing_tol, y0,
             kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, inter,
             mkind, mp, mstate, skind, sp, sstate, delay_steps, log):
    """Run the closed loop for ``n_steps`` ticks, writing rows into ``log``.

    ``mstate`` and ``sstate`` (controller states) are updated in place. Returns
    ``(rows, status, t_fail, y_last)``: rows written, a ``STATUS_*`` code, the time of the
    failure [s] (NaN if none) and the last good plant state.
    """
    y = y0.copy()
    y_prev = y0.copy()
    work = (np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3, 3)),
            np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3))
    J, _, _, _, _, _, _, _, _, _ = work
    k1 = np.empty(12)
    k2 = np.empty(12)
    k3 = np.empty(12)
    k4 = np.empty(12)
    ys = np.empty(12)
    xm = np.empty(3)
    xdm = np.empty(3)
    xs = np.empty(3)
    xds = np.empty(3)
    fh = np.empty(3)
    fe = np.empty(3)
    tau_m = np.empty(3)
    tau_s = np.empty(3)
    min_ = np.empty(N_MASTER_IN)
    mout = np.empty(N_MASTER_OUT)
    sin_ = np.empty(N_SLAVE_IN)
    sout = np.empty(N_SLAVE_OUT)
    nbuf = delay_steps + 1
    buf_sm = np.empty((nbuf, 6))   # slave -> master: x_s, f_e
    buf_ms = np.empty((nbuf, 9))   # master -> slave: x_m, xd_m, a_m
    h = dt / substeps
    rows = 0
    status = STATUS_OK
    t_fail = np.nan
    for k in range(n_steps):
        t = k * dt
        # 1. measurements
        _task_state_into(y[0:3], y[3:6], kin_m, xhome_m, J, xm, xdm)
        jm_t = J.copy()
        operator_force_into(t, xm, xdm, inter, fh)
        _task_state_into(y[6:9], y[9:12], kin_s, xhome_s, J, xs, xds)
        environment_force_into(xs, xds, inter, fe)
        # 2. slave -> master through the channel
        slot = k % nbuf
        for i in range(3):
            buf_sm[slot, i] = xs[i]
            buf_sm[slot, 3 + i] = fe[i]
        if k == 0:
            for j in range(nbuf):
                buf_sm[j] = buf_sm[slot]
        rd = (k - delay_steps) % nbuf if k >= delay_steps else 0
        # 3. master controller
        for i in range(3):
            min_[i] = xm[i]
            min_[3 + i] = xdm[i]
            min_[6 + i] = y[i]
            min_[9 + i] = y[3 + i]
            min_[12 + i] = fh[i]
            min_[15 + i] = buf_sm[rd, i]
            min_[18 + i] = buf_sm[rd, 3 + i]
        if log_every > 0 and k % log_every == 0:
            row = log[rows]
            for i in range(6):
                row[COL_THETA + i] = mstate[i]
            for i in range(3):
                row[COL_XR + i] = mstate[6 + i]
        master_step(mkind, t, mstate, min_, mp, dt, mout)
        for i in range(3):
            buf_ms[slot, i] = xm[i]
            buf_ms[slot, 3 + i] = xdm[i]
            buf_ms[slot, 6 + i] = mout[3 + i]
        if k == 0:
            for j in range(nbuf):
                buf_ms[j] = buf_ms[slot]
        for i in range(3):
            sin_[i] = xs[i]
            sin_[3 + i] = xds[i]
            sin_[6 + i] = y[6 + i]
            sin_[9 + i] = y[9 + i]
            sin_[12 + i] = fe[i]
            sin_[15 + i] = buf_ms[rd, i]
            sin_[18 + i] = buf_ms[rd, 3 + i]
            sin_[21 + i] = buf_ms[rd, 6 + i]
        slave_step(skind, t, sstate, sin_, sp, dt, sout)
        # joint torques held over the tick
        matTvec3_into(jm_t, mout[0:3], tau_m)
        matTvec3_into(J, sout[0:3], tau_s)
        # 5. log (state at t_k and the commands applied over the tick)
        if log_every > 0 and k % log_every == 0:
            row = log[rows]
            row[COL_T] = t
            for i in range(3):
                row[COL_QM + i] = y[i]
                row[COL_QDM + i] = y[3 + i]
                row[COL_QS + i] = y[6 + i]
                row[COL_QDS + i] = y[9 + i]
                row[COL_XM + i] = xm[i]
                row[COL_XS + i] = xs[i]
                row[COL_VM + i] = xdm[i]
                row[COL_VS + i] = xds[i]
                row[COL_FH + i] = fh[i]
                row[COL_FE + i] = fe[i]
                row[COL_FM + i] = mout[i]
                row[COL_FS + i] = sout[i]
                row[COL_AM + i] = mout[3 + i]
                row[COL_S + i] = sout[3 + i]
            rows += 1
        # 4. integrate the plant
        for i in range(12):
            y_prev[i] = y[i]
        for sub in range(substeps):
            ts = t + sub * h
            plant_rhs_into(ts, y, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s, theta_s,
                           xhome_s, inter, work, k1)
            for i in range(12):
                ys[i] = y[i] + 0.5 * h * k1[i]
            plant_rhs_into(ts + 0.5 * h, ys, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s,
                           theta_s, xhome_s, inter, work, k2)
            for i in range(12):
                ys[i] = y[i] + 0.5 * h * k2[i]
            plant_rhs_into(ts + 0.5 * h, ys, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s,
                           theta_s, xhome_s, inter, work, k3)
            for i in range(12):
                ys[i] = y[i] + h * k3[i]
            plant_rhs_into(ts + h, ys, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s,
                           theta_s, xhome_s, inter, work, k4)
            for i in range(12):
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        status = _check_state(y, max_speed, sing_tol)
        if status != STATUS_OK:
            t_fail = (k + 1) * dt
            return rows, status, t_fail, y_prev
    return rows, status, t_fail, y
