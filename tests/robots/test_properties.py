"""Structural properties of the arm's dynamics over many seeded random states.

Property 1: ``M`` (joint space) and ``M_x`` (task space, away from the singularity) are
symmetric positive definite, with eigenvalue bounds measured on a grid and recorded here.
Property 2: ``Mdot - 2C`` is skew-symmetric in joint space and in task space, with ``Mdot``
from a central finite difference along the motion ``q(t) = q + t qd``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bilateral.robots import SINGULARITY_TOL, Planar3R

EPS = np.finfo(float).eps
N_STATES = 300
TASK_MIN_SIN = 0.1  # Task-space properties are checked where |sin q2| >= 0.1.


def _arms():
    rng = np.random.default_rng(424242)
    arms = [Planar3R(), Planar3R(link_model="point")]
    for model in ("rod", "point", "rod"):
        arms.append(
            Planar3R(
                masses=tuple(rng.uniform(0.2, 5.0, 3)),
                lengths=tuple(rng.uniform(0.1, 1.5, 3)),
                link_model=model,
            )
        )
    return arms


ARMS = _arms()
ARM_IDS = ["paper-rod", "paper-point", "random-rod-a", "random-point", "random-rod-b"]


# ------------------------------------------------------------------------------ Property 1

# Extreme eigenvalues of M [kg m^2] and M_x [mixed: kg, kg m, kg m^2] of the paper's arm
# (m = 1, 1, 1 kg; l = 0.8, 0.8, 0.3 m), measured on the grid of _grid() (q1 does not matter: M
# does not depend on q1, and M_x only rotates with it). Both joint-space extremes sit at the
# stretched arm q2 = q3 = 0, which is on the grid (a Nelder-Mead search finds the same values to
# 1e-14). The task-space maximum sits on the boundary |sin q2| = 0.1 (a 0.1-degree q3 grid there
# gives 74.44079 for the rod arm, 1e-5 above the 2-degree grid) and grows like 1/sin^2 q2
# towards the singularity.
RECORDED_BOUNDS = {
    # link_model: (joint min, joint max, task min, task max)
    "rod": (0.008150164955840953, 5.82843765665531, 0.012175260701361958, 74.4401639307664),
    "point": (0.02733093443817664, 8.565194378587393, 0.04398801205979452, 111.00811409396344),
}


def _grid():
    """2-degree grid over (q2, q3), plus the exact task-space boundary |sin q2| = 0.1."""
    g = np.linspace(-math.pi, math.pi, 180, endpoint=False)
    b = math.asin(TASK_MIN_SIN)
    boundary = [b, -b, math.pi - b, b - math.pi]
    q2_task = np.concatenate([g[np.abs(np.sin(g)) >= TASK_MIN_SIN], boundary])
    return g, q2_task


def _extreme_eigs(arm: Planar3R):
    g, q2_task = _grid()
    joint = np.linalg.eigvalsh(np.array([arm.mass_matrix([0.0, a, b]) for a in g for b in g]))
    mx = np.array([arm.task_mass_matrix([0.0, a, b]) for a in q2_task for b in g])
    task = np.linalg.eigvalsh(0.5 * (mx + mx.transpose(0, 2, 1)))
    return joint.min(), joint.max(), task.min(), task.max()


@pytest.mark.parametrize("link_model", ["rod", "point"])
def test_recorded_eigenvalue_bounds(link_model):
    arm = Planar3R(link_model=link_model)
    measured = _extreme_eigs(arm)
    assert all(np.isfinite(measured)) and min(measured) > 0
    # Deterministic grid: only eigvalsh's roundoff (~1e-15 relative) can move these.
    np.testing.assert_allclose(measured, RECORDED_BOUNDS[link_model], rtol=1e-9)


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_joint_mass_matrix_is_symmetric_positive_definite(arm, make_states):
    rng = np.random.default_rng(11)
    eigs = []
    for q, _ in make_states(rng, N_STATES):
        m = arm.mass_matrix(q)
        np.testing.assert_array_equal(m, m.T)  # The kernel writes each off-diagonal once.
        np.linalg.cholesky(m)  # Raises LinAlgError unless positive definite.
        eigs.append(np.linalg.eigvalsh(m))
    eigs = np.array(eigs)
    assert np.all(np.isfinite(eigs)) and eigs.min() > 0
    if arm in ARMS[:2]:
        # Random states cannot beat the true extremes, which the grid misses by <= 1e-5
        # relative (see above): a 1 % margin is only there for other grids' sake.
        lo, hi = RECORDED_BOUNDS[arm.link_model][:2]
        assert lo * 0.99 <= eigs.min() and eigs.max() <= hi * 1.01


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_task_mass_matrix_is_symmetric_positive_definite(arm, make_states):
    rng = np.random.default_rng(12)
    eigs = []
    for q, _ in make_states(rng, N_STATES, min_sin_q2=TASK_MIN_SIN):
        mx = arm.task_mass_matrix(q)
        # J^-T M J^-1 is formed by two matrix products: symmetric up to roundoff.
        assert np.abs(mx - mx.T).max() <= 1e-13 * np.abs(mx).max()
        np.linalg.cholesky(mx)
        eigs.append(np.linalg.eigvalsh(0.5 * (mx + mx.T)))
    eigs = np.array(eigs)
    assert np.all(np.isfinite(eigs)) and eigs.min() > 0
    if arm in ARMS[:2]:
        lo, hi = RECORDED_BOUNDS[arm.link_model][2:]
        assert lo * 0.99 <= eigs.min() and eigs.max() <= hi * 1.01


def test_task_mass_matrix_is_finite_just_above_the_singularity_tolerance():
    """At ``|sin q2| = SINGULARITY_TOL`` (the last allowed point) M_x is still SPD."""
    arm = Planar3R()
    for q2 in (math.asin(SINGULARITY_TOL), -math.asin(SINGULARITY_TOL)):
        mx = arm.task_mass_matrix([0.3, q2, -0.4])
        eig = np.linalg.eigvalsh(0.5 * (mx + mx.T))
        # Grows like 1 / sin^2 q2: about 2500x the value at sin q2 = 1, still finite.
        assert np.all(np.isfinite(eig)) and eig.min() > 0


# ------------------------------------------------------------------------------ Property 2

H = 1e-5  # Time step [s] of the central differences along q + t qd.


def _mdot(fn, q, qd, h):
    return (fn(q + h * qd) - fn(q - h * qd)) / (2.0 * h)


def _joint_fd_tol(arm, q, qd):
    """Bound on |e + e^T| for the central-difference error e of Mdot [kg m^2/s].

    Truncation: |e| <= h^2/6 max|d^3 M/dt^3|; each entry of M is a sum of a4 cos q2,
    a5 cos(q2 + q3), a6 cos q3 (times <= 2), so |d^3 M_ij/dt^3| <= 2 (a4 + a5 + a6) W^3 with
    W = |qd2| + |qd3|. Roundoff: each M entry carries a few eps relative, divided by 2h.
    """
    a = arm.theta
    w = abs(qd[1]) + abs(qd[2])
    trunc = H * H / 6.0 * 2.0 * (a[3] + a[4] + a[5]) * w**3
    roundoff = 10.0 * EPS * np.abs(arm.mass_matrix(q)).max() / H
    return 2.0 * (trunc + roundoff)


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_mdot_minus_2c_is_skew_in_joint_space(arm, make_states):
    rng = np.random.default_rng(21)
    worst = 0.0
    for q, qd in make_states(rng, N_STATES):
        s = _mdot(arm.mass_matrix, q, qd, H) - 2.0 * arm.coriolis_matrix(q, qd)
        residual = np.abs(s + s.T).max()
        tol = _joint_fd_tol(arm, q, qd)
        assert residual <= tol, (q, qd, residual, tol)
        worst = max(worst, residual / tol)
    # Measured: the residual uses at most 56 % of the bound (it is the FD error, not a bug).
    assert worst < 1.0


def test_skewness_rejects_a_non_christoffel_factorisation():
    """``C + u w^T`` with ``w . qd = 0`` gives the same ``C qd`` (so MuJoCo's bias cannot tell)
    but breaks the skew property: this test can tell the Christoffel form from the others."""
    arm = Planar3R()
    rng = np.random.default_rng(22)
    failures = 0
    for _ in range(20):
        q, qd = rng.uniform(-math.pi, math.pi, 3), rng.uniform(-3, 3, 3)
        u, w = rng.normal(size=3), np.cross(qd, rng.normal(size=3))
        c_alt = arm.coriolis_matrix(q, qd) + np.outer(u, w)
        np.testing.assert_allclose(c_alt @ qd, arm.coriolis_matrix(q, qd) @ qd, atol=1e-12)
        s = _mdot(arm.mass_matrix, q, qd, H) - 2.0 * c_alt
        failures += np.abs(s + s.T).max() > _joint_fd_tol(arm, q, qd)
    assert failures == 20


def _task_check(arm, q, qd, c_x):
    """Residual |S + S^T| of S = Mdot_x - 2 C_x, and its tolerance.

    For the central difference D(h) = Mdot_x + c h^2 + O(h^4), so D(2h) - D(h) = 3 c h^2 and
    the error of D(h) is |D(2h) - D(h)| / 3 (Richardson). The residual is at most twice that;
    the tolerance 2 |D(2h) - D(h)| leaves a factor 3 margin. Roundoff: M_x = J^-T M J^-1
    carries ~cond(J) eps relative error, divided by 2h in the difference; 10 eps cond(J) |M_x| / h
    bounds it with margin. (M_x grows like 1/sin^2 q2, so no fixed absolute tolerance fits both
    ends of the sample.)
    """
    d1 = _mdot(arm.task_mass_matrix, q, qd, H)
    d2 = _mdot(arm.task_mass_matrix, q, qd, 2 * H)
    s = d1 - 2.0 * c_x
    roundoff = 10.0 * EPS * np.linalg.cond(arm.jacobian(q)) * np.abs(arm.task_mass_matrix(q)).max()
    tol = 2.0 * np.abs(d2 - d1).max() + roundoff / H
    return np.abs(s + s.T).max(), tol, np.abs(d1).max()


@pytest.mark.parametrize("arm", ARMS, ids=ARM_IDS)
def test_mdot_minus_2c_is_skew_in_task_space(arm, make_states):
    rng = np.random.default_rng(23)
    # |sin q2| >= 0.1 + the largest FD excursion (2h * 3 rad/s), so q +- 2h qd stays away too.
    for q, qd in make_states(rng, N_STATES, min_sin_q2=TASK_MIN_SIN + 1e-4):
        residual, tol, scale = _task_check(arm, q, qd, arm.task_coriolis_matrix(q, qd))
        assert residual <= tol, (q, qd, residual, tol)
        # And small against Mdot_x itself: O(h^2 qd^2) relative, measured <= 1.7e-7.
        assert residual <= 1e-6 * max(scale, 1.0)


def test_task_skewness_rejects_a_coriolis_without_the_jdot_term(make_states):
    """``J^-T C J^-1`` alone (dropping ``- M_x Jdot J^-1``) is not skew-consistent."""
    arm = Planar3R()
    rng = np.random.default_rng(24)
    failures = 0
    for q, qd in make_states(rng, 20, min_sin_q2=0.2):
        ji = np.linalg.inv(arm.jacobian(q))
        naive = ji.T @ arm.coriolis_matrix(q, qd) @ ji
        residual, tol, _ = _task_check(arm, q, qd, naive)
        failures += residual > tol
    assert failures == 20
