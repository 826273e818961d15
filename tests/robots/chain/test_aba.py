"""The articulated-body forward dynamics (``aba.py``) against Pinocchio's ``aba`` and the CRBA.

200 random states per arm, on every built-in robot and six seeded random chains (hinges and
slides about random axes, 3 to 8 joints; ``conftest.py``).

Tolerances:

- Pinocchio: 1e-10 relative to the largest entry, as every oracle test of the chain kernels
  (test_oracles.py: float64 recursions agree to 1e-16 .. 1e-13; a 1 ppm modelling error
  shows at ~1e-6).
- the CRBA path (:func:`~bilateral.robots.chain.kernels.forward_dynamics_into`): 1e-11
  relative. This ABA works in base coordinates, where a link's inertia about the base origin
  carries ``m |p|^2`` on top of its own inertia (the PUMA's fifth link, 0.34 kg at 0.80 m:
  0.22 kg m^2 over its own 1e-3 kg m^2): two to three digits cancel when the articulated
  inertias are formed, so the two paths differ by up to 9e-13 relative on the PUMA (measured:
  8.6e-13; the CRBA path itself agrees with Pinocchio to 5e-15), 2e-13 on the random chains.
  1e-11 keeps a factor of ten over that and still fails for any term of the dynamics a path
  leaves out (gravity, armature, damping, a velocity product: each O(1) of ``qdd`` at these
  states).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from bilateral.robots.chain import builtin_arm
from bilateral.robots.chain import kernels as K
from bilateral.robots.chain.aba import aba_forward_dynamics_into
from bilateral.robots.chain.kernels import make_work

from .conftest import random_states

STATES = 200


def rel(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - b)) / max(np.max(np.abs(b)), 1e-300))


def test_aba_equals_pinocchio_aba_and_the_crba_path(oracle):
    arm, o = oracle.arm, oracle
    ch, n = arm.arrays, arm.dof
    work, out, ref = make_work(n), np.empty(n), np.empty(n)
    worst_pin = worst_crba = 0.0
    for q, qd, _, tau in random_states(arm, np.random.default_rng(23), STATES):
        assert aba_forward_dynamics_into(q, qd, tau, ch, work, out)
        worst_pin = max(worst_pin, rel(out, pin.aba(o.pin, o.pind, q, qd, tau)))
        assert K.forward_dynamics_into(q, qd, tau, ch, make_work(n), ref)
        worst_crba = max(worst_crba, rel(out, ref))
    assert worst_pin < 1e-10, worst_pin
    assert worst_crba < 1e-11, worst_crba


def test_aba_applies_armature_damping_and_gravity(oracle):
    """With armature and damping set on every joint (the files have little or none), the ABA
    still equals ``M^-1 (tau - C qd - g - D qd)`` of the CRBA path, where armature is on
    ``M``'s diagonal: so it enters ``D_i`` the way a rotor inertia must."""
    arm = oracle.arm
    n = arm.dof
    ch = arm.arrays._replace(armature=np.linspace(0.05, 0.3, n), damping=np.linspace(0.5, 2, n))
    work, out, ref = make_work(n), np.empty(n), np.empty(n)
    worst = 0.0
    for q, qd, _, tau in random_states(arm, np.random.default_rng(29), 50):
        assert aba_forward_dynamics_into(q, qd, tau, ch, work, out)
        assert K.forward_dynamics_into(q, qd, tau, ch, make_work(n), ref)
        worst = max(worst, rel(out, ref))
    assert worst < 1e-11, worst


def test_aba_on_the_frames_of_the_state_equals_the_full_path(oracle):
    """``frames=False`` (the loop's path: the link frames of the measurement or of the stage's
    kinematics) is the same arithmetic on the same frames: equal to the bit."""
    arm = oracle.arm
    ch, n = arm.arrays, arm.dof
    w_full, w_once = make_work(n), make_work(n)
    out, out2 = np.empty(n), np.empty(n)
    for q, qd, _, tau in random_states(arm, np.random.default_rng(31), 20):
        assert aba_forward_dynamics_into(q, qd, tau, ch, w_full, out)
        K.link_frames_into(q, ch, w_once)
        assert aba_forward_dynamics_into(q, qd, tau, ch, w_once, out2, False)
        assert np.array_equal(out, out2)


def test_aba_reports_a_joint_without_inertia():
    """A negative armature (only a changed array can get there) makes ``D_i <= 0``: the kernel
    returns False and NaN, as the CRBA path does for a mass matrix that is not positive
    definite."""
    arm = builtin_arm("planar3r")
    ch = arm.arrays._replace(armature=np.full(3, -100.0))
    out = np.empty(3)
    assert not aba_forward_dynamics_into(np.array(arm.home), np.zeros(3), np.zeros(3), ch,
                                         make_work(3), out)
    assert np.all(np.isnan(out))
