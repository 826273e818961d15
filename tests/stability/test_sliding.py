"""The slave's sliding condition: the a-priori bound, its assumptions, and the trace."""

import numpy as np
import pytest

from bilateral import load_scenario, simulate
from bilateral.errors import ParameterError
from bilateral.robots.planar3r import Planar3R
from bilateral.simulate import build_arm
from bilateral.stability import SignalBounds, check_scenario, signal_envelope, \
    sliding_along_trace, sliding_condition
from bilateral.stability import sliding as sl


def test_coriolis_forms_are_exact():
    """``xd^T H_i xd`` reproduces ``M^-1 (Chat - C)(q, J^-1 xd) xd`` for any ``xd``."""
    nominal = Planar3R()
    true = nominal.with_masses((1.3, 0.8, 1.1))
    rng = np.random.default_rng(7)
    for _ in range(10):
        q = np.array(nominal.home) + rng.uniform(-0.3, 0.3, 3)
        m_true = true.task_mass_matrix(q)
        h = sl._coriolis_forms(q, nominal.theta - true.theta, nominal.kin, m_true)
        xd = rng.normal(size=3)
        qd = nominal.task_to_joint_velocity(q, xd)
        direct = np.linalg.solve(m_true, (nominal.task_coriolis_matrix(q, qd)
                                          - true.task_coriolis_matrix(q, qd)) @ xd)
        # polarisation is exact for a quadratic map; 1e-10 covers round-off of entries ~10
        np.testing.assert_allclose(np.einsum("ijk,j,k->i", h, xd, xd), direct, rtol=0,
                                   atol=1e-10 * max(1.0, np.abs(direct).max()))


@pytest.mark.parametrize("name", ["paper-fig4", "paper-fig7"])
def test_builtin_sliding_condition_holds_and_bounds_the_trace(name, builtin_traces):
    sc, tr = builtin_traces[name]
    rep = sliding_condition(sc)
    assert rep.holds
    # every mass 30 % heavier: M_s^-1 Mhat_s = I / 1.3 at every configuration
    assert rep.e_norm == pytest.approx(1 - 1 / 1.3, rel=1e-9)
    np.testing.assert_allclose(rep.capability, 2.0 / 1.3, rtol=1e-9)
    ts = sliding_along_trace(tr, sc)
    assert ts.holds
    # the a-priori bound on |d| is an upper bound of what the trace shows, on every axis
    assert np.all(np.abs(ts.d).max(axis=0) < rep.disturbance)


def test_envelope_assumption_holds_on_the_builtins(builtin_traces):
    """The default factors (1.25 on motion, 2.5 on accelerations) cover the simulated peaks.

    Measured: motion peaks within 1.026 x the ideal loop's, accelerations within 2.012 x
    (u0 on paper-fig4: the sign switching adds a chattering part to ed_s).
    """
    for name, (sc, tr) in builtin_traces.items():
        ideal = signal_envelope(sc, 1.0, 1.0)
        peaks = sliding_along_trace(tr, sc).peaks
        ratio = {k: float((peaks[k] / getattr(ideal, k)).max()) for k in peaks}
        assert max(ratio[k] for k in ("v_m", "v_s", "x_m", "x_s")) < 1.03, (name, ratio)
        assert max(ratio[k] for k in ("a_m", "u0")) < 2.05, (name, ratio)
        default = signal_envelope(sc)
        assert all(np.all(peaks[k] < getattr(default, k)) for k in peaks), name


def test_independent_per_link_errors_break_the_common_gain():
    """With masses wrong by +/- 30 % independently, the rotational row of M_s^-1 Mhat_s - I
    sums to more than 4: k_g = 2 on every axis cannot dominate it."""
    sc = load_scenario("paper-fig4")
    rep = sliding_condition(sc, uncertainty=0.3)
    assert not rep.holds and rep.worst_axis == 2 and rep.e_norm > 4
    k = sl.required_gain(sc, 0.1, uncertainty=0.3, digits=2)
    assert k[2] > k[0] and k[2] > k[1]  # per axis: the rotational axis needs the most
    fixed = sc.replace(**{"controllers.slave.k_g": k.tolist()})
    rep = sliding_condition(fixed, uncertainty=0.3)
    assert rep.holds
    # relative margin >= 0.1 of the capability on the worst axis (rounding only adds)
    assert rep.margin >= 0.1 * rep.capability_worst * (1 - 1e-12)


