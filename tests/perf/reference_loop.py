"""The closed loop as it was before the optimisation of issue 6, kept as a test oracle.

Copied from ``bilateral/loop.py``, ``controllers/master_impedance.py``,
``controllers/slave_sliding_mode.py`` and ``interaction/models.py`` at commit 666c5f8 (the
straightforward array-based version: every tick allocates scratch arrays, every RK4 stage
evaluates everything anew), renamed ``ref_*``, with the dispatch replaced by direct calls to
the paper's controller pair. It uses the library's array kernels (``*_into``), which the
optimisation left unchanged. The optimised loop must reproduce it bit for bit. Its parameter
arrays are laid out as then, the modes packed as floats (:mod:`.legacy_params`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from bilateral.controllers.layout import N_MASTER_IN, N_MASTER_OUT, N_SLAVE_IN, N_SLAVE_OUT
from .legacy_params import (  # today's layouts: the modes packed as floats
    _BD, _GI, _KD, _KDD, _KIN, _LAM, _LR, _MDI, _MODE, _PROJ, _TMAX, _TMIN)
from .legacy_params import _S_BD, _S_KD, _S_KIN, _S_MDI
from .legacy_params import _KG, _PHI, _SW, _THETA
from bilateral.interaction.models import (
    IDX_ALPHA_M, IDX_ALPHA_S, IDX_AMPLITUDE, IDX_BIAS, IDX_FREQUENCY, IDX_LAMBDA, IDX_PHASE)
from bilateral.loop import (
    STATUS_NONFINITE, STATUS_OK, STATUS_SINGULAR_MASTER, STATUS_SINGULAR_SLAVE, STATUS_SPEED)
from bilateral.robots.planar3r_kernels import (
    N_THETA, forward_dynamics_into, forward_kinematics_into, jacobian_into, matTvec3_into,
    matvec3_into)
from bilateral.robots.task_space_kernels import task_regressor_into
from bilateral.trace_layout import (
    COL_AM, COL_FE, COL_FH, COL_FM, COL_FS, COL_QDM, COL_QDS, COL_QM, COL_QS, COL_S,
    COL_T, COL_THETA, COL_VM, COL_VS, COL_XM, COL_XR, COL_XS)


@njit(cache=True)
def ref_alpha_0_into(t, p, out):
    """Operator's active force ``alpha_0(t)`` [N, N, N m]."""
    for i in range(3):
        out[i] = p[IDX_AMPLITUDE + i] * math.sin(p[IDX_FREQUENCY + i] * t + p[IDX_PHASE + i]) \
            + p[IDX_BIAS + i]


@njit(cache=True)
def ref_r_into(x, xd, p, out):
    for i in range(3):
        out[i] = xd[i] + p[IDX_LAMBDA + 3 * i] * x[0] + p[IDX_LAMBDA + 3 * i + 1] * x[1] \
            + p[IDX_LAMBDA + 3 * i + 2] * x[2]


@njit(cache=True)
def ref_operator_force_into(t, x, xd, p, out):
    """``f_h = alpha_0(t) - alpha_m (xd + lambda x)`` [N, N, N m], written into ``out``."""
    r0 = np.empty(3)
    ref_r_into(x, xd, p, r0)
    ref_alpha_0_into(t, p, out)
    for i in range(3):
        out[i] -= p[IDX_ALPHA_M] * r0[i]


@njit(cache=True)
def ref_environment_force_into(x, xd, p, out):
    """``f_e = alpha_s (xd + lambda x)`` [N, N, N m], written into ``out``."""
    ref_r_into(x, xd, p, out)
    for i in range(3):
        out[i] *= p[IDX_ALPHA_S]


@njit(cache=True)
def ref_mmv(p, off, x, i):
    return p[off + 3 * i] * x[0] + p[off + 3 * i + 1] * x[1] + p[off + 3 * i + 2] * x[2]


@njit(cache=True)
def ref_impedance_acceleration_into(p, xd, x_rel, force, out):
    """``out = M_d^-1 (force - B_d xd - K_d x_rel)`` with the packed master parameters."""
    tmp = np.empty(3)
    for i in range(3):
        tmp[i] = force[i] - ref_mmv(p, _BD, xd, i) - ref_mmv(p, _KD, x_rel, i)
    for i in range(3):
        out[i] = ref_mmv(p, _MDI, tmp, i)


