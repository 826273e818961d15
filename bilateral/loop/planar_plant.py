"""Plant kernels of the closed loop for two planar 3R arms: measurement, joint accelerations
under the held commands and the interaction forces, and one RK4 step of both arms.

Nothing here allocates: every quantity is a float or a tuple of floats (see
:mod:`bilateral.loop`), so LLVM keeps them in registers.
"""

from __future__ import annotations

from numba import njit

from ..robots.planar3r_kernels import (
    arm_trig,
    forward_dynamics_factored,
    forward_dynamics_trig,
    mass_factor_trig,
    pose_jacobian_trig,
)


# Stubs the assembly replaces (bilateral.loop.assembly): they raise when called, and are
# typed like the kernels they stand for, so that the templates compile.
@njit(cache=True)
def operator_force(drive, x, xd, params):
    if params.shape[0] >= 0:
        raise ValueError("the plant kernels are templates: compile them for an operator "
                         "(bilateral.loop.assembly)")
    return (0.0, 0.0, 0.0)


@njit(cache=True)
def environment_force(t, x, xd, params):
    if params.shape[0] >= 0:
        raise ValueError("the plant kernels are templates: compile them for an environment "
                         "(bilateral.loop.assembly)")
    return (0.0, 0.0, 0.0)


@njit(cache=True)
def arm_task(q0, q1, q2, w0, w1, w2, kin, xhome):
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
def joint_torque(jac, f):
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
    tf = joint_torque(jac, fh)
    return _qdd(theta, tr, w0, w1, w2, (tau_cmd[0] + tf[0], tau_cmd[1] + tf[1],
                                        tau_cmd[2] + tf[2]))


@njit(cache=True)
def _slave_qdd(theta, tr, jac, fe, w0, w1, w2, tau_cmd):
    """Slave: joint torque ``tau_cmd - J^T f_e``."""
    tf = joint_torque(jac, fe)
    return _qdd(theta, tr, w0, w1, w2, (tau_cmd[0] - tf[0], tau_cmd[1] - tf[1],
                                        tau_cmd[2] - tf[2]))


@njit(cache=True)
def mass_factor(theta, tr):
    """Cholesky factor of the arm's mass matrix (``tr`` from :func:`arm_trig`)."""
    return mass_factor_trig(theta, tr[7], tr[9], tr[11])


@njit(cache=True)
def master_qdd_factored(theta, tr, L, jac, fh, w0, w1, w2, tau_cmd):
    """:func:`_master_qdd` with the mass matrix's factor ``L`` given."""
    tf = joint_torque(jac, fh)
    return forward_dynamics_factored(theta, L, tr[6], tr[8], tr[10], w0, w1, w2,
                                     tau_cmd[0] + tf[0], tau_cmd[1] + tf[1], tau_cmd[2] + tf[2])


@njit(cache=True)
def slave_qdd_factored(theta, tr, L, jac, fe, w0, w1, w2, tau_cmd):
    """:func:`_slave_qdd` with the mass matrix's factor ``L`` given."""
    tf = joint_torque(jac, fe)
    return forward_dynamics_factored(theta, L, tr[6], tr[8], tr[10], w0, w1, w2,
                                     tau_cmd[0] - tf[0], tau_cmd[1] - tf[1], tau_cmd[2] - tf[2])


@njit(cache=True)
def _dydt(y, qdd_m, qdd_s):
    return (y[3], y[4], y[5], qdd_m[0], qdd_m[1], qdd_m[2],
            y[9], y[10], y[11], qdd_s[0], qdd_s[1], qdd_s[2])


@njit(cache=True)
def plant_rhs(t, alpha, y, tau_m, tau_s, par):
    """Plant derivative of the 12-tuple ``y`` at time ``t`` with the operator's drive
    ``alpha`` at ``t`` given.

    ``par = (kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, op, env)``: the arms as tuples,
    the operator's and the environment's parameter arrays.
    """
    kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, op, env = par
    tr, jac, x, xd = arm_task(y[0], y[1], y[2], y[3], y[4], y[5], kin_m, xhome_m)
    fh = operator_force(alpha, x, xd, op)
    qdd_m = _master_qdd(theta_m, tr, jac, fh, y[3], y[4], y[5], tau_m)
    tr, jac, x, xd = arm_task(y[6], y[7], y[8], y[9], y[10], y[11], kin_s, xhome_s)
    fe = environment_force(t, x, xd, env)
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
    return tr, mass_factor(theta, tr)