def test_required_gain_common_value_when_it_suffices():
    sc = load_scenario("paper-fig4")
    k = sl.required_gain(sc, 0.2)
    assert k[0] == k[1] == k[2]
    rep = sliding_condition(sc.replace(**{"controllers.slave.k_g": float(k[0])}))
    # exactly on the 20 % margin (up to the arithmetic of one division)
    assert rep.margin == pytest.approx(0.2 * rep.capability_worst, rel=1e-9)


def test_sliding_condition_at_its_boundary():
    """k_g just above / below the smallest gain that dominates the bound."""
    sc = load_scenario("paper-fig7")
    k = float(sl.required_gain(sc, 0.0)[0])
    above = sliding_condition(sc.replace(**{"controllers.slave.k_g": k * (1 + 1e-6)}))
    below = sliding_condition(sc.replace(**{"controllers.slave.k_g": k * (1 - 1e-6)}))
    assert above.holds and not below.holds
    a = check_scenario(sc.replace(**{"controllers.slave.k_g": k * (1 - 1e-6)}))
    assert [c.key for c in a.failing] == ["sliding"]


def test_large_initial_speed_violates_the_sliding_condition():
    """An initial 1.5 rad/s on joint 1 of both arms: the Coriolis error outgrows k_g = 2."""
    sc = load_scenario("paper-fig4").replace(**{"master.qd0": [1.5, 0, 0],
                                                "slave.qd0": [1.5, 0, 0],
                                                "simulation.duration": 1.0})
    assert not sliding_condition(sc).holds
    ts = sliding_along_trace(simulate(sc), sc, every=1)
    assert not ts.holds and ts.margin < -10


def test_signal_bounds_validation():
    b = SignalBounds(1.0, [1, 2, 3], 1.0, 1.0, 0.1, 0.1)
    np.testing.assert_array_equal(b.v_s, [1, 2, 3])
    with pytest.raises(ParameterError, match=r"v_m: expected bounds >= 0, got \[-1.0"):
        SignalBounds(-1.0, 1.0, 1.0, 1.0, 0.1, 0.1)
    with pytest.raises(ParameterError, match=r"a_m: expected shape \(3,\)"):
        SignalBounds(1.0, 1.0, [1.0, 2.0], 1.0, 0.1, 0.1)


def test_given_signal_bounds_are_used():
    sc = load_scenario("paper-fig4")
    small = SignalBounds(0.01, 0.01, 0.01, 0.01, 0.01, 0.01, source="given")
    big = SignalBounds(0.5, 0.5, 2.0, 2.0, 0.3, 0.3, source="given")
    assert sliding_condition(sc, small).margin > sliding_condition(sc, big).margin
    assert sliding_condition(sc, small).signal_bounds.source == "given"


def test_errors():
    sc = load_scenario("paper-fig4")
    with pytest.raises(ParameterError, match="motion_factor: expected a value >= 1, got 0.5"):
        signal_envelope(sc, 0.5)
    with pytest.raises(ParameterError, match="accel_factor: expected a value >= 1, got 0.9"):
        signal_envelope(sc, 1.25, 0.9)
    with pytest.raises(ParameterError, match="uncertainty: expected a relative mass error"):
        sliding_condition(sc, uncertainty=1.0)
    with pytest.raises(ParameterError, match="margin: expected 0 <= margin < 1, got 1.0"):
        sl.required_gain(sc, 1.0)
    with pytest.raises(ParameterError, match="too far from diagonal"):
        sl.required_gain(sc, 0.1, uncertainty=0.6)
    # a workspace far beyond reach keeps only the reachable samples (home always is)
    far = SignalBounds(0.1, 0.1, 0.1, 0.1, 5.0, 5.0)
    assert 1 <= sliding_condition(sc, far).n_samples < 59
    tr = simulate(sc.replace(**{"simulation.duration": 0.01}))
    with pytest.raises(ParameterError, match="every: expected an integer >= 1, got 0"):
        sliding_along_trace(tr, sc, every=0)
    empty = type(tr)(tr.data[:0], scenario=sc)
    with pytest.raises(ParameterError, match="trace: expected at least one row"):
        sliding_along_trace(empty, sc)


def test_nominal_equals_true_gives_no_inertia_error():
    sc = load_scenario("paper-fig4", ["master.mass_error=0", "slave.mass_error=0"])
    rep = sliding_condition(sc)
    assert rep.e_norm < 1e-12
    arms = build_arm(sc.slave)
    assert np.array_equal(arms.nominal.theta, arms.true.theta)
    # no model error at all: the bound on |d| is round-off
    assert rep.disturbance.max() < 1e-9
