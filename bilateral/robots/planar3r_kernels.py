"""Compiled closed-form kinematics and dynamics of a planar 3R arm in a horizontal plane.

Every function here is a numba kernel over plain float64 arrays, so that the simulator loop
can call it without Python objects. Functions whose name ends in ``_into`` write their result
into a caller-owned output array and allocate nothing; the others return a new array and are
meant for the Python API and for tests.

Parameters are passed as two flat arrays:

``kin`` : ndarray, shape (3,)
    Link lengths ``(l1, l2, l3)`` [m].
``theta`` : ndarray, shape (6,)
    Base dynamic parameters, the coefficients in which the inverse dynamics is linear
    (see :func:`base_parameters`)::

        a1 = I1 + m1 c1^2 + (m2 + m3) l1^2      [kg m^2]
        a2 = I2 + m2 c2^2 + m3 l2^2             [kg m^2]
        a3 = I3 + m3 c3^2                        [kg m^2]
        a4 = (m2 c2 + m3 l2) l1                  [kg m^2]
        a5 = m3 c3 l1                            [kg m^2]
        a6 = m3 c3 l2                            [kg m^2]

    with ``c_i`` the distance from joint ``i`` to the centre of mass of link ``i`` [m] and
    ``I_i`` the link's moment of inertia about its centre of mass [kg m^2].

With ``s_i = sin q_i``, ``c_i = cos q_i`` and ``c23 = cos(q2 + q3)``, the joint-space mass matrix
is::

    M11 = a1 + a2 + a3 + 2 a4 c2 + 2 a5 c23 + 2 a6 c3
    M12 = a2 + a3 + a4 c2 + a5 c23 + 2 a6 c3
    M13 = a3 + a5 c23 + a6 c3
    M22 = a2 + a3 + 2 a6 c3
    M23 = a3 + a6 c3
    M33 = a3

and the Coriolis matrix is its Christoffel form, ``C_ij = sum_k Gamma_ijk qd_k`` with
``Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2``, so that ``Mdot - 2C`` is skew.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

N_THETA = 6
"""Number of base dynamic parameters of the planar 3R arm."""


@njit(cache=True)
def base_parameters(masses, com, inertias, kin):
    """Base dynamic parameters ``theta`` from link masses, centre-of-mass distances, inertias.

    Parameters
    ----------
    masses : ndarray, shape (3,)
        Link masses [kg].
    com : ndarray, shape (3,)
        Distance from each joint to its link's centre of mass [m].
    inertias : ndarray, shape (3,)
        Moment of inertia of each link about its centre of mass, about the plane normal
        [kg m^2].
    kin : ndarray, shape (3,)
        Link lengths [m].

    Returns
    -------
    theta : ndarray, shape (6,)
        Base parameters ``(a1, ..., a6)`` [kg m^2].
    """
    m1, m2, m3 = masses[0], masses[1], masses[2]
    c1, c2, c3 = com[0], com[1], com[2]
    l1, l2 = kin[0], kin[1]
    theta = np.empty(N_THETA)
    theta[0] = inertias[0] + m1 * c1 * c1 + (m2 + m3) * l1 * l1
    theta[1] = inertias[1] + m2 * c2 * c2 + m3 * l2 * l2
    theta[2] = inertias[2] + m3 * c3 * c3
    theta[3] = (m2 * c2 + m3 * l2) * l1
    theta[4] = m3 * c3 * l1
    theta[5] = m3 * c3 * l2
    return theta


# --------------------------------------------------------------------------- kinematics


@njit(cache=True)
def forward_kinematics_into(q, kin, out):
    """End-effector pose ``(p_x [m], p_y [m], phi [rad])`` of joint angles ``q`` [rad]."""
    t1 = q[0]
    t12 = q[0] + q[1]
    t123 = t12 + q[2]
    out[0] = kin[0] * math.cos(t1) + kin[1] * math.cos(t12) + kin[2] * math.cos(t123)
    out[1] = kin[0] * math.sin(t1) + kin[1] * math.sin(t12) + kin[2] * math.sin(t123)
    out[2] = t123


@njit(cache=True)
def jacobian_into(q, kin, out):
    """Analytic Jacobian ``d(p_x, p_y, phi)/dq``, shape (3, 3), [m/rad] and [1]."""
    l1, l2, l3 = kin[0], kin[1], kin[2]
    t1 = q[0]
    t12 = q[0] + q[1]
    t123 = t12 + q[2]
    s1, c1 = math.sin(t1), math.cos(t1)
    s12, c12 = math.sin(t12), math.cos(t12)
    s123, c123 = math.sin(t123), math.cos(t123)
    out[0, 2] = -l3 * s123
    out[0, 1] = -l2 * s12 + out[0, 2]
    out[0, 0] = -l1 * s1 + out[0, 1]
    out[1, 2] = l3 * c123
    out[1, 1] = l2 * c12 + out[1, 2]
    out[1, 0] = l1 * c1 + out[1, 1]
    out[2, 0] = 1.0
    out[2, 1] = 1.0
    out[2, 2] = 1.0


@njit(cache=True)
def jacobian_dot_into(q, qd, kin, out):
    """Time derivative of the Jacobian along joint velocity ``qd`` [rad/s], shape (3, 3)."""
    l1, l2, l3 = kin[0], kin[1], kin[2]
    t1 = q[0]
    t12 = q[0] + q[1]
    t123 = t12 + q[2]
    w1 = qd[0]
    w12 = qd[0] + qd[1]
    w123 = w12 + qd[2]
    s1, c1 = math.sin(t1), math.cos(t1)
    s12, c12 = math.sin(t12), math.cos(t12)
    s123, c123 = math.sin(t123), math.cos(t123)
    out[0, 2] = -l3 * c123 * w123
    out[0, 1] = -l2 * c12 * w12 + out[0, 2]
    out[0, 0] = -l1 * c1 * w1 + out[0, 1]
    out[1, 2] = -l3 * s123 * w123
    out[1, 1] = -l2 * s12 * w12 + out[1, 2]
    out[1, 0] = -l1 * s1 * w1 + out[1, 1]
    out[2, 0] = 0.0
    out[2, 1] = 0.0
    out[2, 2] = 0.0


# ----------------------------------------------------------------------------- dynamics


@njit(cache=True)
def mass_matrix_into(q, theta, out):
    """Joint-space mass matrix ``M(q)`` [kg m^2], shape (3, 3), written into ``out``."""
    a1, a2, a3, a4, a5, a6 = theta[0], theta[1], theta[2], theta[3], theta[4], theta[5]
    c2 = math.cos(q[1])
    c3 = math.cos(q[2])
    c23 = math.cos(q[1] + q[2])
    m11 = a1 + a2 + a3 + 2.0 * (a4 * c2 + a5 * c23 + a6 * c3)
    m12 = a2 + a3 + a4 * c2 + a5 * c23 + 2.0 * a6 * c3
    m13 = a3 + a5 * c23 + a6 * c3
    m22 = a2 + a3 + 2.0 * a6 * c3
    m23 = a3 + a6 * c3
    out[0, 0] = m11
    out[0, 1] = m12
    out[0, 2] = m13
    out[1, 0] = m12
    out[1, 1] = m22
    out[1, 2] = m23
    out[2, 0] = m13
    out[2, 1] = m23
    out[2, 2] = a3


@njit(cache=True)
def _mass_matrix_partials_into(q, theta, dm):
    """``dm[k] = dM/dq_k`` [kg m^2/rad], shape (3, 3, 3); ``M`` does not depend on ``q1``."""
    a4, a5, a6 = theta[3], theta[4], theta[5]
    s2 = math.sin(q[1])
    s3 = math.sin(q[2])
    s23 = math.sin(q[1] + q[2])
    for i in range(3):
        for j in range(3):
            dm[0, i, j] = 0.0
    # d/dq2
    d11 = -2.0 * (a4 * s2 + a5 * s23)
    d12 = -(a4 * s2 + a5 * s23)
    d13 = -a5 * s23
    dm[1, 0, 0] = d11
    dm[1, 0, 1] = d12
    dm[1, 1, 0] = d12
    dm[1, 0, 2] = d13
    dm[1, 2, 0] = d13
    dm[1, 1, 1] = 0.0
    dm[1, 1, 2] = 0.0
    dm[1, 2, 1] = 0.0
    dm[1, 2, 2] = 0.0
    # d/dq3
    e11 = -2.0 * (a5 * s23 + a6 * s3)
    e12 = -(a5 * s23 + 2.0 * a6 * s3)
    e13 = -(a5 * s23 + a6 * s3)
    e22 = -2.0 * a6 * s3
    e23 = -a6 * s3
    dm[2, 0, 0] = e11
    dm[2, 0, 1] = e12
    dm[2, 1, 0] = e12
    dm[2, 0, 2] = e13
    dm[2, 2, 0] = e13
    dm[2, 1, 1] = e22
    dm[2, 1, 2] = e23
    dm[2, 2, 1] = e23
    dm[2, 2, 2] = 0.0


@njit(cache=True)
def coriolis_matrix_into(q, qd, theta, dm, out):
    """Christoffel-form Coriolis matrix ``C(q, qd)`` [kg m^2/s], shape (3, 3).

    ``dm`` is a scratch array of shape (3, 3, 3) owned by the caller.
    """
    _mass_matrix_partials_into(q, theta, dm)
    for i in range(3):
        for j in range(3):
            acc = 0.0
            for k in range(3):
                acc += 0.5 * (dm[k, i, j] + dm[j, i, k] - dm[i, j, k]) * qd[k]
            out[i, j] = acc


@njit(cache=True)
def inv3_into(a, out):
    """Inverse of a 3x3 matrix by its adjugate; returns the determinant (0 if singular)."""
    c00 = a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]
    c01 = a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]
    c02 = a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]
    det = a[0, 0] * c00 + a[0, 1] * c01 + a[0, 2] * c02
    if det == 0.0:
        return 0.0
    inv = 1.0 / det
    out[0, 0] = c00 * inv
    out[1, 0] = c01 * inv
    out[2, 0] = c02 * inv
    out[0, 1] = (a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]) * inv
    out[1, 1] = (a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]) * inv
    out[2, 1] = (a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]) * inv
    out[0, 2] = (a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]) * inv
    out[1, 2] = (a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]) * inv
    out[2, 2] = (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]) * inv
    return det


@njit(cache=True)
def solve_spd3_into(a, b, out):
    """Solve ``a x = b`` for a symmetric positive definite 3x3 ``a`` by Cholesky."""
    l00 = math.sqrt(a[0, 0])
    l10 = a[1, 0] / l00
    l20 = a[2, 0] / l00
    l11 = math.sqrt(a[1, 1] - l10 * l10)
    l21 = (a[2, 1] - l20 * l10) / l11
    l22 = math.sqrt(a[2, 2] - l20 * l20 - l21 * l21)
    y0 = b[0] / l00
    y1 = (b[1] - l10 * y0) / l11
    y2 = (b[2] - l20 * y0 - l21 * y1) / l22
    out[2] = y2 / l22
    out[1] = (y1 - l21 * out[2]) / l11
    out[0] = (y0 - l10 * out[1] - l20 * out[2]) / l00


@njit(cache=True)
def matvec3_into(a, x, out):
    """``out = a @ x`` for a 3x3 ``a``."""
    for i in range(3):
        out[i] = a[i, 0] * x[0] + a[i, 1] * x[1] + a[i, 2] * x[2]


@njit(cache=True)
def matTvec3_into(a, x, out):
    """``out = a.T @ x`` for a 3x3 ``a``."""
    for i in range(3):
        out[i] = a[0, i] * x[0] + a[1, i] * x[1] + a[2, i] * x[2]


@njit(cache=True)
def inverse_dynamics_into(q, qd, qd_r, qdd_r, theta, m, c, dm, out):
    """``out = M(q) qdd_r + C(q, qd) qd_r`` [N m]; ``m``, ``c``, ``dm`` are scratch arrays."""
    mass_matrix_into(q, theta, m)
    coriolis_matrix_into(q, qd, theta, dm, c)
    for i in range(3):
        out[i] = (
            m[i, 0] * qdd_r[0] + m[i, 1] * qdd_r[1] + m[i, 2] * qdd_r[2]
            + c[i, 0] * qd_r[0] + c[i, 1] * qd_r[1] + c[i, 2] * qd_r[2]
        )


@njit(cache=True)
def regressor_into(q, qd, qd_r, qdd_r, out):
    """Joint-space regressor ``Y`` with ``Y @ theta = M(q) qdd_r + C(q, qd) qd_r``, shape (3, 6).

    ``qd_r = qd``, ``qdd_r = qdd`` gives the plain inverse dynamics; other choices give the
    Slotine-Li reference form. Both ``M`` and ``C`` are linear in ``theta``, so column ``k`` is
    the inverse dynamics evaluated with ``theta = e_k``.
    """
    s2 = math.sin(q[1])
    s3 = math.sin(q[2])
    s23 = math.sin(q[1] + q[2])
    c2 = math.cos(q[1])
    c3 = math.cos(q[2])
    c23 = math.cos(q[1] + q[2])
    a0, a1, a2 = qdd_r[0], qdd_r[1], qdd_r[2]
    w1, w2, w3 = qd[0], qd[1], qd[2]
    r1, r2, r3 = qd_r[0], qd_r[1], qd_r[2]
    # theta_1 (a1): M = e11 only; C = 0.
    out[0, 0] = a0
    out[1, 0] = 0.0
    out[2, 0] = 0.0
    # theta_2 (a2): M11 = M12 = M21 = M22 = 1; C = 0.
    out[0, 1] = a0 + a1
    out[1, 1] = a0 + a1
    out[2, 1] = 0.0
    # theta_3 (a3): all ones; C = 0.
    out[0, 2] = a0 + a1 + a2
    out[1, 2] = a0 + a1 + a2
    out[2, 2] = a0 + a1 + a2
    # theta_4 (a4 c2 terms): M11 = 2c2, M12 = c2. Christoffel with dM/dq2 only.
    # C11 = -s2 w2, C12 = -s2 (w1 + w2), C21 = s2 w1, others 0.
    out[0, 3] = 2.0 * c2 * a0 + c2 * a1 - s2 * w2 * r1 - s2 * (w1 + w2) * r2
    out[1, 3] = c2 * a0 + s2 * w1 * r1
    out[2, 3] = 0.0
    # theta_5 (a5 c23 terms): M11 = 2c23, M12 = c23, M13 = c23.
    # C11 = -s23 (w2 + w3), C12 = -s23 (w1 + w2 + w3), C13 = -s23 (w1 + w2 + w3),
    # C21 = s23 w1, C31 = s23 w1, others 0.
    wsum = w1 + w2 + w3
    out[0, 4] = (2.0 * a0 + a1 + a2) * c23 - s23 * ((w2 + w3) * r1 + wsum * (r2 + r3))
    out[1, 4] = c23 * a0 + s23 * w1 * r1
    out[2, 4] = c23 * a0 + s23 * w1 * r1
    # theta_6 (a6 c3 terms): M11 = 2c3, M12 = 2c3, M13 = c3, M22 = 2c3, M23 = c3.
    # C11 = -s3 w3, C12 = -s3 w3, C13 = -s3 (w1 + w2 + w3), C21 = -s3 w3, C22 = -s3 w3,
    # C23 = -s3 (w1 + w2 + w3), C31 = s3 (w1 + w2), C32 = s3 (w1 + w2), C33 = 0.
    out[0, 5] = (2.0 * a0 + 2.0 * a1 + a2) * c3 - s3 * (w3 * (r1 + r2) + wsum * r3)
    out[1, 5] = (2.0 * a0 + 2.0 * a1 + a2) * c3 - s3 * (w3 * (r1 + r2) + wsum * r3)
    out[2, 5] = (a0 + a1) * c3 + s3 * (w1 + w2) * (r1 + r2)


@njit(cache=True)
def forward_dynamics_into(q, qd, tau, theta, m, c, dm, tmp, out):
    """Joint accelerations ``qdd = M^-1 (tau - C qd)`` [rad/s^2] for joint torques ``tau`` [N m]."""
    mass_matrix_into(q, theta, m)
    coriolis_matrix_into(q, qd, theta, dm, c)
    for i in range(3):
        tmp[i] = tau[i] - (c[i, 0] * qd[0] + c[i, 1] * qd[1] + c[i, 2] * qd[2])
    solve_spd3_into(m, tmp, out)


# ----------------------------------------------------- scalar kernels (the compiled loop)
#
# The kernels below take and return floats and tuples of floats, never arrays, so that the
# closed loop allocates nothing per tick and LLVM keeps every intermediate in registers. Each
# performs the same floating-point operations, in the same order, as its ``_into`` twin above
# (terms that are structurally zero are dropped: ``x + 0.0`` and ``x - 0.0`` equal ``x``), so
# both give bit-identical results for finite inputs; ``tests/perf`` checks it.
#
# They are compiled with ``error_model="numpy"``: a zero divisor gives inf or NaN (which the
# loop's finiteness check reports) instead of raising. A kernel that cannot raise lets its
# callers drop the reference counting of their array arguments, which costs more than the
# arithmetic here.


@njit(cache=True, error_model="numpy")
def arm_trig(q0, q1, q2):
    """Sines and cosines of the link angles of joint angles ``q`` [rad].

    Returns ``(s1, c1, s12, c12, s123, c123, s2, c2, s3, c3, s23, c23)``: absolute angles
    ``q1``, ``q1 + q2``, ``q1 + q2 + q3`` (kinematics) and relative angles ``q2``, ``q3``,
    ``q2 + q3`` (dynamics).
    """
    t12 = q0 + q1
    t123 = t12 + q2
    q23 = q1 + q2
    return (math.sin(q0), math.cos(q0), math.sin(t12), math.cos(t12),
            math.sin(t123), math.cos(t123), math.sin(q1), math.cos(q1),
            math.sin(q2), math.cos(q2), math.sin(q23), math.cos(q23))


@njit(cache=True, error_model="numpy")
def pose_jacobian_trig(kin, s1, c1, s12, c12, s123, c123):
    """End-effector position and Jacobian rows 0-1 from :func:`arm_trig` (row 2 is ones).

    Returns ``(p_x, p_y, j00, j01, j02, j10, j11, j12)`` [m], [m/rad]; ``phi = q1 + q2 + q3``.
    """
    l1, l2, l3 = kin[0], kin[1], kin[2]
    px = l1 * c1 + l2 * c12 + l3 * c123
    py = l1 * s1 + l2 * s12 + l3 * s123
    j02 = -l3 * s123
    j01 = -l2 * s12 + j02
    j00 = -l1 * s1 + j01
    j12 = l3 * c123
    j11 = l2 * c12 + j12
    j10 = l1 * c1 + j11
    return px, py, j00, j01, j02, j10, j11, j12


@njit(cache=True, error_model="numpy")
def jacobian_dot_trig(kin, s1, c1, s12, c12, s123, c123, w0, w1, w2):
    """Rows 0-1 of ``dJ/dt`` along joint velocity ``w`` [rad/s] (row 2 is zero)."""
    l1, l2, l3 = kin[0], kin[1], kin[2]
    w12 = w0 + w1
    w123 = w12 + w2
    d02 = -l3 * c123 * w123
    d01 = -l2 * c12 * w12 + d02
    d00 = -l1 * c1 * w0 + d01
    d12 = -l3 * s123 * w123
    d11 = -l2 * s12 * w12 + d12
    d10 = -l1 * s1 * w0 + d11
    return d00, d01, d02, d10, d11, d12


@njit(cache=True, error_model="numpy")
def mass_matrix_trig(theta, c2, c3, c23):
    """Upper triangle ``(M11, M12, M13, M22, M23, M33)`` of ``M(q)`` [kg m^2]."""
    a1, a2, a3, a4, a5, a6 = theta[0], theta[1], theta[2], theta[3], theta[4], theta[5]
    m11 = a1 + a2 + a3 + 2.0 * (a4 * c2 + a5 * c23 + a6 * c3)
    m12 = a2 + a3 + a4 * c2 + a5 * c23 + 2.0 * a6 * c3
    m13 = a3 + a5 * c23 + a6 * c3
    m22 = a2 + a3 + 2.0 * a6 * c3
    m23 = a3 + a6 * c3
    return m11, m12, m13, m22, m23, a3


@njit(cache=True, error_model="numpy")
def coriolis_vector_trig(theta, s2, s3, s23, w0, w1, w2):
    """``C(q, qd) qd`` [N m] with the Christoffel-form ``C`` of :func:`coriolis_matrix_into`."""
    a4, a5, a6 = theta[3], theta[4], theta[5]
    # the non-zero partials dM/dq2 (d..) and dM/dq3 (e..), as in _mass_matrix_partials_into
    d11 = -2.0 * (a4 * s2 + a5 * s23)
    d12 = -(a4 * s2 + a5 * s23)
    d13 = -a5 * s23
    e11 = -2.0 * (a5 * s23 + a6 * s3)
    e12 = -(a5 * s23 + 2.0 * a6 * s3)
    e13 = -(a5 * s23 + a6 * s3)
    e22 = -2.0 * a6 * s3
    e23 = -a6 * s3
    # C_ij = sum_k (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k / 2, zero terms dropped
    c00 = 0.5 * d11 * w1 + 0.5 * e11 * w2
    c01 = 0.5 * d11 * w0 + 0.5 * (d12 + d12) * w1 + 0.5 * (e12 + d13) * w2
    c02 = 0.5 * e11 * w0 + 0.5 * (d13 + e12) * w1 + 0.5 * (e13 + e13) * w2
    c10 = 0.5 * -d11 * w0 + 0.5 * (e12 - d13) * w2
    c11 = 0.5 * e22 * w2
    c12 = 0.5 * (e12 - d13) * w0 + 0.5 * e22 * w1 + 0.5 * (e23 + e23) * w2
    c20 = 0.5 * -e11 * w0 + 0.5 * (d13 - e12) * w1
    c21 = 0.5 * (d13 - e12) * w0 + 0.5 * -e22 * w1
    # c22 = 0
    return (c00 * w0 + c01 * w1 + c02 * w2,
            c10 * w0 + c11 * w1 + c12 * w2,
            c20 * w0 + c21 * w1)


@njit(cache=True, error_model="numpy")
def cholesky3(m11, m12, m13, m22, m23, m33):
    """Cholesky factor ``L`` (``M = L L^T``) of an SPD 3x3 matrix given by its upper triangle.

    Returns ``(l00, l10, l20, l11, l21, l22)``; the arithmetic of :func:`solve_spd3_into`.
    """
    l00 = math.sqrt(m11)
    l10 = m12 / l00
    l20 = m13 / l00
    l11 = math.sqrt(m22 - l10 * l10)
    l21 = (m23 - l20 * l10) / l11
    l22 = math.sqrt(m33 - l20 * l20 - l21 * l21)
    return l00, l10, l20, l11, l21, l22


@njit(cache=True, error_model="numpy")
def cholesky3_solve(L, b0, b1, b2):
    """Solve ``L L^T x = b`` for a factor ``L`` of :func:`cholesky3`."""
    l00, l10, l20, l11, l21, l22 = L
    y0 = b0 / l00
    y1 = (b1 - l10 * y0) / l11
    y2 = (b2 - l20 * y0 - l21 * y1) / l22
    x2 = y2 / l22
    x1 = (y1 - l21 * x2) / l11
    x0 = (y0 - l10 * x1 - l20 * x2) / l00
    return x0, x1, x2


@njit(cache=True, error_model="numpy")
def solve_spd3(m11, m12, m13, m22, m23, m33, b0, b1, b2):
    """Solve ``M x = b`` for a symmetric positive definite ``M`` given by its upper triangle.

    The same Cholesky arithmetic as :func:`solve_spd3_into`.
    """
    return cholesky3_solve(cholesky3(m11, m12, m13, m22, m23, m33), b0, b1, b2)


@njit(cache=True, error_model="numpy")
def forward_dynamics_trig(theta, s2, c2, s3, c3, s23, c23, w0, w1, w2, tau0, tau1, tau2):
    """``qdd = M^-1 (tau - C qd)`` [rad/s^2] from :func:`arm_trig`'s relative-angle terms."""
    m11, m12, m13, m22, m23, m33 = mass_matrix_trig(theta, c2, c3, c23)
    h0, h1, h2 = coriolis_vector_trig(theta, s2, s3, s23, w0, w1, w2)
    return solve_spd3(m11, m12, m13, m22, m23, m33, tau0 - h0, tau1 - h1, tau2 - h2)


