"""Task spaces of a serial chain: coordinates, Jacobians and ``Jdot qd`` (compiled).

Three task spaces, chosen per arm (``TASKS``):

``"position"`` (3)
    The tool origin ``p`` [m] in the base frame; rows 0-2 of the geometric Jacobian.
``"planar"`` (3)
    ``(p_x, p_y, psi)`` [m, m, rad] for an arm moving in the base ``x``-``y`` plane (every
    revolute axis along ``+-z``, every prismatic axis in the plane; checked when the arm is
    built): rows 0, 1 and 5 of the geometric Jacobian. ``psi`` is the tool's angle about ``z``,
    kept continuous: ``psi - psi_home = sum_i s_i (q_i - q_home,i)`` over the revolute joints,
    ``s_i = +-1`` the sign of their axis along ``z``. That is exact for a planar arm and equals
    the paper's ``phi = q1 + q2 + q3``.
``"pose"`` (6)
    ``(p, omega)``: the full geometric Jacobian (tool-origin velocity and angular velocity, both
    in the base frame). The task coordinates relative to the home pose are
    ``x = (p - p_home, log(R R_home^T))``, the rotation vector taking the home orientation to
    the current one, in the base frame. The orientation error towards a desired ``R_d`` is
    ``e_o = log(R_d R^T)`` (vee of the matrix logarithm; :func:`orientation_error_into`), the
    base-frame rotation vector from ``R`` to ``R_d``: ``|e_o|`` is the angle [rad] between
    them, in ``[0, pi]``, and ``e_o ~ omega dt`` to first order, so it pairs with the
    Jacobian's angular rows. Its time derivative is ``omega_d - omega`` only to first order
    in ``|e_o|`` (the exact map is the inverse of the left Jacobian of SO(3)); a controller
    that needs exactness should say so.
``"x"`` (1)
    The tool origin's ``p_x`` [m] alone: row 0 of the geometric Jacobian. The task of a
    one-joint axis along ``x`` (the 1-DOF mass-damper, :mod:`bilateral.robots.mass_damper`).
"""

from __future__ import annotations

import math

from .jit import kernel
from .kernels import REVOLUTE, _world_axis, jacobian_into, jdot_qd_into, tool_pose_into

TASKS = {"position": 0, "planar": 1, "pose": 2, "x": 3}
"""Task-space name to the code the kernels take."""
TASK_DIMENSIONS = {"position": 3, "planar": 3, "pose": 6, "x": 1}
_PLANAR_ROWS = (0, 1, 5)


@kernel(inline="always")
def task_jacobian_into(q, ch, task, work, pos, J6, out, frames=True):
    """Task Jacobian, shape (3, n), (6, n) or (1, n); ``J6`` (6, n) receives the geometric
    one (``frames=False``: ``work`` already holds the link frames at ``q``, as for
    :func:`task_jdot_qd_into` and :func:`task_position_into`)."""
    jacobian_into(q, ch, work, pos, J6, frames)
    n = q.shape[0]
    for i in range(n):
        if task == 3:
            out[0, i] = J6[0, i]
        elif task == 0:
            out[0, i], out[1, i], out[2, i] = J6[0, i], J6[1, i], J6[2, i]
        elif task == 1:
            out[0, i], out[1, i], out[2, i] = J6[0, i], J6[1, i], J6[5, i]
        else:
            for a in range(6):
                out[a, i] = J6[a, i]


@kernel(inline="always")
def task_jdot_qd_into(q, qd, ch, task, work, a6, out, frames=True):
    """Task ``Jdot qd``, shape (3,), (6,) or (1,); ``a6`` (6,) receives the full one."""
    jdot_qd_into(q, qd, ch, work, a6, frames)
    if task == 3:
        out[0] = a6[0]
    elif task == 0:
        out[0], out[1], out[2] = a6[0], a6[1], a6[2]
    elif task == 1:
        out[0], out[1], out[2] = a6[0], a6[1], a6[5]
    else:
        for a in range(6):
            out[a] = a6[a]


