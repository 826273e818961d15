"""Compiled reads and writes of the controllers' vectors, by their declared layouts.

Small kernels inlined into every step function (``inline="always"``: no call, no allocation),
so that a step reads its inputs into named locals in one line and indexes no vector by a
literal: 3-vectors and 6-vectors as tuples (:func:`vec3`, :func:`vec6`) or as views
(:func:`view3`), packed matrices times vectors (:func:`mv`, :func:`mv3`, :func:`dot6`), the
input vectors of :mod:`.layout` as a whole (:func:`master_input_values`,
:func:`slave_input_values`, :func:`master_input_views`, :func:`slave_input_views`) and the
outputs (:func:`write_master`, :func:`write_slave`); component-wise arithmetic of 3-tuples
(:func:`add3`, :func:`sub3`, :func:`scale3`, :func:`euler3`), the arm's sines and cosines
(:func:`arm_trig3`) and the task regressor (:func:`regressor3`, :func:`regressor_dot`,
:func:`regressor_t_dot`). Each helper evaluates exactly the expression its docstring writes, in
that order, so a step written with them rounds as the same step written out by hand.
"""

from __future__ import annotations

from numba import njit

from ..robots.planar3r_kernels import arm_trig
from ..robots.task_space_kernels import task_regressor_trig
from .layout import (
    MASTER_IN_FE, MASTER_IN_FH, MASTER_IN_Q, MASTER_IN_QD, MASTER_IN_X, MASTER_IN_XD,
    MASTER_IN_XS, MASTER_OUT_AM, MASTER_OUT_FM, MASTER_STATE_XR, SLAVE_IN_AM, SLAVE_IN_FE,
    SLAVE_IN_Q, SLAVE_IN_QD, SLAVE_IN_X, SLAVE_IN_XD, SLAVE_IN_XDM, SLAVE_IN_XM, SLAVE_OUT_FS,
    SLAVE_OUT_S,
)

ZERO3 = (0.0, 0.0, 0.0)
"""A zero 3-vector (``a_m`` of a master that sends none, ``S`` of a slave without one)."""


@njit(cache=True, inline="always")
def vec3(a, off):
    """``(a[off], a[off + 1], a[off + 2])``."""
    return a[off], a[off + 1], a[off + 2]


@njit(cache=True, inline="always")
def vec6(a, off):
    """``a[off:off + 6]`` as a 6-tuple."""
    return a[off], a[off + 1], a[off + 2], a[off + 3], a[off + 4], a[off + 5]


@njit(cache=True, inline="always")
def view3(a, off):
    """``a[off:off + 3]`` (a view)."""
    return a[off:off + 3]


@njit(cache=True, inline="always")
def put3(a, off, v):
    """``a[off:off + 3] = v`` for a 3-tuple or 3-vector ``v``."""
    a[off] = v[0]
    a[off + 1] = v[1]
    a[off + 2] = v[2]


@njit(cache=True, inline="always")
def mv(p, off, x, i):
    """Row ``i`` of the row-major 3x3 matrix ``p[off:off + 9]`` times ``x`` (array or tuple)."""
    return p[off + 3 * i] * x[0] + p[off + 3 * i + 1] * x[1] + p[off + 3 * i + 2] * x[2]


@njit(cache=True, inline="always")
def mv3(p, off, x):
    """The row-major 3x3 matrix ``p[off:off + 9]`` times ``x``, as a 3-tuple."""
    return mv(p, off, x, 0), mv(p, off, x, 1), mv(p, off, x, 2)


@njit(cache=True, inline="always")
def master_input_values(inputs):
    """``(x, xd, q, qd, fh, xs, fe)`` of the master's input vector, each a 3-tuple."""
    return (vec3(inputs, MASTER_IN_X), vec3(inputs, MASTER_IN_XD), vec3(inputs, MASTER_IN_Q),
            vec3(inputs, MASTER_IN_QD), vec3(inputs, MASTER_IN_FH), vec3(inputs, MASTER_IN_XS),
            vec3(inputs, MASTER_IN_FE))


@njit(cache=True, inline="always")
def slave_input_values(inputs):
    """``(x, xd, q, qd, fe, xm, xdm, am)`` of the slave's input vector, each a 3-tuple."""
    return (vec3(inputs, SLAVE_IN_X), vec3(inputs, SLAVE_IN_XD), vec3(inputs, SLAVE_IN_Q),
            vec3(inputs, SLAVE_IN_QD), vec3(inputs, SLAVE_IN_FE), vec3(inputs, SLAVE_IN_XM),
            vec3(inputs, SLAVE_IN_XDM), vec3(inputs, SLAVE_IN_AM))


@njit(cache=True, inline="always")
def master_input_views(inputs):
    """``(x, xd, q, qd, fh, xs, fe)`` of the master's input vector, each a view of 3."""
    return (view3(inputs, MASTER_IN_X), view3(inputs, MASTER_IN_XD), view3(inputs, MASTER_IN_Q),
            view3(inputs, MASTER_IN_QD), view3(inputs, MASTER_IN_FH),
            view3(inputs, MASTER_IN_XS), view3(inputs, MASTER_IN_FE))


