"""The nominal model of a chain arm in task space, linear in its base parameters.

``Mhat_x a + Chat_x xd + ghat_x = J^-T (Y_b(q, qd, qdd_r) theta + A qdd_r + D qd)`` with
``qdd_r = J^-1 (a - Jdot qd)`` (the paper notes, point 5, with the chain's regressor): ``Y_b``
the base regressor of :mod:`bilateral.robots.chain.regressor` (rigid bodies, gravity
included), ``A`` the armature and ``D`` the viscous damping of the nominal model, which are
known and not adapted. ``Y_x = J^-T Y_b`` is the task-space regressor; ``Y_x^T r = Y_b^T
J^-1 r``. Neither product forms ``Y_b``: ``Y_b theta`` is one RNEA with the inertias of
``theta`` and ``Y_b^T z`` one outward pass on it (:mod:`bilateral.robots.chain.base_dynamics`).
"""

from __future__ import annotations

from ...robots.chain.jit import kernel
from ...robots.chain.base_dynamics import base_regressor_t_into, base_torque_into
from .linalg import lu_solve_into, lu_solve_t_into


@kernel
def model_torque_into(q, qd, qdd, theta, arm, out):
    """``Y_b(q, qd, qdd) theta + A qdd + D qd`` [N m] into ``out``; ``arm.work_nom`` keeps
    the state for :func:`regressor_t_into`."""
    base_torque_into(q, qd, qdd, theta, arm.cols, arm.ch_theta, arm.work_nom, out)
    ch = arm.ch_nom
    for j in range(q.shape[0]):
        out[j] += ch.damping[j] * qd[j]


@kernel
def task_model_wrench_into(q, qd, a, theta, arm, out):
    """The model's task wrench ``Mhat_x a + Chat_x xd + ghat_x`` [N, N m] for the task
    acceleration ``a`` (``J``'s factors and ``Jdot qd`` from the tick's measurement in
    ``arm``), into ``out``; ``arm.qr`` keeps ``qdd_r``, ``arm.work_nom`` the state of the
    regressor."""
    sc = arm.sc
    for i in range(a.shape[0]):
        sc[6, i] = a[i] - arm.jdqd[i]
    lu_solve_into(arm.LU, arm.perm, sc[6], arm.qr)
    model_torque_into(q, qd, arm.qr, theta, arm, arm.tq)
    lu_solve_t_into(arm.LU, arm.perm, arm.tq, sc[7], out)


@kernel
def regressor_t_into(arm, r, out):
    """``Y_x^T r = Y_b^T J^-1 r`` (``Y_b`` at the state of the last model evaluation) into
    ``out``."""
    sc = arm.sc
    lu_solve_into(arm.LU, arm.perm, r, sc[7])
    base_regressor_t_into(arm.ch_nom, arm.cols, arm.work_nom, sc[7], out)
