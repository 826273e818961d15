"""Kinematics against finite differences, inverse kinematics, regressors and the task maps.

The dynamics itself (``M``, ``C``) is checked against MuJoCo in ``test_mujoco_reference.py``;
here the derived quantities are checked against those: the regressors, the task-space
quantities built from ``J``, and the task-space forward dynamics.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bilateral.robots import Planar3R

EPS = np.finfo(float).eps
N_STATES = 200


def _arms():
    rng = np.random.default_rng(777)
    arms = [Planar3R(), Planar3R(link_model="point")]
    for model in ("rod", "point"):
        arms.append(
            Planar3R(
                masses=tuple(rng.uniform(0.2, 5.0, 3)),
                lengths=tuple(rng.uniform(0.1, 1.5, 3)),
                link_model=model,
            )
        )
    return arms


ARMS = _arms()
ARM_IDS = ["paper-rod", "paper-point", "random-rod", "random-point"]


# ----------------------------------------------------------------- Jacobian and its derivative

H = 1e-5  # Finite-difference step [rad] or [s].


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_jacobian_matches_central_differences_of_forward_kinematics(arm, make_states):
    rng = np.random.default_rng(31)
    reach = sum(arm.lengths)
    # Central difference: truncation h^2/6 |d^3 fk/dq^3| <= h^2/6 (l1 + l2 + l3) [m], and
    # roundoff ~ a few eps |fk| / h with |fk| <= l1 + l2 + l3 (and |phi| <= 3 pi).
    tol = H * H / 6.0 * reach + 10.0 * EPS * max(reach, 3 * math.pi) / H
    for q, _ in make_states(rng, N_STATES):
        fd = np.column_stack(
            [
                (arm.forward_kinematics(q + H * e) - arm.forward_kinematics(q - H * e)) / (2 * H)
                for e in np.eye(3)
            ]
        )
        np.testing.assert_allclose(arm.jacobian(q), fd, rtol=0, atol=tol)


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_jacobian_dot_matches_central_differences_along_the_motion(arm, make_states):
    rng = np.random.default_rng(32)
    reach = sum(arm.lengths)
    for q, qd in make_states(rng, N_STATES):
        fd = (arm.jacobian(q + H * qd) - arm.jacobian(q - H * qd)) / (2 * H)
        # Entries are sums of l_i cos/sin of angles turning at <= W = sum |qd_i|, so
        # |d^3 J/dt^3| <= (l1 + l2 + l3) W^3; roundoff a few eps |J| / h.
        w = np.abs(qd).sum()
        tol = H * H / 6.0 * reach * w**3 + 10.0 * EPS * reach / H
        np.testing.assert_allclose(arm.jacobian_dot(q, qd), fd, rtol=0, atol=tol)


# ------------------------------------------------------------------------ inverse kinematics

# acos has condition 1/|sin q2|: with |sin q2| >= 0.05 the roundoff of c2 (~1e-15) becomes
# ~2e-14 in q2 and q1, q3 (measured <= 9e-15 over the four arms); 1e-10 rad is a wide margin
# that a wrong branch or formula (errors of O(0.1) rad) cannot meet.
IK_TOL = 1e-10


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_inverse_kinematics_roundtrip_for_both_elbows(arm, make_states):
    rng = np.random.default_rng(33)
    for q, _ in make_states(rng, N_STATES, min_sin_q2=0.05):
        pose = arm.forward_kinematics(q)
        elbow = "up" if math.sin(q[1]) > 0 else "down"
        q_back = arm.inverse_kinematics(pose, elbow)
        # Same configuration modulo 2 pi, joint by joint.
        wrapped = [math.remainder(a - b, 2 * math.pi) for a, b in zip(q_back, q)]
        assert np.abs(wrapped).max() < IK_TOL, (q, q_back)
        # The other elbow reaches the same pose with the mirrored elbow angle.
        other = arm.inverse_kinematics(pose, "down" if elbow == "up" else "up")
        np.testing.assert_allclose(arm.forward_kinematics(other), pose, rtol=0, atol=IK_TOL)
        assert math.copysign(1.0, other[1]) != math.copysign(1.0, q_back[1])
        assert other[1] == pytest.approx(-q_back[1], abs=IK_TOL)


def test_inverse_kinematics_of_the_paper_home_pose():
    arm = Planar3R()
    up = arm.inverse_kinematics(arm.x_home, "up")
    np.testing.assert_allclose(up, arm.home, rtol=0, atol=IK_TOL)  # home has q2 = 1.4 > 0
    down = arm.inverse_kinematics(arm.x_home, "down")
    assert down[1] == pytest.approx(-1.4, abs=IK_TOL)
    np.testing.assert_array_equal(arm.task_position(arm.home), np.zeros(3))
    np.testing.assert_array_equal(arm.x_home, arm.forward_kinematics(arm.home))


# ------------------------------------------------------------------------------- regressors

# Y theta and M qdd + C qd are sums of ~20 products of O(1..100) terms: roundoff of a few eps
# relative to the size of the terms (measured <= 3e-15); tolerance 1e-12 relative.
REL = 1e-12


def _scale(*terms):
    return max(1.0, *(np.abs(t).max() for t in terms))


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_joint_regressor_gives_inverse_dynamics(arm, make_states):
    rng = np.random.default_rng(41)
    for q, qd in make_states(rng, N_STATES):
        qdd, qd_r = rng.uniform(-10, 10, 3), rng.uniform(-3, 3, 3)
        m, c = arm.mass_matrix(q), arm.coriolis_matrix(q, qd)
        plain = m @ qdd + c @ qd
        y = arm.regressor(q, qd, qdd)
        np.testing.assert_allclose(y @ arm.theta, plain, rtol=0, atol=REL * _scale(m @ qdd, c @ qd))
        # Slotine-Li form: C is evaluated at the actual qd and multiplies the reference qd_r.
        slotine = m @ qdd + c @ qd_r
        y_r = arm.regressor(q, qd, qdd, qd_r=qd_r)
        np.testing.assert_allclose(
            y_r @ arm.theta, slotine, rtol=0, atol=REL * _scale(m @ qdd, c @ qd_r)
        )


def test_joint_regressor_does_not_depend_on_the_arm(make_states):
    """The regressor is a function of the motion only: one Y serves every arm's theta."""
    rng = np.random.default_rng(42)
    for q, qd in make_states(rng, 50):
        qdd = rng.uniform(-10, 10, 3)
        y = ARMS[0].regressor(q, qd, qdd)
        for arm in ARMS[1:]:
            np.testing.assert_array_equal(arm.regressor(q, qd, qdd), y)
            tau = arm.mass_matrix(q) @ qdd + arm.coriolis_matrix(q, qd) @ qd
            np.testing.assert_allclose(y @ arm.theta, tau, rtol=0, atol=REL * _scale(tau, y))


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_task_regressor_gives_task_inverse_dynamics(arm, make_states):
    rng = np.random.default_rng(43)
    for q, qd in make_states(rng, N_STATES, min_sin_q2=0.1):
        a, v = rng.uniform(-5, 5, 3), rng.uniform(-2, 2, 3)
        mx, cx = arm.task_mass_matrix(q), arm.task_coriolis_matrix(q, qd)
        xd = arm.joint_to_task_velocity(q, qd)
        # Both sides go through J^-1 (cond(J) up to 120 in this sample), so a few eps cond(J)
        # relative to the terms (measured <= 6e-15); tolerance 1e-11 relative.
        np.testing.assert_allclose(
            arm.task_regressor(q, qd, a) @ arm.theta,
            mx @ a + cx @ xd,
            rtol=0,
            atol=1e-11 * _scale(mx @ a, cx @ xd),
        )
        np.testing.assert_allclose(
            arm.task_regressor(q, qd, a, v=v) @ arm.theta,
            mx @ a + cx @ v,
            rtol=0,
            atol=1e-11 * _scale(mx @ a, cx @ v),
        )


