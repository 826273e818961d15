"""The planar 3R arm against MuJoCo, an independent implementation of rigid-body dynamics.

MuJoCo computes ``M`` by the composite-rigid-body algorithm and ``qfrc_bias`` by recursive
Newton-Euler from the same link masses, centres of mass and inertias (see :mod:`.mjcf`); the
library uses closed-form base parameters. Agreement to ~1e-14 rules out a wrong formula, a wrong
base parameter or a sign convention; the ``1e-10`` tolerance is the task's bound for terms of
size O(1..100) computed in float64 (roundoff is ~1e-15 relative), so it only fails on a real
difference -- the sensitivity check below shows that a 1 ppm change of one mass already fails.
"""

from __future__ import annotations

import math
import zlib

import mujoco
import numpy as np
import pytest

from bilateral.robots import Planar3R
from bilateral.robots.rollout import rollout

from .mjcf import ROTATION_GRAM, planar3r_mjcf

N_STATES = 200
POINT_IZZ = 1e-3  # Stand-in Izz of the point links in MuJoCo [kg m^2]; removed exactly below.
TOL_DYN = 1e-10  # M [kg m^2] and bias [N m]: roundoff of O(1..100) terms (measured <= 3.4e-13).


def _model(arm: Planar3R, timestep: float = 1e-3) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(
        planar3r_mjcf(arm.masses, arm.lengths, arm.link_model, timestep, POINT_IZZ)
    )


def _arms():
    rng = np.random.default_rng(20240611)
    arms = [("paper-rod", Planar3R()), ("paper-point", Planar3R(link_model="point"))]
    for i in range(4):
        for model in ("rod", "point"):
            arms.append(
                (
                    f"random{i}-{model}",
                    Planar3R(
                        masses=tuple(rng.uniform(0.2, 5.0, 3)),
                        lengths=tuple(rng.uniform(0.1, 1.5, 3)),
                        link_model=model,
                    ),
                )
            )
    return arms


ARMS = _arms()


def _mujoco_m_bias(model, data, q, qd, link_model):
    data.qpos[:] = q
    data.qvel[:] = qd
    mujoco.mj_forward(model, data)
    m = np.zeros((3, 3))
    mujoco.mj_fullM(model, data, m)
    kinetic = float(data.energy[1])
    if link_model == "point":
        # M is linear in the link inertias: M_mujoco = M_point + POINT_IZZ * D (see mjcf.py),
        # and so is the kinetic energy; the bias does not depend on Izz.
        m = m - POINT_IZZ * ROTATION_GRAM
        kinetic -= 0.5 * POINT_IZZ * float(qd @ ROTATION_GRAM @ qd)
    return m, data.qfrc_bias.copy(), kinetic


@pytest.mark.parametrize("link_model", ["rod", "point"])
def test_mjcf_builds_the_arm_and_nothing_else(link_model):
    arm = Planar3R(masses=(1.5, 0.7, 0.4), lengths=(0.9, 0.6, 0.25), link_model=link_model)
    m = _model(arm, timestep=2.5e-4)
    assert (m.nq, m.nv, m.nu, m.ngeom) == (3, 3, 0, 0)
    assert list(m.jnt_type) == [mujoco.mjtJoint.mjJNT_HINGE] * 3
    np.testing.assert_array_equal(m.jnt_axis, np.tile([0.0, 0.0, 1.0], (3, 1)))
    # Each child is placed l_{i-1} along the parent's x axis; hinge angles are relative.
    np.testing.assert_array_equal(m.body_pos[1:, 0], [0.0, arm.lengths[0], arm.lengths[1]])
    np.testing.assert_array_equal(m.body_mass[1:], arm.masses)
    np.testing.assert_array_equal(m.body_ipos[1:, 0], arm.com)
    izz = arm.inertias if link_model == "rod" else np.full(3, POINT_IZZ)
    np.testing.assert_allclose(m.body_inertia[1:, 2], izz, rtol=1e-15, atol=0)
    for field in ("dof_damping", "dof_armature", "dof_frictionloss", "jnt_stiffness"):
        np.testing.assert_array_equal(getattr(m, field), 0.0)
    np.testing.assert_array_equal(m.opt.gravity, 0.0)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert m.opt.timestep == 2.5e-4
    for bit in ("CONTACT", "CONSTRAINT", "LIMIT", "GRAVITY", "SPRING", "DAMPER", "ACTUATION"):
        assert m.opt.disableflags & getattr(mujoco.mjtDisableBit, f"mjDSBL_{bit}")


def test_joint_angles_forward_kinematics_and_jacobian_match_mujoco():
    """MuJoCo's hinge angles are relative, like ``q``: the tip site's pose is ``fk(q)``."""
    rng = np.random.default_rng(1)
    arm = Planar3R(masses=(1.5, 0.7, 0.4), lengths=(0.9, 0.6, 0.25))
    model = _model(arm)
    data = mujoco.MjData(model)
    jacp, jacr = np.zeros((3, 3)), np.zeros((3, 3))
    worst = 0.0
    for _ in range(N_STATES):
        q = rng.uniform(-math.pi, math.pi, 3)
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        mujoco.mj_jacSite(model, data, jacp, jacr, 0)
        pose = arm.forward_kinematics(q)
        xmat = data.site_xmat[0]
        # Wrap the angle difference: fk returns q1 + q2 + q3 unwrapped.
        dphi = math.remainder(pose[2] - math.atan2(xmat[3], xmat[0]), 2 * math.pi)
        err = max(
            np.abs(pose[:2] - data.site_xpos[0, :2]).max(),
            abs(dphi),
            np.abs(arm.jacobian(q) - np.vstack([jacp[:2], jacr[2:]])).max(),
        )
        worst = max(worst, err)
        assert data.site_xpos[0, 2] == 0.0  # The motion stays in the plane.
    # Sums of three O(1) products of sines and cosines: roundoff ~1e-16 (measured 9e-16).
    assert worst < 1e-12


