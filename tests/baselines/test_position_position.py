"""Position-position coupling against the closed form of two masses joined by a spring-damper."""

import numpy as np
import pytest

from bilateral import simulate
from bilateral.scenario import validate_scenario

KP, KD = 50.0, 10.0  # [N/m], [N s/m]: the relative mode m edd + 2 KD ed + 2 KP e = 0 with
OMEGA = 10.0         # m = M_n = 1 kg has omega = sqrt(2 KP) = 10 rad/s, zeta = KD / omega = 1


def _free_pair(dt, compensation="inverse-dynamics", mass_error=0.0):
    """Exact (or scaled) models, no operator or environment force, slave started off the
    master; both at rest."""
    return validate_scenario({
        "simulation": {"duration": 2.0, "dt": dt},
        "master": {"mass_error": mass_error},
        "slave": {"q0": [0.35, 1.35, -0.85], "mass_error": mass_error},
        "interaction": {"alpha_m": 0.0, "alpha_s": 0.0, "alpha_0": {"amplitude": 0.0}},
        "controllers": {"kind": "position-position", "position_position": {
            "kp": KP, "kd": KD, "b_m": 0.0, "b_s": 0.0, "compensation": compensation}}})


@pytest.fixture(scope="module")
def runs():
    return {dt: simulate(_free_pair(dt)) for dt in (1e-3, 5e-4)}


def test_error_follows_the_critically_damped_closed_form(runs):
    dev = {}
    for dt, tr in runs.items():
        assert tr.status == "ok"
        e = tr["xs"] - tr["xm"]
        closed = np.outer((1.0 + OMEGA * tr.t) * np.exp(-OMEGA * tr.t), e[0])
        dev[dt] = np.abs(e - closed).max()
    e0 = np.abs((runs[1e-3]["xs"] - runs[1e-3]["xm"])[0]).max()
    # In continuous time the closed form is exact. The loop holds the commands over dt and the
    # master differentiates the received x_s backwards (half a tick late): O(dt) deviations,
    # measured 0.22 % of the initial offset at 1 ms. Bound 1 % and require first order.
    assert dev[1e-3] < 0.01 * e0
    assert 1.8 < dev[1e-3] / dev[5e-4] < 2.2


def test_midpoint_stays_put(runs):
    # Equal masses and equal and opposite coupling forces: the midpoint does not accelerate.
    # The master's velocity estimate is half a tick late, so the two forces differ by O(dt):
    # measured 6.5e-5 m of drift at 1 ms against a 0.05 m offset; first order in dt.
    drift = {}
    for dt, tr in runs.items():
        mid = 0.5 * (tr["xm"] + tr["xs"])
        drift[dt] = np.abs(mid - mid[0]).max()
    assert drift[1e-3] < 0.005 * 0.05
    assert 1.8 < drift[1e-3] / drift[5e-4] < 2.2


# slow: the coupling without compensation is a mode, a loop only this check compiles; the
# default suite runs position-position with its model (above and in the comparisons)
@pytest.mark.slow
def test_uncompensated_coupling_is_passive():
    """With no model (``compensation = "none"``) the PD coupling is passive (Property 2):
    kinetic energy plus coupling-spring energy never grows."""
    from bilateral.simulate import build_arm

    sc = _free_pair(1e-3, "none", mass_error=0.3).replace(**{
        "controllers.position_position.kp": 5.0, "controllers.position_position.kd": 0.5})
    tr = simulate(sc)
    assert tr.status == "ok"
    arm_m, arm_s = build_arm(sc.master).true, build_arm(sc.slave).true
    e = tr["xs"] - tr["xm"]
    v = np.array([0.5 * qd @ arm_m.mass_matrix(q) @ qd + 0.5 * qs_d @ arm_s.mass_matrix(qs) @ qs_d
                  + 0.5 * 5.0 * ei @ ei
                  for q, qd, qs, qs_d, ei in zip(tr["qm"], tr["qdm"], tr["qs"], tr["qds"], e)])
    # Continuous time: Vdot = -ed^T K_d ed <= 0. The sampled loop may add energy of order
    # K_d |ed| |xdd| dt^2 per tick; allow 1e-6 of the initial energy and require that the
    # damping has removed most of it by the end.
    assert np.all(np.diff(v) <= 1e-6 * v[0])
    assert v[-1] < 0.5 * v[0]
