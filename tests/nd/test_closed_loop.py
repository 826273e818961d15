"""The paper's target impedances on two PUMA 560 arms (pose task), with exact models.

The checks of tests/system/test_closed_loop.py on the 6-DOF pair: with exact models and
``adaptation = "off"`` the master obeys eq. (2) and, on the sliding surface, the slave obeys
eq. (6), each axis of the 6-D task (three positions [m], three orientation coordinates [rad])
to first order in ``dt`` (the torques are held over a tick and ``f_h`` is sampled at it).
"""

import numpy as np
import pytest

from bilateral import load_scenario, simulate

EXACT = {"master.mass_error": 0.0, "slave.mass_error": 0.0,
         "controllers.master.adaptation": "off"}
I6 = np.eye(6)

# a cold numba cache compiles the loop of each combination of parts and dimensions first
# (minutes on a loaded 2-core machine); warm, each test takes seconds. Slow: the exact models
# with the adaptation off, and the boundary layer, are two chain loops (mode choices) that
# only these checks use; the default suite runs the chain loop on puma560-fig4 as it stands
# (tests/nd/test_chain_compare_batch.py), and these checks on the planar pair
# (tests/system/test_closed_loop.py)
pytestmark = [pytest.mark.slow, pytest.mark.timeout(1200)]


def _exact(dt, duration, **extra):
    return load_scenario("puma560-fig4", {**EXACT, "simulation.dt": dt,
                                          "simulation.duration": duration, **extra})


def _master_residual(tr, M=1.0, B=10.0, K=4.0):
    """eq. (2): M_dm xdd_m + B_dm xd_m + K_dm (x_m - x_s) - (f_h - f_e), xdd_m by central
    differences of the logged task velocity."""
    dt = tr.t[1] - tr.t[0]
    v = tr["vm"]
    vdot = (v[2:] - v[:-2]) / (2 * dt)
    return (M * vdot + B * v[1:-1] + K * (tr["xm"][1:-1] - tr["xs"][1:-1])
            - (tr["fh"][1:-1] - tr["fe"][1:-1]))


def _slave_residual(tr, M=1.0, B=20.0, K=20.0):
    """eq. (6): M_ds edd_s + B_ds ed_s + K_ds e_s + f_e with e_s = x_s - x_m."""
    dt = tr.t[1] - tr.t[0]
    ed = tr["vs"] - tr["vm"]
    edd = (ed[2:] - ed[:-2]) / (2 * dt)
    return M * edd + B * ed[1:-1] + K * (tr["xs"] - tr["xm"])[1:-1] + tr["fe"][1:-1]


@pytest.fixture(scope="module")
def short_runs():
    return {dt: simulate(_exact(dt, 1.0)) for dt in (1e-3, 5e-4)}


def test_master_obeys_its_target_impedance_to_first_order_in_dt(short_runs):
    res = {dt: np.abs(_master_residual(tr)).max() for dt, tr in short_runs.items()}
    # zero-order hold and the sampled f_h over a tick, and the central difference: O(dt);
    # forces are of order 1 N (N m): bound by 40 N/s * dt, and halving dt halves it
    assert res[1e-3] < 40.0 * 1e-3
    assert 1.7 < res[1e-3] / res[5e-4] < 2.3


def test_sliding_variable_stays_in_its_band(short_runs):
    for dt, tr in short_runs.items():
        s = np.abs(tr["S"][tr.t > 0.5]).max()
        # S_{k+1} = S_k - k_g dt sign(S_k) + O(dt^2) with an exact model: |S| <= k_g dt
        # (k_g = 2) once reached, up to a second-order term (10 % margin), and it is reached
        assert 0.5 * 2.0 * dt <= s <= 1.1 * 2.0 * dt


def test_slave_obeys_its_target_impedance_on_the_boundary_layer():
    tr = simulate(_exact(1e-3, 1.5, **{"controllers.slave.switching": "saturation",
                                       "controllers.slave.phi": 0.01}))
    res = _slave_residual(tr)
    # inside the layer Sdot = -k_g S / phi: M_ds Sdot, the eq. (6) residual, is O(dt) once S
    # has decayed (time constant phi / k_g = 5 ms); the paper pair measures 1.4e-4 N
    assert np.abs(res[tr.t[1:-1] > 1.0]).max() < 1e-3


def test_the_same_scenario_gives_the_same_bits():
    s = _exact(1e-3, 0.2)
    assert np.array_equal(simulate(s).data, simulate(s).data)


@pytest.mark.slow
def test_the_targets_hold_over_the_whole_run_with_gravity():
    grav = {"master.gravity": True, "slave.gravity": True}
    runs = {dt: simulate(_exact(dt, 10.0, **grav)) for dt in (1e-3, 5e-4)}
    res = {dt: np.abs(_master_residual(tr)).max() for dt, tr in runs.items()}
    assert all(tr.status == "ok" for tr in runs.values())
    assert res[1e-3] < 40.0 * 1e-3 and 1.7 < res[1e-3] / res[5e-4] < 2.3


@pytest.mark.slow
def test_the_model_based_pair_realises_the_same_targets_with_exact_models():
    targets = {"master": {"M_d": 1.0, "B_d": 10.0, "K_d": 4.0},
               "slave": {"M_d": 1.0, "B_d": 20.0, "K_d": 20.0}}
    tr = simulate(load_scenario("puma560-fig4", {
        "master.mass_error": 0.0, "slave.mass_error": 0.0, "simulation.duration": 1.0,
        "controllers": {"kind": "model-based", **targets}}))
    assert tr.status == "ok"
    # inverse dynamics on the exact model: eq. (2) up to the zero-order hold, as above
    assert np.abs(_master_residual(tr)).max() < 40.0 * 1e-3
    # and eq. (6) with K_g = 0, no switching: the same O(dt) bound
    assert np.abs(_slave_residual(tr)[1:]).max() < 40.0 * 1e-3


@pytest.mark.slow
def test_position_position_couples_a_haptic_device_to_the_arm():
    tr = simulate(load_scenario("haptic3-puma560", {"controllers": {"kind": "position-position"},
                                                    "simulation.duration": 3.0}))
    # position-position has no spring to home: the paper's drive pushes the stylus out of the
    # Omni's small workspace, and the run stops there with that cause (never a NaN)
    assert tr.status == "ok" or tr.cause == "a master joint left its limits"
    e = np.abs(tr["xs"] - tr["xm"])
    # until then the coupling (K_p = 50 N/m) holds the arm within millimetres of the stylus,
    # which moves by centimetres
    assert tr.t[-1] > 0.5 and e[tr.t > 0.3].max() < 0.2 * np.abs(tr["xm"]).max()
