"""Section IV's conditions: verdicts against a direct eigenvalue evaluation, boundaries, the
paper's scenarios, and bad gains."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from bilateral import load_scenario
from bilateral.errors import ParameterError, ParameterTypeError, ScenarioError
from bilateral.stability import StabilityGains, check_scenario, evaluate
from bilateral.stability.conditions import REL_TOL

from .reference import direct_conditions, random_spd

KEYS = ("Dm_pd", "Ds_pd", "A1", "A2", "A3", "B1", "B2", "B3", "B4", "V_pd", "Q_pd")
# A relative step 1e3 times the verdict tolerance: far outside round-off, still "just" across.
STEP = 1e3 * REL_TOL


def _params(**kw):
    p = {"lam": np.eye(3), "alpha_m": 2.0, "alpha_s": 1.0, "M_dm": np.eye(3),
         "B_dm": 10 * np.eye(3), "K_dm": 4 * np.eye(3), "M_ds": np.eye(3),
         "B_ds": 20 * np.eye(3), "K_ds": 20 * np.eye(3)}
    for k, v in kw.items():
        p[k] = v * np.eye(3) if k not in ("alpha_m", "alpha_s") else v
    return p


def _gains(p, alpha_0=0.0):
    return StabilityGains(lam=p["lam"], alpha_m=p["alpha_m"], alpha_s=p["alpha_s"],
                          alpha_0=alpha_0, **{k: p[k] for k in ("M_dm", "B_dm", "K_dm", "M_ds",
                                                                "B_ds", "K_ds")})


def _random(rng):
    """Scalar lambda with full random gains, or diagonal lambda with diagonal gains: both
    commute, so the reference's Q (from the closed loop) is the storage derivative."""
    p = {"lam": rng.uniform(0.3, 2.5) * np.eye(3), "alpha_m": rng.uniform(0, 6),
         "alpha_s": rng.uniform(-3, 4), "M_dm": random_spd(rng, 0.3, 3),
         "B_dm": random_spd(rng, 0.2, 25), "K_dm": random_spd(rng, 0.2, 12),
         "M_ds": random_spd(rng, 0.3, 3), "B_ds": random_spd(rng, 0.2, 40),
         "K_ds": random_spd(rng, 0.2, 60)}
    if rng.uniform() < 0.4:
        p["lam"] = np.diag(rng.uniform(0.3, 2.5, 3))
        for k in ("M_dm", "B_dm", "K_dm", "M_ds", "B_ds", "K_ds"):
            p[k] = np.diag(np.diag(p[k]))
    return p


def test_verdicts_agree_with_direct_eigenvalues_on_random_gains():
    rng = np.random.default_rng(20240613)
    seen = {k: set() for k in KEYS}
    for _ in range(300):
        p = _random(rng)
        direct, extra = direct_conditions(p)
        a = evaluate(_gains(p))
        assert a["commute"].holds
        for k in KEYS:
            # skip the measure-zero band within round-off of a boundary
            c = a[k]
            if abs(c.margin) <= 1e3 * REL_TOL * c.scale:
                continue
            assert c.holds == direct[k], (k, c, p)
            seen[k].add(direct[k])
        assert a.K_min == pytest.approx(extra["K_min"], rel=1e-12, abs=1e-12)
    # every condition was seen both holding and failing
    assert all(v == {True, False} for v in seen.values()), seen


def _boundary_cases():
    """``key -> (params at distance +eps inside, params at distance eps outside)``."""
    def pair(build):
        return build(1 + STEP), build(1 - STEP)

    lam = 0.7
    return {
        # B_d - lambda M_d = s - 1 = +/- STEP
        "Dm_pd": pair(lambda s: _params(B_dm=s)),
        "Ds_pd": pair(lambda s: _params(B_ds=s, K_ds=5.0)),
        # alpha_m + D_m = s * K_dm
        "A1": pair(lambda s: _params(alpha_m=1.0, B_dm=2.0, K_dm=2.0 / s)),
        # alpha_m lambda^2 = s * lambda K_dm
        "A2": pair(lambda s: _params(lam=lam, alpha_m=2.0, K_dm=2.0 * lam / s)),
        # lambda D_s + lambda (K_ds - lambda D_s) = s, D_s = B_ds - lambda = 0.3
        "A3": pair(lambda s: _params(lam=lam, B_ds=1.0,
                                     K_ds=(s - lam * 0.3 + lam**2 * 0.3) / lam)),
        # K_dm = 2 alpha_m / s
        "B1": pair(lambda s: _params(K_dm=4.0 / s)),
        # lambda K_dm = 2 alpha_m lambda^2 / s with lambda < 1 (B1 then holds)
        "B2": pair(lambda s: _params(lam=lam, K_dm=4.0 * lam / s)),
        # lambda (K_ds - lambda D_s) = s
        "B3": pair(lambda s: _params(lam=lam, B_ds=10.0,
                                     K_ds=lam * (10.0 - lam) + s / lam)),
        # kappa = 2 D_m = 2; kappa_m = 2 |alpha_s| (1 + 1) = 2 / s
        "B4": pair(lambda s: _params(B_dm=2.0, alpha_s=-0.5 / s)),
    }