@njit(cache=True, error_model="numpy")
def mass_factor_trig(theta, c2, c3, c23):
    """Cholesky factor of ``M(q)`` (:func:`cholesky3`) from :func:`arm_trig`'s cosines."""
    m11, m12, m13, m22, m23, m33 = mass_matrix_trig(theta, c2, c3, c23)
    return cholesky3(m11, m12, m13, m22, m23, m33)


@njit(cache=True, error_model="numpy")
def forward_dynamics_factored(theta, L, s2, s3, s23, w0, w1, w2, tau0, tau1, tau2):
    """:func:`forward_dynamics_trig` with the mass matrix's factor ``L`` computed beforehand.

    The factorisation depends on the joint angles only; splitting it from the solve lets a
    caller start it early. The result is bit-identical.
    """
    h0, h1, h2 = coriolis_vector_trig(theta, s2, s3, s23, w0, w1, w2)
    return cholesky3_solve(L, tau0 - h0, tau1 - h1, tau2 - h2)


@njit(cache=True, error_model="numpy")
def inv3(a00, a01, a02, a10, a11, a12, a20, a21, a22):
    """Inverse of a 3x3 matrix by its adjugate, as :func:`inv3_into`.

    Returns ``(det, i00, i01, i02, i10, i11, i12, i20, i21, i22)``; a singular matrix gives
    ``det = 0`` and a NaN inverse.
    """
    c00 = a11 * a22 - a12 * a21
    c01 = a12 * a20 - a10 * a22
    c02 = a10 * a21 - a11 * a20
    det = a00 * c00 + a01 * c01 + a02 * c02
    if det == 0.0:
        nan = math.nan
        return 0.0, nan, nan, nan, nan, nan, nan, nan, nan, nan
    inv = 1.0 / det
    return (det,
            c00 * inv, (a02 * a21 - a01 * a22) * inv, (a01 * a12 - a02 * a11) * inv,
            c01 * inv, (a00 * a22 - a02 * a20) * inv, (a02 * a10 - a00 * a12) * inv,
            c02 * inv, (a01 * a20 - a00 * a21) * inv, (a00 * a11 - a01 * a10) * inv)


