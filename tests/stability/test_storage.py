"""The storage function along simulated traces, and the bounds against simulation."""

import numpy as np
import pytest

from bilateral import load_scenario, simulate
from bilateral.errors import ParameterError
from bilateral.simulate import build_arm
from bilateral.stability import check_scenario, decrease_check, measure_bound, storage_along, \
    storage_columns
from bilateral.stability.storage import gamma_matrix, transient_time

from .reference import storage


def _params(sc):
    i, m, s = sc.interaction, sc.controllers.master, sc.controllers.slave
    eye = np.eye(3)
    return {"lam": i.lam * eye, "alpha_m": i.alpha_m, "alpha_s": i.alpha_s,
            "M_dm": m.M_d * eye, "B_dm": m.B_d * eye, "K_dm": m.K_d * eye,
            "M_ds": s.M_d * eye, "B_ds": s.B_d * eye, "K_ds": s.K_d * eye}


def test_columns_and_the_explicit_formula(builtin_traces):
    sc, tr = builtin_traces["paper-fig4"]
    cols = storage_columns(tr, sc)
    assert set(cols) == {"V", "V_s"}
    assert all(v.shape == (tr.n_rows,) and np.all(np.isfinite(v)) for v in cols.values())
    st = storage_along(tr)  # the trace carries its scenario
    p = _params(sc)
    theta_true = build_arm(sc.master).true.theta
    for row in np.random.default_rng(0).integers(0, tr.n_rows, 20):
        z = np.concatenate([tr["xm"][row], tr["xs"][row], tr["vm"][row], tr["vs"][row]])
        tt = tr["theta"][row] - theta_true
        v = storage(z, p) + sc.controllers.master.gamma * tt @ tt
        # the same sums in another order: 1e-12 relative is round-off
        assert cols["V"][row] == pytest.approx(v, rel=1e-12)
        assert cols["V_s"][row] == pytest.approx(0.5 * tr["S"][row] @ tr["S"][row], rel=1e-12)
        assert st.xbar_norm[row] == pytest.approx(np.linalg.norm(z), rel=1e-12)


def test_vdot_follows_the_ideal_loop_with_an_exact_model():
    """No model error, no adaptation, a boundary layer: the simulated loop is the ideal one up
    to discretisation, so ``dV/dt`` by differences matches ``2 alpha_0^T r_m - x_bar^T Q x_bar``
    to first order in ``dt``."""
    base = load_scenario("paper-fig4").replace(**{
        "master.mass_error": 0.0, "slave.mass_error": 0.0,
        "controllers.master.adaptation": "off", "controllers.slave.switching": "saturation",
        "simulation.duration": 10.0})
    res = {}
    for dt in (1e-3, 5e-4):
        sc = base.replace(**{"simulation.dt": dt})
        st = storage_along(simulate(sc), sc)
        keep = st.t > 0.01  # one-sided differences at the first rows
        res[dt] = np.abs(st.Vdot - st.Vdot_model)[keep].max() / np.abs(st.Vdot_model).max()
        assert np.all(st.V_theta == 0)
    # measured: 1.3 % of max |Vdot| at dt = 1e-3, 0.66 % at 5e-4
    assert res[1e-3] < 0.02
    # first order in dt: halving dt halves the residual (0.5 measured; 0.4..0.6 allows for
    # the second-order part)
    assert 0.4 < res[5e-4] / res[1e-3] < 0.6


def test_paper_adaptation_leaves_a_small_residual(builtin_traces):
    """With the printed law and 30 % mass error the unmodelled terms (M_dm M_m^-1 != I, the
    sliding error) leave a residual of 9 % of max |Vdot| on paper-fig4 (measured 0.043 of
    0.478)."""
    sc, tr = builtin_traces["paper-fig4"]
    st = storage_along(tr, sc)
    ratio = np.abs(st.Vdot - st.Vdot_model).max() / np.abs(st.Vdot_model).max()
    assert 0.01 < ratio < 0.15