@njit(cache=True)
def ref_master_impedance_step(t, state, inputs, p, dt, out):
    """One control tick of the master: writes ``f_m``, ``a_m`` into ``out``, updates ``state``.

    ``state``: ``[0:6] theta_hat``, ``[6:9] x_r`` [m], ``[9:12] xd_r`` [m/s].
    """
    x = inputs[0:3]
    xd = inputs[3:6]
    q = inputs[6:9]
    qd = inputs[9:12]
    fh = inputs[12:15]
    xs = inputs[15:18]
    fe = inputs[18:21]
    kin = p[_KIN:_KIN + 3]
    mode = int(p[_MODE])
    J = np.empty((3, 3))
    Ji = np.empty((3, 3))
    Jd = np.empty((3, 3))
    qd_r = np.empty(3)
    qdd_r = np.empty(3)
    tmp = np.empty(3)
    yq = np.empty((3, N_THETA))
    Y = np.empty((3, N_THETA))
    force = np.empty(3)
    rel = np.empty(3)
    a = np.empty(3)
    drive = np.empty(3)  # the signal that drives adaptation
    for i in range(3):
        force[i] = fh[i] - fe[i]
    if mode == 2:
        xr = state[6:9]
        xdr = state[9:12]
        for i in range(3):
            rel[i] = xr[i] - xs[i]
        xddr = np.empty(3)
        ref_impedance_acceleration_into(p, xdr, rel, force, xddr)
        v = np.empty(3)
        e = np.empty(3)
        ed = np.empty(3)
        for i in range(3):
            e[i] = x[i] - xr[i]
            ed[i] = xd[i] - xdr[i]
        for i in range(3):
            v[i] = xdr[i] - ref_mmv(p, _LR, e, i)
            a[i] = xddr[i] - ref_mmv(p, _LR, ed, i)
        task_regressor_into(q, qd, v, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp, yq, Y)
        for i in range(3):
            drive[i] = xd[i] - v[i]
        for i in range(3):
            acc = 0.0
            for k in range(N_THETA):
                acc += Y[i, k] * state[k]
            out[i] = acc - ref_mmv(p, _KDD, drive, i) - fh[i]
            out[3 + i] = a[i]
        # reference model: semi-implicit Euler
        for i in range(3):
            state[9 + i] = xdr[i] + dt * xddr[i]
        for i in range(3):
            state[6 + i] = xr[i] + dt * state[9 + i]
    else:
        for i in range(3):
            rel[i] = x[i] - xs[i]
        ref_impedance_acceleration_into(p, xd, rel, force, a)
        task_regressor_into(q, qd, xd, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp, yq, Y)
        for i in range(3):
            acc = 0.0
            for k in range(N_THETA):
                acc += Y[i, k] * state[k]
            out[i] = acc - fh[i]
            out[3 + i] = a[i]
        for i in range(3):
            drive[i] = xd[i] + ref_mmv(p, _LAM, x, i)
        for i in range(3):
            state[6 + i] = x[i]
            state[9 + i] = xd[i]
    if mode == 0:
        return
    # theta_hat += -dt Gamma^-1 Y^T drive
    g = np.empty(N_THETA)
    for k in range(N_THETA):
        g[k] = Y[0, k] * drive[0] + Y[1, k] * drive[1] + Y[2, k] * drive[2]
    for k in range(N_THETA):
        acc = 0.0
        for j in range(N_THETA):
            acc += p[_GI + N_THETA * k + j] * g[j]
        state[k] -= dt * acc
    if p[_PROJ] != 0.0:
        for k in range(N_THETA):
            lo = p[_TMIN + k]
            hi = p[_TMAX + k]
            if state[k] < lo:
                state[k] = lo
            elif state[k] > hi:
                state[k] = hi


@njit(cache=True)
def ref_smv(p, off, x, i):
    return p[off + 3 * i] * x[0] + p[off + 3 * i + 1] * x[1] + p[off + 3 * i + 2] * x[2]


@njit(cache=True)
def ref_switch_function(s, switching, phi):
    """``sign(s)`` (switching 0) or ``sat(s / phi)`` (switching 1)."""
    if switching == 0:
        if s > 0.0:
            return 1.0
        if s < 0.0:
            return -1.0
        return 0.0
    z = s / phi
    if z > 1.0:
        return 1.0
    if z < -1.0:
        return -1.0
    return z