@njit(cache=True, inline="always")
def _stage_qdd(prep_m, prep_s, qm, vm, qs, vs, t, alpha, tau_m, tau_s, par):
    """Joint accelerations of both arms at an RK4 stage prepared by :func:`_stage_prep`.

    Inlined (numba IR level) with :func:`rk4_step` into the loop: passing the parameter tuples
    through calls costs more than the work (about 8 % of a tick).
    """
    kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s, op, env = par
    tr_m, L_m = prep_m
    tr_s, L_s = prep_s
    px, py, j00, j01, j02, j10, j11, j12 = pose_jacobian_trig(kin_m, tr_m[0], tr_m[1], tr_m[2],
                                                              tr_m[3], tr_m[4], tr_m[5])
    fh = operator_force(alpha, (px - xhome_m[0], py - xhome_m[1],
                                qm[0] + qm[1] + qm[2] - xhome_m[2]),
                        (j00 * vm[0] + j01 * vm[1] + j02 * vm[2],
                         j10 * vm[0] + j11 * vm[1] + j12 * vm[2], vm[0] + vm[1] + vm[2]), op)
    qdd_m = master_qdd_factored(theta_m, tr_m, L_m, (j00, j01, j02, j10, j11, j12), fh,
                          vm[0], vm[1], vm[2], tau_m)
    px, py, j00, j01, j02, j10, j11, j12 = pose_jacobian_trig(kin_s, tr_s[0], tr_s[1], tr_s[2],
                                                              tr_s[3], tr_s[4], tr_s[5])
    fe = environment_force(t, (px - xhome_s[0], py - xhome_s[1],
                               qs[0] + qs[1] + qs[2] - xhome_s[2]),
                           (j00 * vs[0] + j01 * vs[1] + j02 * vs[2],
                            j10 * vs[0] + j11 * vs[1] + j12 * vs[2], vs[0] + vs[1] + vs[2]), env)
    qdd_s = slave_qdd_factored(theta_s, tr_s, L_s, (j00, j01, j02, j10, j11, j12), fe,
                         vs[0], vs[1], vs[2], tau_s)
    return qdd_m, qdd_s


@njit(cache=True, inline="always")
def rk4_step(y, qdd1_m, qdd1_s, t_mid, alpha_mid, t_end, alpha_end, h, h2, h6, tau_m, tau_s,
             par):
    """Stages 2-4 of one RK4 step of the 12-tuple ``y`` and the update; stage 1's joint
    accelerations ``qdd1_*`` are given, and the stage times with the operator's drive at them.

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
    qdd2_m, qdd2_s = _stage_qdd(p2m, p2s, q2m, v2m, q2s, v2s, t_mid, alpha_mid, tau_m, tau_s, par)
    v3m, v3s = _lin3(vm, h2, qdd2_m), _lin3(vs, h2, qdd2_s)
    # stage 4: angles q + h v3
    q4m, q4s = _lin3(qm, h, v3m), _lin3(qs, h, v3s)
    p4m, p4s = _stage_prep(q4m, theta_m), _stage_prep(q4s, theta_s)
    qdd3_m, qdd3_s = _stage_qdd(p3m, p3s, q3m, v3m, q3s, v3s, t_mid, alpha_mid, tau_m, tau_s, par)
    v4m, v4s = _lin3(vm, h, qdd3_m), _lin3(vs, h, qdd3_s)
    qdd4_m, qdd4_s = _stage_qdd(p4m, p4s, q4m, v4m, q4s, v4s, t_end, alpha_end, tau_m, tau_s, par)
    # k_i = (v_i, qdd_i) with v_1 = qd
    nqm = _rk4_combine(qm, h6, vm, v2m, v3m, v4m)
    nvm = _rk4_combine(vm, h6, qdd1_m, qdd2_m, qdd3_m, qdd4_m)
    nqs = _rk4_combine(qs, h6, vs, v2s, v3s, v4s)
    nvs = _rk4_combine(vs, h6, qdd1_s, qdd2_s, qdd3_s, qdd4_s)
    return (nqm[0], nqm[1], nqm[2], nvm[0], nvm[1], nvm[2],
            nqs[0], nqs[1], nqs[2], nvs[0], nvs[1], nvs[2])


@njit(cache=True)
def tuple3(a):
    return a[0], a[1], a[2]


@njit(cache=True)
def tuple6(a):
    return a[0], a[1], a[2], a[3], a[4], a[5]


@njit(cache=True)
def tuple12(a):
    return (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11])


@njit(cache=True)
def operator_drive(t, params):
    if params.shape[0] >= 0:
        raise ValueError("the plant kernels are templates: compile them for an operator "
                         "(bilateral.loop.assembly)")
    return (0.0, 0.0, 0.0)


@njit(cache=True)
def plant_rhs_into(t, y, tau_m, tau_s, kin_m, theta_m, xhome_m, kin_s, theta_s, xhome_s,
                   op, env, dy):
    """Time derivative of the plant state ``y = (q_m, qd_m, q_s, qd_s)``, shape (12,), into
    ``dy``.

    ``tau_m``, ``tau_s``: joint torques commanded [N m], held; the operator's (parameters
    ``op``) and the environment's (``env``) forces are evaluated at ``(t, y)``. A template:
    :func:`bilateral.loop.assembly.compiled_plant_rhs` compiles it for an operator and an
    environment.
    """
    par = (tuple3(kin_m), tuple6(theta_m), tuple3(xhome_m), tuple3(kin_s),
           tuple6(theta_s), tuple3(xhome_s), op, env)
    d = plant_rhs(t, operator_drive(t, op), tuple12(y), tuple3(tau_m), tuple3(tau_s), par)
    for i in range(12):
        dy[i] = d[i]
