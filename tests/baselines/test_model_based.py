"""The model-based stand-in for the paper's [11]/[12] (docs/paper-notes.md, "Reference [12] and
the model-based stand-in").

It is defined as the proposed pair with the adaptation off and no sliding term: the tests check
that identity on the compiled loop, and that with exact models it realises both target
impedances to first order in the control period.
"""

import numpy as np
import pytest

from bilateral import load_scenario, simulate
from bilateral.compare import comparison_metrics, with_controller
from bilateral.metrics import impedance_residual

I3 = np.eye(3)
SHORT = {"simulation.duration": 2.0}


def test_model_based_is_the_proposed_law_without_adaptation_and_sliding_term():
    base = load_scenario("paper-fig5", SHORT)  # 30 % mass error: the identity holds regardless
    # k_g must be > 0; 1e-300 m/s^2 is below the last bit of every acceleration in the run.
    proposed = simulate(base.replace(**{"controllers.master.adaptation": "off",
                                        "controllers.slave.k_g": 1e-300}))
    model_based = simulate(with_controller(base, "model-based"))
    assert model_based.scenario.controllers.kind == "model-based"
    # Same equations, written twice in different modules: only the order of floating-point
    # operations differs. Measured: 2.4e-14 N at most.
    for signal in ("qm", "qs", "fm", "fs", "am"):
        np.testing.assert_allclose(model_based[signal], proposed[signal], rtol=0, atol=1e-11)
    # the logged "estimate" is the nominal model, fixed
    np.testing.assert_array_equal(model_based["theta"],
                                  np.broadcast_to(model_based["theta"][0], (2001, 6)))
    assert np.all(model_based["S"] == 0.0)


@pytest.fixture(scope="module")
def exact_runs():
    sc = with_controller("paper-fig5", "model-based", 0.0, overrides=SHORT)
    return {dt: simulate(sc.replace(**{"simulation.dt": dt})) for dt in (1e-3, 5e-4)}


def test_exact_models_realise_the_master_target_impedance(exact_runs):
    res = {dt: np.abs(impedance_residual(tr, I3, 10 * I3, 4 * I3)).max()
           for dt, tr in exact_runs.items()}
    # With an exact model, eq. (2) holds up to the zero-order hold (torque and sampled f_h held
    # over dt) and the central difference of xd_m, both O(dt): the same bound as the proposed
    # master's test (40 N/s * dt against forces of order 1 N) and first-order convergence.
    assert res[1e-3] < 40.0 * 1e-3
    assert 1.8 < res[1e-3] / res[5e-4] < 2.2


def test_exact_models_realise_the_slave_target_impedance(exact_runs):
    dev = {dt: comparison_metrics(tr)["rms_eq6_deviation"] for dt, tr in exact_runs.items()}
    err = comparison_metrics(exact_runs[1e-3])["rms_position_error"]
    # The deviation from the eq. (6) response to the logged f_e is a sampling effect (the slave
    # feeds forward the master's commanded, not actual, acceleration, held over the tick):
    # measured 1.5 % of the tracking error at 1 ms, and first order in dt.
    assert dev[1e-3] < 0.05 * err
    assert 1.7 < dev[1e-3] / dev[5e-4] < 2.3