# --------------------------------------------------------------------- task-space dynamics


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_joint_forward_dynamics_inverts_inverse_dynamics(arm, make_states):
    rng = np.random.default_rng(51)
    for q, qd in make_states(rng, N_STATES):
        tau = rng.uniform(-5, 5, 3)
        qdd = arm.forward_dynamics(q, qd, tau)
        m, c = arm.mass_matrix(q), arm.coriolis_matrix(q, qd)
        # Cholesky solve: backward stable, residual ~ eps |M| |qdd|.
        np.testing.assert_allclose(
            m @ qdd + c @ qd, tau, rtol=0, atol=1e-12 * _scale(m @ qdd, c @ qd, tau)
        )


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_task_forward_dynamics_satisfies_task_equation_of_motion(arm, make_states):
    """``M_x xdd + C_x xd = f`` with ``xd = J qd`` (the definition of ``M_x`` and ``C_x``)."""
    rng = np.random.default_rng(52)
    for q, qd in make_states(rng, N_STATES, min_sin_q2=0.1):
        f = rng.uniform(-5, 5, 3)
        xdd = arm.task_forward_dynamics(q, qd, f)
        mx, cx = arm.task_mass_matrix(q), arm.task_coriolis_matrix(q, qd)
        xd = arm.joint_to_task_velocity(q, qd)
        # Goes through J^-T, M^-1 and J and back through M_x, C_x: the residual is a few eps
        # times cond(J)^2 cond(M) at worst (~1e-9 relative); measured <= 2.2e-14.
        np.testing.assert_allclose(
            mx @ xdd + cx @ xd, f, rtol=0, atol=1e-9 * _scale(mx @ xdd, cx @ xd, f)
        )


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_velocity_and_force_maps_are_inverse_and_power_consistent(arm, make_states):
    rng = np.random.default_rng(53)
    for q, qd in make_states(rng, N_STATES, min_sin_q2=0.1):
        xd = arm.joint_to_task_velocity(q, qd)
        np.testing.assert_array_equal(xd, arm.jacobian(q) @ qd)
        np.testing.assert_allclose(arm.task_to_joint_velocity(q, xd), qd, rtol=0, atol=1e-12)
        f = rng.uniform(-5, 5, 3)
        tau = arm.task_force_to_joint_torque(q, f)
        np.testing.assert_allclose(arm.joint_torque_to_task_force(q, tau), f, rtol=0, atol=1e-12)
        # Power is the same in both spaces: f . xd = tau . qd [W].
        assert float(f @ xd) == pytest.approx(float(tau @ qd), abs=1e-12 * _scale(f, xd, tau, qd))


def test_kinetic_energy_is_the_same_in_joint_and_task_space(make_states):
    arm = Planar3R()
    rng = np.random.default_rng(54)
    for q, qd in make_states(rng, 50, min_sin_q2=0.1):
        xd = arm.joint_to_task_velocity(q, qd)
        ke_task = 0.5 * float(xd @ arm.task_mass_matrix(q) @ xd)
        assert arm.kinetic_energy(q, qd) == pytest.approx(ke_task, rel=1e-11)


def test_with_masses_changes_only_the_masses():
    arm = Planar3R(lengths=(0.7, 0.5, 0.2), link_model="point", home=(0.1, -1.0, 0.4))
    heavy = arm.with_masses((2.0, 3.0, 4.0))
    assert heavy == Planar3R((2.0, 3.0, 4.0), (0.7, 0.5, 0.2), "point", (0.1, -1.0, 0.4))
    np.testing.assert_array_equal(
        heavy.theta, Planar3R((2, 3, 4), arm.lengths, "point", arm.home).theta
    )
