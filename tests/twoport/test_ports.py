"""Llewellyn's precondition: poles of h11 and h22 on or outside the unit circle."""

import numpy as np
import pytest

from bilateral.compare.scenarios import with_controller
from bilateral.twoport import analyze
from bilateral.twoport.ports import port_poles, precondition_holds, unstable_port_poles

W = np.logspace(0, 3, 30)


@pytest.fixture(scope="module")
def stiff_damping():
    # position-position with K_d = 3000 N s/m on M_n = 1 kg: K_d dt / M_n = 3 > 2, so the
    # slave's sampled PD servo, with the master held still, is unstable (a real pole < -1)
    return analyze(with_controller("paper-fig5", "position-position", overrides=[
        "controllers.position_position.kd=3000"]), w=W)


def test_a_pole_the_frequency_test_cannot_see(stiff_damping):
    an = stiff_damping
    # every frequency passes Llewellyn's inequalities on every axis ...
    assert np.all(an.llewellyn().holds)
    # ... yet h11, h22 have a pole outside the unit circle (one per axis, real, negative:
    # the servo's alternating mode), and the loop is indeed unstable
    bad = an.unstable_port_poles()
    assert bad.size == 3 and np.all(np.abs(bad.imag) < 1e-9) and np.all(bad.real < -1.0)
    assert an.linear.spectral_radius() > 1.0
    rows = {c: v for c, _, v in an.verdicts()}
    assert rows["h11, h22 poles inside the unit circle (Llewellyn's precondition)"] == "fails"
    assert rows["Llewellyn, axis x"] == "fails" and rows["coupled axes (m-DOF)"] == "fails"
    # near the pole h22 grows like 1 / (z - p): |h22| at 1e-6 |p| is ~1000 x that at 1e-3 |p|
    assert not precondition_holds(an.linear.two_port)


def test_the_default_gains_pass_and_the_common_position_is_not_a_pole():
    an = analyze(with_controller("paper-fig5", "position-position"), w=W)
    z = port_poles(an.linear.two_port)
    # the zero dynamics hold the pair's common position (z = 1 on each axis), which no port
    # force depends on: cancelled in H, so not a pole of h11 or h22
    assert np.sum(np.abs(z - 1.0) < 1e-9) == 3
    assert unstable_port_poles(an.linear.two_port).size == 0
    rows = {c: v for c, _, v in an.verdicts()}
    assert rows["h11, h22 poles inside the unit circle (Llewellyn's precondition)"] == "holds"
