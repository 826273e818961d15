"""``Y_b theta`` by one RNEA and ``Y_b^T z`` by one outward pass (``base_dynamics.py``) equal
the products with the base regressor ``Y_b`` formed column by column.

Every built-in robot and six seeded random chains, 100 random states each, and random
``theta`` (not the arm's own: the master's estimate wanders away from any physical set) and
``z``. Tolerance 1e-12 relative to the largest entry: both sides are sums of the same
float64 terms in another order (the RNEA adds the links' forces before projecting them, the
regressor projects each column), a few 1e-16 of the largest term each, and the largest term
exceeds the result by at most the ratio of the base parameters' spread (``theta`` standard
normal here) times the state's, well under 1e3; a wrong sign or a parameter put at the wrong
entry of the inertia moves the result by O(1).
"""

from __future__ import annotations

import numpy as np

from bilateral.robots.chain import regressor as R
from bilateral.robots.chain.base_dynamics import (
    base_parameters_into, base_regressor_t_into, base_torque_into,
)
from bilateral.robots.chain.kernels import make_work

from .conftest import random_states

TOL = 1e-12


def rel(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - b)) / max(np.max(np.abs(b)), 1e-300))


def _theta_chain(ch):
    n = ch.mass.shape[0]
    return ch._replace(mass=np.zeros(n), h=np.zeros((n, 3)), ibar=np.zeros((n, 3, 3)))


def test_products_equal_those_of_the_formed_base_regressor(oracle):
    arm = oracle.arm
    ch, n = arm.arrays, arm.dof
    cols = np.ascontiguousarray(arm.base.columns, dtype=np.int64)
    b = cols.shape[0]
    ch_theta = _theta_chain(ch)
    rng = np.random.default_rng(37)
    w_reg, w_rnea = make_work(n), make_work(n)
    Yb, tau, g = np.empty((n, b)), np.empty(n), np.empty(b)
    worst_t = worst_g = 0.0
    for q, qd, qdd, _ in random_states(arm, rng, 100):
        theta, z = rng.standard_normal(b), rng.standard_normal(n)
        R.base_regressor_into(q, qd, qdd, ch, cols, w_reg, Yb)
        base_torque_into(q, qd, qdd, theta, cols, ch_theta, w_rnea, tau)
        worst_t = max(worst_t, rel(tau, Yb @ theta + ch.armature * qdd))
        base_regressor_t_into(ch, cols, w_rnea, z, g)
        worst_g = max(worst_g, rel(g, Yb.T @ z))
    assert worst_t < TOL, worst_t
    assert worst_g < TOL, worst_g


def test_the_arms_own_base_parameters_give_its_inverse_dynamics(oracle):
    """``theta`` of the arm (its base parameters): ``Y_b theta + A qdd`` is the RNEA of the
    arm itself, though the scattered inertias are not the arm's (the dependent ones are
    regrouped into the base ones)."""
    arm = oracle.arm
    ch, n = arm.arrays, arm.dof
    cols = np.ascontiguousarray(arm.base.columns, dtype=np.int64)
    ch_theta, work, tau = _theta_chain(ch), make_work(n), np.empty(n)
    worst = 0.0
    for q, qd, qdd, _ in random_states(arm, np.random.default_rng(43), 50):
        base_torque_into(q, qd, qdd, arm.theta, cols, ch_theta, work, tau)
        worst = max(worst, rel(tau, arm.inverse_dynamics(q, qd, qdd)))
    assert worst < 1e-10, worst  # theta itself is a least-squares regrouping (1e-13 .. 1e-11)


def test_scatter_puts_each_base_parameter_at_its_inertia_entry():
    """Column ``10 i + p`` of the standard order (``m, mx, my, mz, Ixx, Ixy, Iyy, Ixz, Iyz,
    Izz``) lands where ``standard_parameters`` reads it back."""
    n = 2
    cols = np.arange(20, dtype=np.int64)
    theta = np.arange(1.0, 21.0)
    ch = _theta_chain(make_chain_arrays(n))
    base_parameters_into(theta, cols, ch)
    assert np.array_equal(R.standard_parameters(ch.mass, ch.h, ch.ibar), theta)
    assert np.array_equal(ch.ibar, np.transpose(ch.ibar, (0, 2, 1)))
    # a sparse set zeroes the rest
    base_parameters_into(np.array([5.0]), np.array([13], dtype=np.int64), ch)
    expect = np.zeros(20)
    expect[13] = 5.0
    assert np.array_equal(R.standard_parameters(ch.mass, ch.h, ch.ibar), expect)


def make_chain_arrays(n):
    from bilateral.robots.chain import builtin_arm

    ch = builtin_arm("planar3r").arrays
    return ch._replace(**{f: getattr(ch, f)[:n] for f in ("jtype", "axis", "prot", "ppos",
                                                          "mass", "h", "ibar", "armature",
                                                          "damping")})
