"""``Y_b theta`` and ``Y_b^T z`` of the base regressor without forming ``Y_b``.

A controller needs the base regressor (:func:`~.regressor.base_regressor_into`, shape
``(n, b)``) only in two products: the model's joint forces ``Y_b(q, qd, qdd) theta`` and, for
an adaptation law, ``Y_b^T z`` for one vector ``z``. Both come from one RNEA's worth of work:

- ``Y_b theta = Y pi`` for the standard parameters ``pi`` with ``pi[base] = theta`` and zeros
  elsewhere (``Y_b = Y[:, base]``), and Newton-Euler is linear in the inertial parameters, so
  ``Y_b theta`` is the RNEA of the chain with the inertias ``pi`` (masses, first moments and
  origin inertias that need not be physical): :func:`base_torque_into`, O(n), instead of the
  ``b`` columns each moved down the chain, O(b n).
- ``Y[j, (i, p)] = S_j^T X*_{j<-i} F_i[:, p]`` for ``j <= i`` (link ``i``'s parameter ``p``
  acts as the spatial force ``F_i[:, p]`` of :func:`~.regressor._link_columns_into`, moved to
  joint ``j``), so ``(Y^T z)[(i, p)] = F_i[:, p] . zeta_i`` with the motion vector ``zeta_i =
  X_i zeta_parent + S_i z_i`` of one outward pass (the duality ``m . X* f = (X m) . f``):
  :func:`base_regressor_t_into`, on the forward pass of the last :func:`base_torque_into`.

Same numbers as the regressor's products to rounding (about 1e-15 relative), not to the bit.
"""

from __future__ import annotations

from .jit import kernel
from .kernels import REVOLUTE, _rnea_core
from .regressor import _link_columns_into


@kernel
def base_parameters_into(theta, base_columns, ch_theta):
    """Scatter base parameters ``theta`` (b,) into the standard-parameter arrays of
    ``ch_theta`` (its ``mass``, ``h``, ``ibar``; zeros at the dependent parameters).

    ``base_columns`` (b,) are the base columns in the standard order of
    :mod:`.regressor` (link ``i``'s ``m, mx, my, mz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz`` at
    ``10 i .. 10 i + 9``).
    """
    m, h, B = ch_theta.mass, ch_theta.h, ch_theta.ibar
    for i in range(m.shape[0]):
        m[i] = 0.0
        for a in range(3):
            h[i, a] = 0.0
            for c in range(3):
                B[i, a, c] = 0.0
    for kk in range(base_columns.shape[0]):
        col = base_columns[kk]
        i, p = col // 10, col % 10
        t = theta[kk]
        if p == 0:
            m[i] = t
        elif p <= 3:
            h[i, p - 1] = t
        elif p == 4:
            B[i, 0, 0] = t
        elif p == 5:
            B[i, 0, 1] = t
            B[i, 1, 0] = t
        elif p == 6:
            B[i, 1, 1] = t
        elif p == 7:
            B[i, 0, 2] = t
            B[i, 2, 0] = t
        elif p == 8:
            B[i, 1, 2] = t
            B[i, 2, 1] = t
        else:
            B[i, 2, 2] = t


@kernel
def base_torque_into(q, qd, qdd, theta, base_columns, ch_theta, work, out):
    """``Y_b(q, qd, qdd) theta + armature qdd`` [N m or N] into ``out`` (n,), by one RNEA.

    ``ch_theta`` is the chain whose ``mass``, ``h``, ``ibar`` receive the standard parameters
    of ``theta`` (:func:`base_parameters_into`; its kinematics, armature and gravity those of
    the model the base set was found for). ``work`` keeps the forward pass for
    :func:`base_regressor_t_into`.
    """
    base_parameters_into(theta, base_columns, ch_theta)
    _rnea_core(q, qd, qdd, ch_theta, work, True, out)


@kernel
def base_regressor_t_into(ch, base_columns, work, z, out):
    """``Y_b^T z`` (b,) into ``out`` for ``z`` (n,), ``Y_b`` at the state of the last
    :func:`base_torque_into` on ``work`` (its transforms and forward pass)."""
    E, r, F, ax = work.E, work.r, work.F, ch.axis
    n = z.shape[0]
    b = base_columns.shape[0]
    c = 0
    z0 = z1 = z2 = z3 = z4 = z5 = 0.0
    for i in range(n):
        # zeta_i = X_i zeta_p + S_i z_i: (E w, E (v + w x r)) + S z
        rx, ry, rz = r[i, 0], r[i, 1], r[i, 2]
        t0 = z3 + z1 * rz - z2 * ry
        t1 = z4 + z2 * rx - z0 * rz
        t2 = z5 + z0 * ry - z1 * rx
        w0 = E[i, 0, 0] * z0 + E[i, 0, 1] * z1 + E[i, 0, 2] * z2
        w1 = E[i, 1, 0] * z0 + E[i, 1, 1] * z1 + E[i, 1, 2] * z2
        w2 = E[i, 2, 0] * z0 + E[i, 2, 1] * z1 + E[i, 2, 2] * z2
        v0 = E[i, 0, 0] * t0 + E[i, 0, 1] * t1 + E[i, 0, 2] * t2
        v1 = E[i, 1, 0] * t0 + E[i, 1, 1] * t1 + E[i, 1, 2] * t2
        v2 = E[i, 2, 0] * t0 + E[i, 2, 1] * t1 + E[i, 2, 2] * t2
        if ch.jtype[i] == REVOLUTE:
            w0, w1, w2 = w0 + ax[i, 0] * z[i], w1 + ax[i, 1] * z[i], w2 + ax[i, 2] * z[i]
        else:
            v0, v1, v2 = v0 + ax[i, 0] * z[i], v1 + ax[i, 1] * z[i], v2 + ax[i, 2] * z[i]
        z0, z1, z2, z3, z4, z5 = w0, w1, w2, v0, v1, v2
        stop = c
        while stop < b and base_columns[stop] < 10 * (i + 1):
            stop += 1
        if stop == c:
            continue
        _link_columns_into(i, work)
        for kk in range(c, stop):
            k = base_columns[kk] - 10 * i
            out[kk] = (F[0, k] * w0 + F[1, k] * w1 + F[2, k] * w2 + F[3, k] * v0
                       + F[4, k] * v1 + F[5, k] * v2)
        c = stop