@njit(cache=True, error_model="numpy")
def regressor_trig(s2, c2, s3, c3, s23, c23, w0, w1, w2, r1, r2, r3, a0, a1, a2):
    """:func:`regressor_into` as an 18-tuple ``Y[i, k]`` (row-major, shape (3, 6)).

    ``w``: joint velocity ``qd`` [rad/s]; ``r``: ``qd_r``; ``a``: ``qdd_r`` [rad/s^2].
    """
    wsum = w0 + w1 + w2
    y03 = 2.0 * c2 * a0 + c2 * a1 - s2 * w1 * r1 - s2 * (w0 + w1) * r2
    y13 = c2 * a0 + s2 * w0 * r1
    y04 = (2.0 * a0 + a1 + a2) * c23 - s23 * ((w1 + w2) * r1 + wsum * (r2 + r3))
    y14 = c23 * a0 + s23 * w0 * r1
    y05 = (2.0 * a0 + 2.0 * a1 + a2) * c3 - s3 * (w2 * (r1 + r2) + wsum * r3)
    y25 = (a0 + a1) * c3 + s3 * (w0 + w1) * (r1 + r2)
    a01 = a0 + a1
    a012 = a0 + a1 + a2
    return (a0, a01, a012, y03, y04, y05,
            0.0, a01, a012, y13, y14, y05,
            0.0, 0.0, a012, 0.0, y14, y25)


