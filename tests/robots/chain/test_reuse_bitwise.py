"""The kernels' reuse paths give the numbers of the full paths to the bit.

The dimension-generic loop computes the link frames of a state once and passes them on
(``frames=False``, ``transforms=False``), and evaluates only the base columns of the
regressor; each is the same arithmetic on the same inputs as the full path, so the results
must be equal exactly (``==``, no tolerance), on every built-in robot and on seeded random
chains (revolute and prismatic joints, random axes, 3 to 8 joints).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bilateral.robots.chain import builtin_arm
from bilateral.robots.chain import kernels as K
from bilateral.robots.chain import regressor as R
from bilateral.robots.chain import tasks as T
from bilateral.robots.chain.kernels import make_work

from .conftest import BUILTIN, ORACLE_LABELS, _oracle, random_states


@pytest.fixture(scope="module", params=ORACLE_LABELS)
def arm(request, chain_dir):
    return _oracle(request.param, chain_dir).arm


def _same(a, b):
    assert np.array_equal(a, b), np.max(np.abs(np.asarray(a) - b))


def test_base_columns_alone_equal_the_full_regressor_columns(arm):
    ch, n, cols = arm.arrays, arm.dof, np.ascontiguousarray(arm.base.columns, dtype=np.int64)
    work = make_work(n)
    Y, Yb = np.empty((n, 10 * n)), np.full((n, cols.shape[0]), np.nan)
    for q, qd, qdd, _ in random_states(arm, np.random.default_rng(7), 20):
        R.regressor_into(q, qd, qdd, ch, work, Y)
        R.base_regressor_into(q, qd, qdd, ch, cols, work, Yb)
        _same(Yb, Y[:, cols])


def test_kinematics_from_frames_equal_the_full_path(arm):
    ch, n = arm.arrays, arm.dof
    w_full, w_once = make_work(n), make_work(n)
    pos, pos2, J6, J62 = np.empty(3), np.empty(3), np.empty((6, n)), np.empty((6, n))
    rot, rot2, a6, a62 = np.empty((3, 3)), np.empty((3, 3)), np.empty(6), np.empty(6)
    tmp, x, x2 = np.empty((3, 3)), np.empty(arm.task_dim), np.empty(arm.task_dim)
    Jt, Jt2 = np.empty((arm.task_dim, n)), np.empty((arm.task_dim, n))
    home = np.array(arm.home, dtype=float)
    task, hr, hp = arm.task_code, arm.home_pose.rot, arm.home_pose.pos
    for q, qd, _, _ in random_states(arm, np.random.default_rng(8), 20):
        K.tool_pose_into(q, ch, w_full, rot, pos)
        K.jacobian_into(q, ch, w_full, pos, J6)
        K.jdot_qd_into(q, qd, ch, w_full, a6)
        T.task_position_into(q, home, ch, task, hr, hp, w_full, rot, pos, tmp, x)
        T.task_jacobian_into(q, ch, task, w_full, pos, J6, Jt)
        K.link_frames_into(q, ch, w_once)
        K.tool_pose_into(q, ch, w_once, rot2, pos2, False)
        K.jacobian_into(q, ch, w_once, pos2, J62, False)
        K.jdot_qd_into(q, qd, ch, w_once, a62, False)
        T.task_position_into(q, home, ch, task, hr, hp, w_once, rot2, pos2, tmp, x2, False)
        T.task_jacobian_into(q, ch, task, w_once, pos2, J62, Jt2, False)
        for a, b in ((rot, rot2), (pos, pos2), (J6, J62), (a6, a62), (x, x2), (Jt, Jt2)):
            _same(a, b)


def test_forward_dynamics_on_the_frames_transforms_equals_the_full_path(arm):
    ch, n = arm.arrays, arm.dof
    w_full, w_once = make_work(n), make_work(n)
    out, out2 = np.empty(n), np.empty(n)
    for q, qd, _, tau in random_states(arm, np.random.default_rng(9), 20):
        assert K.forward_dynamics_into(q, qd, tau, ch, w_full, out)
        K.link_frames_into(q, ch, w_once)
        assert K.forward_dynamics_into(q, qd, tau, ch, w_once, out2, False)
        _same(out, out2)


def _general_joint_rotation(P, u, q):
    """``E = (P Rj)^T`` by the general Rodrigues form of ``joint_transforms_into``, term by
    term in its order (pure Python: the reference for the z-axis fast path)."""
    ux, uy, uz = u
    c, s = math.cos(q), math.sin(q)
    t = 1.0 - c
    j = ((c + t * ux * ux, t * ux * uy - s * uz, t * ux * uz + s * uy),
         (t * ux * uy + s * uz, c + t * uy * uy, t * uy * uz - s * ux),
         (t * ux * uz - s * uy, t * uy * uz + s * ux, c + t * uz * uz))
    E = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            E[b, a] = P[a, 0] * j[0][b] + P[a, 1] * j[1][b] + P[a, 2] * j[2][b]
    return E


@pytest.mark.parametrize("label", list(BUILTIN))
def test_z_axis_joint_transform_equals_the_general_form(label):
    # every built-in robot is DH: each revolute joint turns about its frame's z axis, which
    # takes the fast path; it must give the general form's numbers (== compares -0.0 and 0.0
    # as equal: the left-out terms are signed zeros)
    arm = builtin_arm(label)
    ch, n = arm.arrays, arm.dof
    work = make_work(n)
    checked = 0
    for q, _, _, _ in random_states(arm, np.random.default_rng(9), 20):
        K.joint_transforms_into(q, ch, work)
        for i in range(n):
            if ch.jtype[i] == K.REVOLUTE and tuple(ch.axis[i]) == (0.0, 0.0, 1.0):
                _same(work.E[i], _general_joint_rotation(ch.prot[i], ch.axis[i], q[i]))
                checked += 1
    assert checked >= 20 * 3
