"""The open-loop RK4 ``rollout``: conserved quantities, convergence order, hold semantics.

Reference: ``scipy.integrate.solve_ivp`` with DOP853 at ``rtol = atol = 1e-12``, restarted at
every hold interval so that the torque is smooth within each call.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bilateral.robots import Planar3R
from bilateral.robots.rollout import rollout

Q0 = np.array([0.3, 1.4, -0.9])  # The paper's home [rad].
DURATION = 2.0  # [s]


# ------------------------------------------------------------------- conserved quantities


def _free_motion_drift(arm, qd0, dt):
    """Largest relative drift over 2 s of free motion of the kinetic energy and of ``p1``.

    With no torque both are conserved: the energy (no potential, no dissipation), and the
    momentum conjugate to ``q1``, ``p1 = (M qd)_1``, because ``M`` does not depend on ``q1``
    (the total angular momentum about the base). RK4 conserves neither exactly.
    """
    n = int(round(DURATION / dt))
    states = rollout(arm, Q0, qd0, np.zeros((n, 3)), dt)
    energy = np.array([arm.kinetic_energy(s[:3], s[3:]) for s in states])
    p1 = np.array([(arm.mass_matrix(s[:3]) @ s[3:])[0] for s in states])
    return (
        np.abs(energy - energy[0]).max() / energy[0],
        np.abs(p1 - p1[0]).max() / abs(p1[0]),
    )


@pytest.mark.parametrize("link_model", ["rod", "point"])
def test_free_motion_conserves_energy_and_momentum_to_fourth_order(link_model):
    arm = Planar3R(link_model=link_model)
    qd0 = np.array([1.0, -1.5, 2.0])  # [rad/s]; the joints sweep 2.4, 3.4 and 5.7 rad in 2 s.
    dts = (0.01, 0.005, 0.0025)
    drifts = np.array([_free_motion_drift(arm, qd0, dt) for dt in dts])
    for dt, (energy, p1) in zip(dts, drifts):
        # RK4's local error is O(dt^5), so the drift over a fixed time is C dt^4; measured
        # C = 14 (rod) and 7 (point) in s^-4 for both quantities: 30 dt^4 bounds it with margin.
        assert energy < 30.0 * dt**4 and p1 < 30.0 * dt**4, (dt, energy, p1)
    # Halving dt divides the drift by 2^4 = 16 (1 + O(dt)): measured 15.5 and 15.8 for the
    # energy, 16.1 and 16.0 for p1. The band [13, 19] rejects order 3 (8) and order 5 (32).
    ratios = drifts[:-1] / drifts[1:]
    assert np.all((13.0 < ratios) & (ratios < 19.0)), ratios


# --------------------------------------------------------------------- convergence order

HOLD = 0.25  # Torque hold interval [s]; 8 intervals over 2 s.


def _schedule():
    t = np.arange(int(DURATION / HOLD)) * HOLD
    w = 2 * np.pi * 0.5
    return np.stack([1.0 * np.sin(w * t), 0.5 * np.cos(w * t), 0.05 * np.sin(w * t + 1.0)], 1)


def _reference(arm, q0, qd0, tau, rtol):
    y = np.concatenate([q0, qd0])
    for u in tau:
        sol = solve_ivp(
            lambda _t, y, u=u: np.concatenate([y[3:], arm.forward_dynamics(y[:3], y[3:], u)]),
            (0.0, HOLD),
            y,
            method="DOP853",
            rtol=rtol,
            atol=rtol,
        )
        assert sol.success
        y = sol.y[:, -1]
    return y


def test_rk4_converges_with_order_four_against_a_tight_dop853_reference():
    arm = Planar3R()
    qd0 = np.array([0.5, -0.5, 0.5])
    tau = _schedule()
    ref = _reference(arm, Q0, qd0, tau, 1e-12)
    # The reference's own error: the change from rtol 1e-12 to 1e-13 (measured 1.4e-13).
    ref_err = np.abs(ref - _reference(arm, Q0, qd0, tau, 1e-13)).max()

    substeps = (32, 64, 128)  # RK4 steps h = 7.8, 3.9, 2.0 ms within each 0.25 s hold.
    errors = np.array(
        [np.abs(rollout(arm, Q0, qd0, tau, HOLD, substeps=s)[-1] - ref).max() for s in substeps]
    )
    # Measured 1.6e-7, 9.8e-9, 6.0e-10: even the smallest is >1000x the reference error, so the
    # reference does not bias the ratios by more than 0.1 %.
    assert errors.min() > 1000 * ref_err, (errors, ref_err)
    # Global error C h^4 (1 + O(h)): halving h gives 16 (1 + O(h)); measured 16.7 and 16.3,
    # approaching 16 from above. [14, 19] is order 3.8 .. 4.25, and excludes 8 and 32.
    ratios = errors[:-1] / errors[1:]
    assert np.all((14.0 < ratios) & (ratios < 19.0)), ratios


# --------------------------------------------------------------------------- hold semantics


def test_substeps_equal_a_finer_step_with_the_torque_repeated():
    """``substeps = k`` at ``dt`` is, bit for bit, step ``dt / k`` with each torque held k times."""
    arm = Planar3R()
    tau = _schedule()
    coarse = rollout(arm, Q0, [0.5, -0.5, 0.5], tau, HOLD, substeps=8)
    fine = rollout(arm, Q0, [0.5, -0.5, 0.5], np.repeat(tau, 8, axis=0), HOLD / 8)
    np.testing.assert_array_equal(coarse, fine[::8])


def test_rollout_shape_initial_row_and_determinism():
    arm = Planar3R()
    rng = np.random.default_rng(5)
    tau = rng.uniform(-1, 1, (50, 3))
    qd0 = rng.uniform(-1, 1, 3)
    a = rollout(arm, Q0, qd0, tau, 1e-3, substeps=2)
    b = rollout(arm, list(Q0), list(qd0), tau.tolist(), 1e-3, substeps=2)
    assert a.shape == (51, 6)
    np.testing.assert_array_equal(a[0], np.concatenate([Q0, qd0]))
    np.testing.assert_array_equal(a, b)  # Same inputs: bit-identical trace.
    assert rollout(arm, Q0, qd0, np.zeros((0, 3)), 1e-3).shape == (1, 6)


def test_torque_is_held_over_each_step():
    """A torque applied only in the first step changes the state from step 1 on, not before."""
    arm = Planar3R()
    tau = np.zeros((3, 3))
    tau[0] = (1.0, 0.0, 0.0)
    states = rollout(arm, Q0, np.zeros(3), tau, 1e-2)
    np.testing.assert_array_equal(states[0], np.concatenate([Q0, np.zeros(3)]))
    assert np.abs(states[1, 3:]).max() > 0
    # After the pulse the arm coasts: its energy is constant to RK4's accuracy (dt^4 ~ 1e-8).
    e1, e3 = (arm.kinetic_energy(s[:3], s[3:]) for s in (states[1], states[3]))
    assert e3 == pytest.approx(e1, rel=1e-8)