# ------------------------------------------------------------ allocating wrappers (API)


@njit(cache=True)
def forward_kinematics(q, kin):
    out = np.empty(3)
    forward_kinematics_into(q, kin, out)
    return out


@njit(cache=True)
def jacobian(q, kin):
    out = np.empty((3, 3))
    jacobian_into(q, kin, out)
    return out


@njit(cache=True)
def jacobian_dot(q, qd, kin):
    out = np.empty((3, 3))
    jacobian_dot_into(q, qd, kin, out)
    return out


@njit(cache=True)
def mass_matrix(q, theta):
    out = np.empty((3, 3))
    mass_matrix_into(q, theta, out)
    return out


@njit(cache=True)
def coriolis_matrix(q, qd, theta):
    out = np.empty((3, 3))
    dm = np.empty((3, 3, 3))
    coriolis_matrix_into(q, qd, theta, dm, out)
    return out


@njit(cache=True)
def regressor(q, qd, qd_r, qdd_r):
    out = np.empty((3, N_THETA))
    regressor_into(q, qd, qd_r, qdd_r, out)
    return out


@njit(cache=True)
def forward_dynamics(q, qd, tau, theta):
    m = np.empty((3, 3))
    c = np.empty((3, 3))
    dm = np.empty((3, 3, 3))
    tmp = np.empty(3)
    out = np.empty(3)
    forward_dynamics_into(q, qd, tau, theta, m, c, dm, tmp, out)
    return out
