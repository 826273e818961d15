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
    coriolis_matrix_into,
    inv3_into,
    jacobian_dot_into,
    jacobian_into,
    mass_matrix_into,
    matTvec3_into,
    matvec3_into,
    regressor_into,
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
