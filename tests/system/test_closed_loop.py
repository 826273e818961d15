"""The closed loop against the paper's own equations, evaluated directly.

With exact models and ``adaptation = "off"`` the master obeys eq. (2) and, on the sliding
surface, the slave obeys eq. (6). With scalar gains and the paper's linear operator and
environment, these two target impedances form a linear ODE per task axis, which
``solve_ivp`` integrates to 1e-12: the compiled loop must converge to it as ``dt -> 0``.

The loop holds joint torques over each control period (zero-order hold) and samples ``f_h``
at the tick, so every deviation below is first order in ``dt``.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bilateral import load_scenario, simulate
from bilateral.metrics import impedance_residual, slave_impedance_residual

I3 = np.eye(3)
EXACT = {"master.mass_error": 0.0, "slave.mass_error": 0.0,
         "controllers.master.adaptation": "off", "simulation.duration": 10.0}


def _exact(dt, **extra):
    return load_scenario("paper-fig4", {**EXACT, "simulation.dt": dt, **extra})


def _target_impedance_solution(t, alpha_m=2.0, alpha_s=1.0, lam=1.0):
    """eqs. (2) and (6) with the paper-fig4 gains and f_h, f_e of Section II.B."""

    def rhs(tt, z):
        xm, vm, e, ve = z.reshape(4, 3)
        xs, vs = xm + e, vm + ve
        fh = np.sin(tt) - alpha_m * (vm + lam * xm)
        fe = alpha_s * (vs + lam * xs)
        am = fh - fe - 10.0 * vm - 4.0 * (xm - xs)          # M_dm = 1, B_dm = 10, K_dm = 4
        ae = -fe - 20.0 * ve - 20.0 * e                       # M_ds = 1, B_ds = 20, K_ds = 20
        return np.concatenate([vm, am, ve, ae])

    sol = solve_ivp(rhs, (t[0], t[-1]), np.zeros(12), method="DOP853", rtol=1e-12,
                    atol=1e-14, t_eval=t)
    return sol.y[0:3].T, sol.y[6:9].T


@pytest.fixture(scope="module")
def exact_runs():
    return {dt: simulate(_exact(dt)) for dt in (1e-3, 5e-4)}


def test_master_obeys_target_impedance_to_first_order_in_dt(exact_runs):
    res = {dt: np.abs(impedance_residual(tr, I3, 10 * I3, 4 * I3)).max()
           for dt, tr in exact_runs.items()}
    # The residual comes from the zero-order hold (torque and sampled f_h held over dt) and the
    # central difference used for xdd_m; both are O(dt). Measured 0.0284 N at dt = 1 ms, against
    # forces of order 1 N: bound it by 40 N/s * dt and require first-order convergence
    # (halving dt halves it: ratio 2 +- 0.2).
    assert res[1e-3] < 40.0 * 1e-3
    assert 1.8 < res[1e-3] / res[5e-4] < 2.2


def test_sliding_variable_stays_in_its_band(exact_runs):
    for dt, tr in exact_runs.items():
        late = tr.t > 0.5
        s_max = np.abs(tr["S"][late]).max()
        # With sign switching and an exact model, S_{k+1} = S_k - k_g dt sign(S_k) + O(dt^2):
        # once reached, |S| <= k_g dt (k_g = 2 m/s^2) up to a second-order term (10 % margin).
        assert s_max <= 1.1 * 2.0 * dt
        assert s_max >= 0.5 * 2.0 * dt  # it does chatter: the band is reached, not avoided


def test_slave_obeys_target_impedance_on_the_boundary_layer():
    dt = 1e-3
    tr = simulate(_exact(dt, **{"controllers.slave.switching": "saturation",
                                "controllers.slave.phi": 0.01}))
    res = slave_impedance_residual(tr, I3, 20 * I3, 20 * I3)
    late = tr.t[1:-1] > 1.0
    # Inside the boundary layer Sdot = -k_g S / phi, so M_ds Sdot, the eq. (6) residual, is
    # O(dt) once S has decayed (time constant phi / k_g = 5 ms). Measured 1.4e-4 N.
    assert np.abs(res[late]).max() < 1e-3


def test_loop_converges_to_the_target_impedance_ode(exact_runs):
    dev = {}
    for dt, tr in exact_runs.items():
        xm_ref, e_ref = _target_impedance_solution(tr.t)
        dev[dt] = (np.abs(tr["xm"] - xm_ref).max(), np.abs(tr["xs"] - tr["xm"] - e_ref).max())
    # First order in dt (zero-order hold): halving dt halves both deviations. Measured at
    # dt = 1 ms: 2.3e-3 (x_m, amplitude 0.11) and 1.4e-4 (e_s).
    for i in range(2):
        assert 1.8 < dev[1e-3][i] / dev[5e-4][i] < 2.2
    assert dev[1e-3][0] < 3e-3 and dev[1e-3][1] < 2e-4


def test_same_scenario_gives_bit_identical_traces():
    s = load_scenario("paper-fig4", {"simulation.duration": 2.0})
    a, b = simulate(s), simulate(s)
    assert a.csv_text() == b.csv_text()