@njit(cache=True)
def ref_sliding_mode_step(t, state, inputs, p, dt, out):
    """One control tick of the slave: writes ``f_s``, ``S`` into ``out``, updates ``state``.

    ``state``: ``[0:3]`` the integral of eq. (7) [m/s].
    """
    xs = inputs[0:3]
    xds = inputs[3:6]
    q = inputs[6:9]
    qd = inputs[9:12]
    fe = inputs[12:15]
    xm = inputs[15:18]
    xdm = inputs[18:21]
    am = inputs[21:24]
    e = np.empty(3)
    ed = np.empty(3)
    tmp = np.empty(3)
    w = np.empty(3)
    u = np.empty(3)
    for i in range(3):
        e[i] = xs[i] - xm[i]
        ed[i] = xds[i] - xdm[i]
    for i in range(3):
        tmp[i] = ref_smv(p, _S_BD, ed, i) + ref_smv(p, _S_KD, e, i) + fe[i]
    for i in range(3):
        w[i] = ref_smv(p, _S_MDI, tmp, i)
    sw_mode = int(p[_SW])
    phi = p[_PHI]
    for i in range(3):
        s = ed[i] + state[i]
        out[3 + i] = s
        u[i] = am[i] - w[i] - p[_KG + i] * ref_switch_function(s, sw_mode, phi)
    J = np.empty((3, 3))
    Ji = np.empty((3, 3))
    Jd = np.empty((3, 3))
    qd_r = np.empty(3)
    qdd_r = np.empty(3)
    yq = np.empty((3, N_THETA))
    Y = np.empty((3, N_THETA))
    task_regressor_into(q, qd, xds, u, p[_S_KIN:_S_KIN + 3], J, Ji, Jd, qd_r, qdd_r, tmp, yq, Y)
    for i in range(3):
        acc = 0.0
        for k in range(N_THETA):
            acc += Y[i, k] * p[_THETA + k]
        out[i] = acc + fe[i]
    for i in range(3):
        state[i] += dt * w[i]


@njit(cache=True)
def ref_task_state_into(q, qd, kin, xhome, J, x, xd):
    forward_kinematics_into(q, kin, x)
    for i in range(3):
        x[i] -= xhome[i]
    jacobian_into(q, kin, J)
    matvec3_into(J, qd, xd)


@njit(cache=True)
def ref_arm_accel_into(t, q, qd, tau_cmd, kin, theta, xhome, inter, is_master,
                    J, m, c, dm, x, xd, f, tau, tmp, qdd):
    ref_task_state_into(q, qd, kin, xhome, J, x, xd)
    if is_master:
        ref_operator_force_into(t, x, xd, inter, f)
        matTvec3_into(J, f, tau)
        for i in range(3):
            tau[i] = tau_cmd[i] + tau[i]
    else:
        ref_environment_force_into(x, xd, inter, f)
        matTvec3_into(J, f, tau)
        for i in range(3):
            tau[i] = tau_cmd[i] - tau[i]
    forward_dynamics_into(q, qd, tau, theta, m, c, dm, tmp, qdd)


@njit(cache=True)
def ref_plant_rhs_into(t, y, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s,
                   inter, work, dy):
    """Time derivative of the plant state ``y = (q_m, qd_m, q_s, qd_s)``, shape (12,)."""
    J, m, c, dm, x, xd, f, tau, tmp, qdd = work
    ref_arm_accel_into(t, y[0:3], y[3:6], tau_m, kin_m, theta_m, xhome_m, inter, True,
                    J, m, c, dm, x, xd, f, tau, tmp, qdd)
    for i in range(3):
        dy[i] = y[3 + i]
        dy[3 + i] = qdd[i]
    ref_arm_accel_into(t, y[6:9], y[9:12], tau_s, kin_s, theta_s, xhome_s, inter, False,
                    J, m, c, dm, x, xd, f, tau, tmp, qdd)
    for i in range(3):
        dy[6 + i] = y[9 + i]
        dy[9 + i] = qdd[i]


@njit(cache=True)
def ref_check_state(y, max_speed, sing_tol):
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
def ref_run_loop(n_steps, dt, substeps, log_every, max_speed, sing_tol, y0,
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
        ref_task_state_into(y[0:3], y[3:6], kin_m, xhome_m, J, xm, xdm)
        jm_t = J.copy()
        ref_operator_force_into(t, xm, xdm, inter, fh)
        ref_task_state_into(y[6:9], y[9:12], kin_s, xhome_s, J, xs, xds)
        ref_environment_force_into(xs, xds, inter, fe)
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
        ref_master_impedance_step(t, mstate, min_, mp, dt, mout)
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
        ref_sliding_mode_step(t, sstate, sin_, sp, dt, sout)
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
            ref_plant_rhs_into(ts, y, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s, theta_s,
                           xhome_s, inter, work, k1)
            for i in range(12):
                ys[i] = y[i] + 0.5 * h * k1[i]
            ref_plant_rhs_into(ts + 0.5 * h, ys, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s,
                           theta_s, xhome_s, inter, work, k2)
            for i in range(12):
                ys[i] = y[i] + 0.5 * h * k2[i]
            ref_plant_rhs_into(ts + 0.5 * h, ys, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s,
                           theta_s, xhome_s, inter, work, k3)
            for i in range(12):
                ys[i] = y[i] + h * k3[i]
            ref_plant_rhs_into(ts + h, ys, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s,
                           theta_s, xhome_s, inter, work, k4)
            for i in range(12):
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        status = ref_check_state(y, max_speed, sing_tol)
        if status != STATUS_OK:
            t_fail = (k + 1) * dt
            return rows, status, t_fail, y_prev
    return rows, status, t_fail, y