@pytest.mark.parametrize("key", list(_boundary_cases()))
def test_just_inside_and_just_outside(key):
    inside, outside = _boundary_cases()[key]
    a_in, a_out = evaluate(_gains(inside)), evaluate(_gains(outside))
    assert a_in[key].holds, a_in[key]
    assert not a_out[key].holds, a_out[key]
    d_in, _ = direct_conditions(inside)
    d_out, _ = direct_conditions(outside)
    assert d_in[key] and not d_out[key]


@pytest.mark.parametrize("key", ["V_pd", "Q_pd"])
def test_derived_conditions_just_inside_and_outside(key):
    """Move alpha_s to where l_min(P_V) (or l_min(Q)) crosses 0, then a step either side."""
    from scipy.optimize import brentq

    base = _params(B_dm=3.0, B_ds=4.0, K_ds=6.0)

    def lmin(alpha_s):
        return evaluate(_gains({**base, "alpha_s": alpha_s}))[key].lhs

    root = brentq(lmin, -20.0, 1.0, xtol=1e-14, rtol=1e-15)
    # the margin changes by d l_min / d alpha_s ~ O(1) per unit alpha_s: a step of 1e-5 in
    # alpha_s moves it by ~1e-5, far beyond the verdict tolerance of 1e-9
    a_in = evaluate(_gains({**base, "alpha_s": root + 1e-5}))
    a_out = evaluate(_gains({**base, "alpha_s": root - 1e-5}))
    assert a_in[key].holds and not a_out[key].holds
    d_in, _ = direct_conditions({**base, "alpha_s": root + 1e-5})
    d_out, _ = direct_conditions({**base, "alpha_s": root - 1e-5})
    assert d_in[key] and not d_out[key]


def test_commute_just_inside_and_outside():
    b = random_spd(np.random.default_rng(5), 5, 15)
    inside = _params(lam=1.3)
    inside["B_dm"] = b
    outside = dict(inside, lam=np.diag([1.3, 1.3, 1.3 * (1 + 1e-6)]))
    assert evaluate(_gains(inside))["commute"].holds
    row = evaluate(_gains(outside))["commute"]
    assert not row.holds and row.lhs > 1e-8


def test_paper_gains_sit_on_the_non_passive_boundary():
    for name, k_min, kappa_m in (("paper-fig4", 18.0, 0.0), ("paper-fig7", 16.0, 2.0)):
        a = check_scenario(load_scenario(name))
        assert a.case == "non-passive"
        for key in ("B1", "B2", "B3"):
            assert a[key].holds and a[key].margin == pytest.approx(0.0, abs=1e-12)
        assert a.kappa == 18.0 and a.kappa_m == kappa_m and a.K_min == k_min
        # the printed passive condition 2 fails for the same gains: 2 >= 4 is false
        assert not a["A2"].holds and not a["A2"].applies and a["A2"].margin == -2.0
        assert a.holds
        b = a.bounds
        assert b.alpha_0 == pytest.approx(math.sqrt(3), rel=1e-15)
        assert b.paper == pytest.approx(2 * math.sqrt(3) / (k_min * 0.5), rel=1e-15)
        assert b.c_r == pytest.approx(math.sqrt(2), rel=1e-15)
        assert b.decrease_radius == pytest.approx(2 * math.sqrt(3) * math.sqrt(2) / b.q)
        assert b.radius == pytest.approx(b.decrease_radius / 0.5)
        assert b.ultimate == pytest.approx(b.radius * math.sqrt(b.p_max / b.p_min))


def test_passive_operator_applies_section_iv_a():
    a = check_scenario(load_scenario("paper-fig4", ["interaction.alpha_0.amplitude=0"]))
    assert a.case == "passive"
    assert [c.key for c in a.failing] == ["A2"]
    assert a.bounds.paper == 0 and a.bounds.ultimate == 0


