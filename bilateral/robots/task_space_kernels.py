"""Compiled maps between the joint space and the task space of the planar 3R arm.

Task coordinates are ``(p_x, p_y, phi)``; the simulator subtracts the home pose. With the
Jacobian ``J`` and its inverse ``Ji``::

    M_x = Ji^T M_q Ji
    C_x = Ji^T (C_q - M_q Ji Jdot) Ji
    Mhat_x a + Chat_x v = Ji^T (M_q qdd_r + C_q(q, qd) qd_r),  qd_r = Ji v,
                                                              qdd_r = Ji (a - Jdot qd_r)

so the task-space regressor is ``Y_x = Ji^T Y_q(q, qd, qd_r, qdd_r)``. ``det J = l1 l2 sin q2``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .planar3r_kernels import (
    N_THETA,
    arm_trig,
    coriolis_matrix_into,
    inv3,
    inv3_into,
    jacobian_dot_trig,
    jacobian_dot_into,
    jacobian_into,
    mass_matrix_into,
    matTvec3_into,
    matvec3_into,
    pose_jacobian_trig,
    regressor_into,
    regressor_trig,
)


@njit(cache=True)
def task_reference_joint_into(q, qd, v, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp):
    """Joint reference velocity and acceleration for task reference ``v`` [m/s], ``a`` [m/s^2].

    Writes ``J``, ``Ji = J^-1``, ``Jd = dJ/dt``, ``qd_r = Ji v`` and
    ``qdd_r = Ji (a - Jd qd_r)``. Returns ``det J``.
    """
    jacobian_into(q, kin, J)
    det = inv3_into(J, Ji)
    jacobian_dot_into(q, qd, kin, Jd)
    matvec3_into(Ji, v, qd_r)
    matvec3_into(Jd, qd_r, tmp)
    for i in range(3):
        tmp[i] = a[i] - tmp[i]
    matvec3_into(Ji, tmp, qdd_r)
    return det


@njit(cache=True)
def task_regressor_into(q, qd, v, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp, yq, out):
    """Task-space regressor ``Y_x`` with ``Y_x theta = M_x a + C_x v``, shape (3, 6)."""
    task_reference_joint_into(q, qd, v, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp)
    regressor_into(q, qd, qd_r, qdd_r, yq)
    for i in range(3):
        for k in range(N_THETA):
            out[i, k] = Ji[0, i] * yq[0, k] + Ji[1, i] * yq[1, k] + Ji[2, i] * yq[2, k]


@njit(cache=True)
def task_mass_matrix(q, theta, kin):
    """Task-space mass matrix ``M_x = J^-T M_q J^-1``, shape (3, 3)."""
    J = np.empty((3, 3))
    Ji = np.empty((3, 3))
    m = np.empty((3, 3))
    jacobian_into(q, kin, J)
    inv3_into(J, Ji)
    mass_matrix_into(q, theta, m)
    return Ji.T @ m @ Ji


@njit(cache=True)
def task_coriolis_matrix(q, qd, theta, kin):
    """Task-space Coriolis matrix ``C_x = J^-T (C_q - M_q J^-1 Jdot) J^-1``, shape (3, 3)."""
    J = np.empty((3, 3))
    Ji = np.empty((3, 3))
    Jd = np.empty((3, 3))
    m = np.empty((3, 3))
    c = np.empty((3, 3))
    dm = np.empty((3, 3, 3))
    jacobian_into(q, kin, J)
    inv3_into(J, Ji)
    jacobian_dot_into(q, qd, kin, Jd)
    mass_matrix_into(q, theta, m)
    coriolis_matrix_into(q, qd, theta, dm, c)
    return Ji.T @ (c - m @ Ji @ Jd) @ Ji


@njit(cache=True)
def task_regressor(q, qd, v, a, kin):
    """Allocating form of :func:`task_regressor_into`."""
    J = np.empty((3, 3))
    Ji = np.empty((3, 3))
    Jd = np.empty((3, 3))
    qd_r = np.empty(3)
    qdd_r = np.empty(3)
    tmp = np.empty(3)
    yq = np.empty((3, N_THETA))
    out = np.empty((3, N_THETA))
    task_regressor_into(q, qd, v, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp, yq, out)
    return out


@njit(cache=True)
def joint_torque_from_task_force_into(J, f, out):
    """``tau = J^T f`` [N m] for a task wrench ``f`` [N, N, N m]."""
    matTvec3_into(J, f, out)


# ------------------------------------------------- scalar forms (allocation-free, same bits)
# ``error_model="numpy"``: see the scalar kernels of ``planar3r_kernels``.


@njit(cache=True, error_model="numpy")
def _jT_row(j0, j1, j2, y):
    """Row ``i`` of ``Ji^T Y_q``: ``(j0, j1, j2)`` is column ``i`` of ``Ji``; ``y`` is 18-tuple."""
    return (j0 * y[0] + j1 * y[6] + j2 * y[12],
            j0 * y[1] + j1 * y[7] + j2 * y[13],
            j0 * y[2] + j1 * y[8] + j2 * y[14],
            j0 * y[3] + j1 * y[9] + j2 * y[15],
            j0 * y[4] + j1 * y[10] + j2 * y[16],
            j0 * y[5] + j1 * y[11] + j2 * y[17])


@njit(cache=True, error_model="numpy", inline="always")
def task_regressor_trig(trig, w0, w1, w2, v0, v1, v2, a0, a1, a2, kin):
    """:func:`task_regressor_tuple` given ``trig = arm_trig(q)``."""
    s1, c1, s12, c12, s123, c123, s2, c2, s3, c3, s23, c23 = trig
    _, _, j00, j01, j02, j10, j11, j12 = pose_jacobian_trig(kin, s1, c1, s12, c12, s123, c123)
    det, i00, i01, i02, i10, i11, i12, i20, i21, i22 = inv3(
        j00, j01, j02, j10, j11, j12, 1.0, 1.0, 1.0)
    d00, d01, d02, d10, d11, d12 = jacobian_dot_trig(kin, s1, c1, s12, c12, s123, c123,
                                                     w0, w1, w2)
    r0 = i00 * v0 + i01 * v1 + i02 * v2
    r1 = i10 * v0 + i11 * v1 + i12 * v2
    r2 = i20 * v0 + i21 * v1 + i22 * v2
    b0 = a0 - (d00 * r0 + d01 * r1 + d02 * r2)
    b1 = a1 - (d10 * r0 + d11 * r1 + d12 * r2)
    b2 = a2  # row 2 of dJ/dt is zero
    qdd0 = i00 * b0 + i01 * b1 + i02 * b2
    qdd1 = i10 * b0 + i11 * b1 + i12 * b2
    qdd2 = i20 * b0 + i21 * b1 + i22 * b2
    yq = regressor_trig(s2, c2, s3, c3, s23, c23, w0, w1, w2, r0, r1, r2, qdd0, qdd1, qdd2)
    return (_jT_row(i00, i10, i20, yq) + _jT_row(i01, i11, i21, yq)
            + _jT_row(i02, i12, i22, yq))


@njit(cache=True, error_model="numpy")
def task_regressor_tuple(q0, q1, q2, w0, w1, w2, v0, v1, v2, a0, a1, a2, kin):
    """:func:`task_regressor_into` without scratch arrays: ``Y_x`` as an 18-tuple.

    ``q`` [rad], ``w = qd`` [rad/s], task reference velocity ``v`` and acceleration ``a``;
    returns ``Y_x[i, k]`` row-major, shape (3, 6), bit-identical to the array form.
    """
    return task_regressor_trig(arm_trig(q0, q1, q2), w0, w1, w2, v0, v1, v2, a0, a1, a2, kin)
