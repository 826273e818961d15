"""Gain design: the designed gains satisfy every condition, the scenario runs, the trade-off."""

import math

import numpy as np
import pytest

from bilateral import load_scenario, simulate
from bilateral.errors import ParameterError
from bilateral.stability import check_scenario, measure_bound
from bilateral.stability.design import choose, design_gains, design_toml, pareto_lines


@pytest.fixture(scope="module")
def design():
    """The non-passive environment of Fig. 7 with 30 % uncertainty (about 2 s to search)."""
    return design_gains(alpha_m=2.0, alpha_s=-0.5, lam=1.0, delta=0.5, uncertainty=0.3,
                        name="designed-fig7")


def test_designed_gains_satisfy_every_condition_with_margin(design):
    a = design.analysis
    assert a.holds and a.case == "non-passive"
    for c in a.applicable:
        if c.group in ("positivity", "non-passive", "sliding"):
            # 1e-5: writing the gains with 6 significant digits moves a margin by ~1e-6
            assert c.relative_margin >= design.margin - 1e-5, c
    assert a["V_pd"].margin > 0 and a["Q_pd"].margin > 0
    # the sliding condition was evaluated over the uncertainty box, as the design promised
    assert "1 +/- 0.3" in a.sliding.parameters
    assert design.n_feasible > 0 and len(design.pareto) >= 2


def test_written_scenario_loads_passes_check_and_simulates(design, tmp_path):
    path = tmp_path / "designed.toml"
    path.write_text(design_toml(design), encoding="utf-8")
    sc = load_scenario(path)
    assert sc.name == "designed-fig7" and sc.interaction.alpha_s == -0.5
    assert sc.master.mass_error == 0.3 and sc.slave.mass_error == 0.3
    assert check_scenario(sc).holds  # the scenario's own true plant
    assert check_scenario(sc, uncertainty=0.3).holds
    tr = simulate(sc)
    assert tr.status == "ok"
    m = measure_bound(tr, check_scenario(sc))
    assert m.ratios["ultimate"] < 0.01  # far inside the derived bound


def test_tracking_error_matches_the_design_prediction(design):
    """The design's tracking measure is the ideal loop's steady state. Its slowest mode decays
    at 0.043 1/s (heavy master damping slows the operator-driven common mode), so compare
    over the last period of an 80 s run: measured 0.00220 m against 0.00194 m predicted
    (+13 %: the rotational axis's k_g = 11 chatters; with a boundary layer +2.8 %)."""
    sc = design.scenario.replace(**{"simulation.duration": 80.0})
    tr = simulate(sc)
    last = tr.t >= 80.0 - 2 * np.pi
    e = np.linalg.norm(tr["xs"] - tr["xm"], axis=1)[last].max()
    assert e == pytest.approx(design.chosen.tracking, rel=0.2)


def test_weight_trades_bound_against_tracking(design):
    cands = design.candidates
    smallest_bound = choose(cands, 0.0)
    best_tracking = choose(cands, 1.0)
    assert smallest_bound.ultimate == min(c.ultimate for c in cands)
    assert best_tracking.tracking == min(c.tracking for c in cands)
    # a real trade-off: neither end is best at both
    assert smallest_bound.tracking > 10 * best_tracking.tracking
    assert best_tracking.ultimate > 2 * smallest_bound.ultimate
    middle = choose(cands, 0.5)
    assert any(c is middle for c in design.pareto) and middle is design.chosen
    assert smallest_bound.ultimate <= middle.ultimate <= best_tracking.ultimate
    # the front is sorted by bound with tracking falling
    bounds = [c.ultimate for c in design.pareto]
    tracks = [c.tracking for c in design.pareto]
    assert bounds == sorted(bounds) and tracks == sorted(tracks, reverse=True)
    assert any("<- chosen" in line for line in pareto_lines(design))


def test_passive_operator_design():
    d = design_gains(alpha_m=2.0, alpha_s=1.0, alpha_0=0.0, uncertainty=0.1)
    assert d.analysis.case == "passive" and d.analysis.holds
    assert d.analysis.bounds.ultimate == 0
    assert d.chosen.tracking == min(c.tracking for c in d.candidates)


def test_infeasible_settings_name_the_condition():
    with pytest.raises(ParameterError, match=r"design: no gains .* most often failing: B4"):
        design_gains(alpha_m=2.0, alpha_s=-100.0)


@pytest.mark.parametrize("kwargs, words", [
    ({"alpha_m": 0.0}, "alpha_m: expected 0.0 < alpha_m, got 0.0"),
    ({"lam": -1.0}, "lambda: expected 0.0 < lambda, got -1.0"),
    ({"delta": 1.0}, "delta: expected 0.0 < delta < 1.0, got 1.0"),
    ({"uncertainty": 1.0}, "uncertainty: expected 0.0 <= uncertainty < 1.0, got 1.0"),
    ({"weight": 2.0}, "weight: expected 0.0 <= weight <= 1.0, got 2.0"),
    ({"margin": -0.1}, "margin: expected 0.0 <= margin < 1.0, got -0.1"),
    ({"alpha_0": -1.0}, "alpha_0: expected 0.0 <= alpha_0, got -1.0"),
    ({"frequency": 0.0}, "frequency: expected 0.0 < frequency, got 0.0"),
    ({"M_ds": 0.0}, "M_ds: expected 0.0 < M_ds, got 0.0"),
    ({"alpha_s": math.nan}, "alpha_s: expected finite values"),
])
def test_bad_settings(kwargs, words):
    args = {"alpha_m": 2.0, "alpha_s": 1.0, **kwargs}
    with pytest.raises(ParameterError, match=words):
        design_gains(**args)


def test_too_much_uncertainty():
    with pytest.raises(ParameterError, match="too far from diagonal"):
        design_gains(alpha_m=2.0, alpha_s=1.0, uncertainty=0.6)