def test_case_can_be_forced():
    g = StabilityGains.from_scenario(load_scenario("paper-fig4"))
    assert evaluate(g, case="passive").case == "passive"
    assert evaluate(g, case="non-passive").case == "non-passive"


def test_infinite_bounds_when_not_proven():
    g = StabilityGains(alpha_m=2.0, alpha_s=-30.0, alpha_0=1.0)
    b = evaluate(g).bounds
    assert math.isinf(b.paper) and math.isinf(b.ultimate)


@pytest.mark.parametrize("value, words", [
    ([[4, 1, 0], [0, 4, 0], [0, 0, 4]], "K_dm: expected a symmetric matrix"),
    ([4, -1, 4], "K_dm: expected a positive definite matrix, got smallest eigenvalue -1"),
    ([[1, 0], [0, 1]], r"K_dm: expected shape \(3, 3\), got shape \(2, 2\)"),
    ([1, 2], r"K_dm: expected shape \(3,\), got shape \(2,\)"),
    (float("nan"), "K_dm: expected finite values"),
])
def test_bad_gains_are_rejected(value, words):
    with pytest.raises(ParameterError, match=words):
        StabilityGains(K_dm=value)


def test_bad_gain_types_and_scalars():
    with pytest.raises(ParameterTypeError, match="lambda: expected numbers"):
        StabilityGains(lam="fast")
    with pytest.raises(ParameterError, match="alpha_m: expected a value >= 0, got -1.0"):
        StabilityGains(alpha_m=-1.0)
    with pytest.raises(ParameterError, match=r"alpha_0: expected a bound sup \|\|alpha_0"):
        StabilityGains(alpha_0=-1.0)


def test_bad_delta_and_case():
    g = StabilityGains()
    for d in (0.0, 1.0, -0.5):
        with pytest.raises(ParameterError, match="delta: expected 0 < delta < 1"):
            evaluate(g, delta=d)
    with pytest.raises(ParameterError, match="case: expected one of auto, passive, non-passive"):
        evaluate(g, case="active")
    with pytest.raises(KeyError, match="analysis: unknown condition 'C9'"):
        evaluate(g)["C9"]


def test_check_refuses_other_controller_kinds():
    other = SimpleNamespace(controllers=SimpleNamespace(kind="position-force"))
    with pytest.raises(ScenarioError, match="controllers.kind: expected 'proposed'"):
        check_scenario(other)


def test_relative_margin():
    a = evaluate(StabilityGains(K_dm=3.0))
    assert a["B1"].relative_margin == pytest.approx(0.25)  # (4 - 3) / 4
    assert a["commute"].relative_margin == 0.0


def test_common_mode_limits_the_dissipation():
    """``l_min(Q) <= min(lambda^2 (alpha_m + alpha_s), alpha_m + alpha_s + l_min(D_m))`` for a
    scalar lambda, whatever the gains: in the common mode only the terminals dissipate."""
    rng = np.random.default_rng(11)
    for _ in range(100):
        p = _random(rng)
        p["lam"] = rng.uniform(0.3, 2.5) * np.eye(3)
        a = evaluate(_gains(p))
        lam = p["lam"][0, 0]
        d_m = np.linalg.eigvalsh(p["B_dm"] - lam * p["M_dm"]).min()
        limit = min(lam**2 * (p["alpha_m"] + p["alpha_s"]), p["alpha_m"] + p["alpha_s"] + d_m)
        assert a.bounds.q <= limit + 1e-9 * max(1.0, abs(limit))


def test_printed_conditions_accept_an_unstable_loop():
    """paper-fig7 with alpha_s = -2.5: every printed condition holds (K_min = 8), but the ideal
    loop is unstable (the common mode needs alpha_m + alpha_s > 0) and Q_pd says so; with
    alpha_s = -4 (K_min = 2) the simulation reaches the slave's singularity at t = 2.06 s."""
    from bilateral import simulate
    from bilateral.stability import closed_loop as cl

    for alpha_s, k_min in ((-2.5, 8.0), (-4.0, 2.0)):
        sc = load_scenario("paper-fig7", [f"interaction.alpha_s={alpha_s}"])
        a = check_scenario(sc)
        assert all(a[k].holds for k in ("B1", "B2", "B3", "B4")) and a.K_min == k_min
        assert not a["Q_pd"].holds and a["V_pd"].holds
        assert cl.slowest_rate(a.gains) < 0
    tr = simulate(sc)
    assert tr.status == "diverged" and tr.t_fail == pytest.approx(2.061, abs=1e-3)