@kernel(inline="always")
def rotation_log_into(R, out):
    """Rotation vector ``vee(log R)`` [rad] of a rotation matrix, angle in ``[0, pi]``."""
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    c = min(1.0, max(-1.0, c))
    x = 0.5 * (R[2, 1] - R[1, 2])
    y = 0.5 * (R[0, 2] - R[2, 0])
    z = 0.5 * (R[1, 0] - R[0, 1])
    s = math.sqrt(x * x + y * y + z * z)  # = sin(th)
    th = math.atan2(s, c)  # accurate at small angles, where acos(c) loses half the digits
    if th < 1e-6:
        k = 1.0 + th * th / 6.0  # th / sin th
        out[0], out[1], out[2] = k * x, k * y, k * z
    elif th < math.pi - 1e-6:
        k = th / s
        out[0], out[1], out[2] = k * x, k * y, k * z
    else:
        # near pi: the axis from the symmetric part, R + R^T = 2 (cos th I + (1 - cos th) u u^T)
        d0 = (R[0, 0] - c) / (1.0 - c)
        d1 = (R[1, 1] - c) / (1.0 - c)
        d2 = (R[2, 2] - c) / (1.0 - c)
        if d0 >= d1 and d0 >= d2:
            u0 = math.sqrt(max(d0, 0.0))
            u1 = (R[0, 1] + R[1, 0]) / (2.0 * (1.0 - c) * u0)
            u2 = (R[0, 2] + R[2, 0]) / (2.0 * (1.0 - c) * u0)
        elif d1 >= d2:
            u1 = math.sqrt(max(d1, 0.0))
            u0 = (R[0, 1] + R[1, 0]) / (2.0 * (1.0 - c) * u1)
            u2 = (R[1, 2] + R[2, 1]) / (2.0 * (1.0 - c) * u1)
        else:
            u2 = math.sqrt(max(d2, 0.0))
            u0 = (R[0, 2] + R[2, 0]) / (2.0 * (1.0 - c) * u2)
            u1 = (R[1, 2] + R[2, 1]) / (2.0 * (1.0 - c) * u2)
        if u0 * x + u1 * y + u2 * z < 0.0:  # the sign the antisymmetric part still carries
            u0, u1, u2 = -u0, -u1, -u2
        out[0], out[1], out[2] = th * u0, th * u1, th * u2


@kernel(inline="always")
def relative_rotation_into(A, B, out):
    """``out = A B^T`` for 3x3 rotations."""
    for a in range(3):
        for b in range(3):
            out[a, b] = A[a, 0] * B[b, 0] + A[a, 1] * B[b, 1] + A[a, 2] * B[b, 2]


@kernel
def orientation_error_into(R, R_d, tmp, out):
    """Orientation error ``e_o = vee(log(R_d R^T))`` [rad], base frame, shape (3,).

    ``tmp`` (3, 3) is scratch. ``|e_o|`` is the angle between ``R`` and ``R_d``.
    """
    relative_rotation_into(R_d, R, tmp)
    rotation_log_into(tmp, out)


@kernel(inline="always")
def task_position_into(q, q_home, ch, task, R_home, p_home, work, rot, pos, tmp, out,
                       frames=True):
    """Task coordinates relative to the home pose (see the module docstring), (3,), (6,) or
    (1,).

    ``rot`` (3, 3) and ``pos`` (3,) receive the tool pose; ``tmp`` (3, 3) is scratch.
    """
    tool_pose_into(q, ch, work, rot, pos, frames)
    if task == 3:
        out[0] = pos[0] - p_home[0]
    elif task == 0:
        for a in range(3):
            out[a] = pos[a] - p_home[a]
    elif task == 1:
        out[0] = pos[0] - p_home[0]
        out[1] = pos[1] - p_home[1]
        s = 0.0
        for i in range(q.shape[0]):
            if ch.jtype[i] == REVOLUTE:
                sz = _world_axis(work, ch, i)[2]
                s += (1.0 if sz > 0.0 else -1.0) * (q[i] - q_home[i])
        out[2] = s
    else:
        for a in range(3):
            out[a] = pos[a] - p_home[a]
        relative_rotation_into(rot, R_home, tmp)
        rotation_log_into(tmp, out[3:])