@pytest.mark.parametrize("name, paper, ultimate", [
    # measured max ||x_bar|| for t >= 10 s: 0.196 and 0.274
    ("paper-fig4", 0.52, 0.0036), ("paper-fig5", 0.52, 0.0036), ("paper-fig6", 0.52, 0.0036),
    ("paper-fig7", 0.64, 0.0019),
])
def test_simulation_stays_within_the_bounds(name, paper, ultimate, builtin_traces):
    """After the transient ``||x_bar||`` stays within every bound: the printed one with a factor
    of about 2 to spare, the derived ultimate bound by a factor of 280-550 (it is loose: the
    level set of an eccentric storage function around a ball)."""
    sc, tr = builtin_traces[name]
    a = check_scenario(sc)
    m = measure_bound(tr, a)
    assert m.t_after == 10.0  # min(3 / 0.247, 20 / 2) and min(3 / 0.122, 20 / 2)
    assert m.ratios["paper"] < paper
    assert m.ratios["ultimate"] < ultimate
    assert m.ratios["decrease_radius"] < 0.12
    # the whole run, transient included, also stays inside the printed bound
    assert m.max_xbar_all < a.bounds.paper
    # the ideal loop's steady state predicts the simulated peak within 30 %
    assert 0.7 < m.ideal_peak / m.max_xbar < 1.0
    # the trajectory never leaves the decrease radius: the claim is not exercised
    assert m.decrease.n_outside == 0 and np.isnan(m.decrease.fraction)


def test_decrease_outside_the_radius_needs_the_sliding_condition():
    """Start both arms at 1.5 rad/s on joint 1 (||x_bar|| = 3.9 > 1.81, the decrease radius).

    With k_g = 2 the slave leaves its sliding surface (V_s reaches 3.1) and V grows on 14 of
    the 53 rows outside the radius; with k_g = 50 it stays near S = 0 and V decreases on all
    of them.
    """
    base = load_scenario("paper-fig4").replace(**{"master.qd0": [1.5, 0, 0],
                                                  "slave.qd0": [1.5, 0, 0],
                                                  "simulation.duration": 1.0})
    st = storage_along(simulate(base), base)
    d = decrease_check(st)
    assert st.xbar_norm[0] > 2 * d.radius
    assert d.n_outside > 40 and 0.6 < d.fraction < 0.85 and d.worst_vdot > 0
    assert st.V_s.max() > 2.0
    stiff = base.replace(**{"controllers.slave.k_g": 50.0})
    st = storage_along(simulate(stiff), stiff)
    d = decrease_check(st)
    assert d.n_outside > 20 and d.fraction == 1.0 and d.worst_vdot < 0
    assert st.V_s.max() < 0.3
    # restricting to later rows leaves none outside
    assert decrease_check(st, t_min=0.5).n_outside == 0


def test_other_controller_kinds_have_no_storage(builtin_traces):
    sc, tr = builtin_traces["paper-fig4"]
    other = sc.model_copy(update={"controllers": sc.controllers.model_copy(
        update={"kind": "four-channel"})})
    cols = storage_columns(tr, other)
    assert np.all(np.isnan(cols["V"])) and np.all(np.isnan(cols["V_s"]))
    assert cols["V"].shape == (tr.n_rows,)


def test_transient_time():
    g = check_scenario(load_scenario("paper-fig4")).gains
    assert transient_time(g, 20.0) == 10.0
    assert transient_time(g, 100.0) == pytest.approx(3 / 0.24732364, rel=1e-6)


def test_errors(builtin_traces):
    _, tr = builtin_traces["paper-fig4"]
    bare = type(tr)(tr.data)
    with pytest.raises(ParameterError, match="scenario: expected the scenario that produced"):
        storage_along(bare)
    with pytest.raises(ParameterError, match=r"gamma: expected shape \(6,\)"):
        gamma_matrix([1.0, 2.0])
    with pytest.raises(ParameterError, match="gamma: expected a symmetric 6x6 matrix"):
        gamma_matrix(np.triu(np.ones((6, 6))))
    with pytest.raises(ParameterError, match="gamma: expected a positive definite matrix"):
        gamma_matrix([1, 1, 1, 1, 1, -1])
    np.testing.assert_array_equal(gamma_matrix(2.0), 2 * np.eye(6))