@pytest.mark.parametrize("name,arm", ARMS, ids=[name for name, _ in ARMS])
def test_mass_matrix_and_bias_match_mujoco(name, arm):
    """``M(q)`` vs ``mj_fullM`` and ``C(q, qd) qd`` vs ``qfrc_bias`` (no gravity), 200 states."""
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    model = _model(arm)
    data = mujoco.MjData(model)
    err_m = err_b = err_e = 0.0
    for _ in range(N_STATES):
        q = rng.uniform(-math.pi, math.pi, 3)
        qd = rng.uniform(-5.0, 5.0, 3)
        m_ref, bias_ref, ke_ref = _mujoco_m_bias(model, data, q, qd, arm.link_model)
        err_m = max(err_m, np.abs(arm.mass_matrix(q) - m_ref).max())
        err_b = max(err_b, np.abs(arm.coriolis_matrix(q, qd) @ qd - bias_ref).max())
        # MuJoCo's kinetic energy (energy flag), the sum of the link energies [J].
        err_e = max(err_e, abs(arm.kinetic_energy(q, qd) - ke_ref))
    # Measured over all arms (|M| up to 21 kg m^2, |bias| up to 200 N m): M <= 2.5e-14,
    # bias <= 3.4e-13, energy <= 1.7e-13 -- roundoff, 300x below the tolerance.
    assert err_m < TOL_DYN, err_m
    assert err_b < TOL_DYN, err_b
    assert err_e < TOL_DYN, err_e


def test_comparison_detects_a_one_ppm_mass_change():
    """The reference is sharp: MuJoCo with ``m3`` larger by 1 ppm differs by >> TOL_DYN."""
    arm = Planar3R()
    wrong = Planar3R(masses=(1.0, 1.0, 1.0 + 1e-6))
    model = _model(wrong)
    data = mujoco.MjData(model)
    q, qd = np.array([0.3, 1.4, -0.9]), np.array([1.0, -2.0, 3.0])
    m_ref, bias_ref, _ = _mujoco_m_bias(model, data, q, qd, "rod")
    assert np.abs(arm.mass_matrix(q) - m_ref).max() > 100 * TOL_DYN
    assert np.abs(arm.coriolis_matrix(q, qd) @ qd - bias_ref).max() > 100 * TOL_DYN


def _torques(arm: Planar3R, n: int, dt: float, phase: float) -> np.ndarray:
    """Smooth sinusoidal joint torques [N m] sampled at ``k dt`` (then held over each step).

    Amplitudes scale with the arm's inertia (``2 rad/s^2`` times the diagonal of ``M(home)``),
    so that every arm moves by one to several radians per joint in 2 s.
    """
    t = np.arange(n) * dt
    amp = 2.0 * np.diag(arm.mass_matrix(arm.home))
    freq = np.array([0.5, 0.8, 1.3])
    return amp * np.sin(2 * np.pi * freq * t[:, None] + phase + np.array([0.0, 1.0, 2.0]))


ROLLOUT_ARMS = [a for a in ARMS if a[1].link_model == "rod"][:3]


@pytest.mark.parametrize("dt", [1e-3, 1e-2])
@pytest.mark.parametrize("name,arm", ROLLOUT_ARMS, ids=[name for name, _ in ROLLOUT_ARMS])
def test_open_loop_rollout_matches_mujoco_rk4(name, arm, dt):
    """2 s under the same zero-order-hold torques: ``rollout`` and MuJoCo's RK4 agree to 1e-9.

    Both integrate the same ODE with the classic 4-stage RK4 at the same step, so their
    truncation errors are identical and cancel; only roundoff differs (~1e-16 per step), which
    the steps and the trajectory's sensitivity amplify to ~1e-13 (measured <= 2.9e-13 over the
    three arms, with joint speeds up to 22 rad/s). So the agreement does not depend on ``dt``
    and no small step is needed. The two steps make the test sharp: RK4's own truncation error
    (vs 20 substeps) is 1e-9 .. 5e-8 at 1 ms and 1e-5 .. 5e-4 at 10 ms, so a different scheme,
    torque hold or dynamics could not agree to 1e-9 at 10 ms.
    """
    duration = 2.0
    n = int(round(duration / dt))
    rng = np.random.default_rng(3)
    q0 = arm.home + rng.uniform(-0.3, 0.3, 3)
    qd0 = rng.uniform(-1.0, 1.0, 3)
    tau = _torques(arm, n, dt, phase=rng.uniform(0, 2 * np.pi))
    ours = rollout(arm, q0, qd0, tau, dt)

    model = _model(arm, timestep=dt)
    data = mujoco.MjData(model)
    data.qpos[:] = q0
    data.qvel[:] = qd0
    for k in range(n):
        data.qfrc_applied[:] = tau[k]
        mujoco.mj_step(model, data)
    assert data.time == pytest.approx(duration, abs=1e-9)
    moved = np.abs(ours[-1, :3] - q0).max()
    assert moved > 0.5  # The test is not vacuous: the arm moved by more than 0.5 rad.
    np.testing.assert_allclose(ours[-1, :3], data.qpos, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ours[-1, 3:], data.qvel, rtol=0, atol=1e-9)