@njit(cache=True, inline="always")
def slave_input_views(inputs):
    """``(x, xd, q, qd, fe, xm, xdm, am)`` of the slave's input vector, each a view of 3."""
    return (view3(inputs, SLAVE_IN_X), view3(inputs, SLAVE_IN_XD), view3(inputs, SLAVE_IN_Q),
            view3(inputs, SLAVE_IN_QD), view3(inputs, SLAVE_IN_FE), view3(inputs, SLAVE_IN_XM),
            view3(inputs, SLAVE_IN_XDM), view3(inputs, SLAVE_IN_AM))


@njit(cache=True, inline="always")
def add3(a, b):
    """``a + b`` of two 3-vectors, as a 3-tuple."""
    return a[0] + b[0], a[1] + b[1], a[2] + b[2]


@njit(cache=True, inline="always")
def sub3(a, b):
    """``a - b`` of two 3-vectors, as a 3-tuple."""
    return a[0] - b[0], a[1] - b[1], a[2] - b[2]


@njit(cache=True, inline="always")
def scale3(c, v):
    """``c * v`` of a scalar and a 3-vector, as a 3-tuple."""
    return c * v[0], c * v[1], c * v[2]


@njit(cache=True, inline="always")
def euler3(x, dt, v):
    """``x + dt * v`` (a forward-Euler step) of two 3-vectors, as a 3-tuple."""
    return x[0] + dt * v[0], x[1] + dt * v[1], x[2] + dt * v[2]


@njit(cache=True, inline="always")
def dot6(p, off, g):
    """``p[off:off + 6] @ g`` for a 6-vector ``g``."""
    return (p[off] * g[0] + p[off + 1] * g[1] + p[off + 2] * g[2] + p[off + 3] * g[3]
            + p[off + 4] * g[4] + p[off + 5] * g[5])


@njit(cache=True, inline="always")
def arm_trig3(q):
    """:func:`~bilateral.robots.planar3r_kernels.arm_trig` of the joint angles ``q`` [rad]
    (a 3-vector)."""
    return arm_trig(q[0], q[1], q[2])


@njit(cache=True, inline="always")
def regressor3(trig, qd, v, a, kin):
    """:func:`~bilateral.robots.task_space_kernels.task_regressor_trig` of 3-vectors: the task
    regressor ``Y_x(q, qd, v, a)`` (``Y_x theta = Mhat_x a + Chat_x v``) given
    ``trig = arm_trig(q)``, joint velocities ``qd`` [rad/s], task velocity ``v`` and
    acceleration ``a``, link lengths ``kin`` [m]."""
    return task_regressor_trig(trig, qd[0], qd[1], qd[2], v[0], v[1], v[2], a[0], a[1], a[2],
                               kin)


@njit(cache=True, inline="always")
def regressor_dot(Y, t):
    """``Y @ t`` for a regressor ``Y`` (an 18-tuple, shape (3, 6) row-major, as
    :func:`~bilateral.robots.task_space_kernels.task_regressor_trig` returns it) and a
    6-vector ``t``, as a 3-tuple."""
    return (Y[0] * t[0] + Y[1] * t[1] + Y[2] * t[2] + Y[3] * t[3] + Y[4] * t[4] + Y[5] * t[5],
            Y[6] * t[0] + Y[7] * t[1] + Y[8] * t[2] + Y[9] * t[3] + Y[10] * t[4]
            + Y[11] * t[5],
            Y[12] * t[0] + Y[13] * t[1] + Y[14] * t[2] + Y[15] * t[3] + Y[16] * t[4]
            + Y[17] * t[5])


@njit(cache=True, inline="always")
def regressor_t_dot(Y, d):
    """``Y^T @ d`` for a regressor ``Y`` (as in :func:`regressor_dot`) and a 3-vector ``d``,
    as a 6-tuple."""
    return (Y[0] * d[0] + Y[6] * d[1] + Y[12] * d[2],
            Y[1] * d[0] + Y[7] * d[1] + Y[13] * d[2],
            Y[2] * d[0] + Y[8] * d[1] + Y[14] * d[2],
            Y[3] * d[0] + Y[9] * d[1] + Y[15] * d[2],
            Y[4] * d[0] + Y[10] * d[1] + Y[16] * d[2],
            Y[5] * d[0] + Y[11] * d[1] + Y[17] * d[2])


@njit(cache=True, inline="always")
def write_master(out, state, f, a, xr):
    """A master's outputs ``f_m = f``, ``a_m = a`` into ``out`` and its logged reference
    ``x_r = xr`` into ``state`` (3-tuples or 3-vectors)."""
    put3(out, MASTER_OUT_FM, f)
    put3(out, MASTER_OUT_AM, a)
    put3(state, MASTER_STATE_XR, xr)


@njit(cache=True, inline="always")
def write_slave(out, f, s):
    """A slave's outputs ``f_s = f`` and ``S = s`` into ``out`` (3-tuples or 3-vectors)."""
    put3(out, SLAVE_OUT_FS, f)
    put3(out, SLAVE_OUT_S, s)
