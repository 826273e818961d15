"""The passivity-based Z-width (Colgate and Brown 1994) against its closed form, from the
Python API and from ``bilateral analyze --passive-z-width``."""

import json
import math

import numpy as np
import pytest

from bilateral.cli.main import main
from bilateral.errors import ParameterError
from bilateral.scenario import load_scenario
from bilateral.twoport.passive_zwidth import (
    closed_form_stiffness, max_passive_stiffness, passive_z_width, required_damping,
    spring_damper_wall, uncoupled_stiffness_limit,
)


@pytest.mark.parametrize("K, B, T", [(4000.0, 0.0, 1e-3), (100.0, 10.0, 1e-3),
                                     (2500.0, 0.3, 5e-4), (800.0, -0.7, 2e-3)])
def test_required_damping_is_kt_over_two_plus_b(K, B, T):
    need, theta = required_damping(spring_damper_wall(K, B, T), T)
    # B > 0 binds at theta = pi (on the grid: exact to rounding); B < 0 towards theta -> 0,
    # where the grid's first point pi / 4096 falls short by |B| theta^2 / 2 = 2.9e-7 |B|
    tol = 1e-12 * (K * T + abs(B)) + (3e-7 * abs(B) if B < 0 else 0.0)
    assert need == pytest.approx(K * T / 2 + abs(B), abs=tol)
    if B > 0:
        assert theta == pytest.approx(math.pi)


@pytest.mark.parametrize("b, T, B", [(2.0, 1e-3, 0.0), (2.0, 5e-4, 0.0), (2.0, 2e-3, 0.0),
                                     (2.0, 1e-3, 0.5), (0.3, 1e-3, -0.1), (2.0, 1e-3, 3.0),
                                     (0.0, 1e-3, 0.0)])
def test_stiffest_passive_wall_is_two_b_over_t(b, T, B):
    # bisection of the frequency-wise test (1e-12) against 2 (b - |B|) / T; for B < 0 the
    # grid's shortfall at theta -> 0 (2.9e-7 |B|) lets K exceed it by 2 (2.9e-7 |B|) / T
    K = max_passive_stiffness(b, T, B)
    ref = closed_form_stiffness(b, T, B)
    assert K == pytest.approx(ref, rel=1e-9, abs=6e-7 * abs(B) / T + 1e-12)
    if b > abs(B):
        # halving the period doubles it: Colgate and Brown's Z-width against the sample rate
        assert max_passive_stiffness(b, T / 2, B) == pytest.approx(2 * K, rel=1e-9,
                                                                   abs=1.2e-6 * abs(B) / T)


def test_stability_alone_allows_more_than_passivity():
    # the uncoupled device's exact sampled model: for B = 0 its limit exceeds 2 b / T by
    # b T / (6 M) relative (measured 3.33e-4 for 1 kg, 2 N s/m, 1 ms); a damping B > 0 raises
    # the stability limit towards 2 (b + B) / T while it lowers the passive one
    K_s = uncoupled_stiffness_limit(1.0, 2.0, 1e-3)
    assert K_s / 4000.0 - 1.0 == pytest.approx(2.0 * 1e-3 / 6.0, rel=0.01)
    assert uncoupled_stiffness_limit(1.0, 2.0, 1e-3, B=0.5) == pytest.approx(5000.0, rel=1e-3)
    assert max_passive_stiffness(2.0, 1e-3, 0.5) == pytest.approx(3000.0, rel=1e-9)
    assert uncoupled_stiffness_limit(1.0, 0.0, 1e-3) == 0.0


@pytest.mark.parametrize("call, match", [
    (lambda: max_passive_stiffness(-1.0, 1e-3), "damping: expected the device's damping b >= 0"),
    (lambda: max_passive_stiffness(1.0, 0.0), "dt: expected a finite sampling period > 0"),
    (lambda: max_passive_stiffness(1.0, 1e-3, np.inf), "wall_damping: expected a finite B"),
    (lambda: required_damping(spring_damper_wall(1.0, 0.0, 1e-3), np.nan),
     "dt: expected a finite sampling period"),
    (lambda: uncoupled_stiffness_limit(0.0, 1.0, 1e-3), "mass: expected a finite value > 0"),
    (lambda: uncoupled_stiffness_limit(1.0, -1.0, 1e-3), "damping: expected the device's"),
])
def test_bad_values_are_refused(call, match):
    with pytest.raises(ParameterError, match=match):
        call()


def test_the_scenario_rows():
    sc = load_scenario("mass-damper-pp")
    rows = passive_z_width(sc, [1e-3, 5e-4])
    # mass-damper-pp: b = 2 N s/m on the master; its rigid-contact wall K_p = 100 N/m,
    # K_d = 10 N s/m needs b >= 100 T / 2 + 10, far above 2: not passive by this bound
    assert [r["k_max"] for r in rows] == pytest.approx([4000.0, 8000.0], rel=1e-9)
    assert rows[0]["k_max_closed_form"] == 4000.0
    assert rows[0]["wall_required_damping"] == pytest.approx(10.05, rel=1e-12)
    assert not rows[0]["wall_passive"]
    assert rows[0]["k_stable_uncoupled"] > rows[0]["k_max"]
    assert passive_z_width(sc)[0]["dt"] == sc.simulation.dt
    with pytest.raises(ParameterError, match="passive_z_width: Colgate and Brown's bound is "
                                             "for the 1-DOF device"):
        passive_z_width(load_scenario("paper-fig5"))
    with pytest.raises(ParameterError, match="dt: expected a finite sampling period"):
        passive_z_width(sc, [-1e-3])


def test_cli_passive_z_width(tmp_path, capsys):
    out = tmp_path / "pz"
    assert main(["analyze", "mass-damper-pp", "--passive-z-width", "--sweep-dt", "1e-3,2e-3",
                 "--no-figures", "--points", "20", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "passive Z-width at dt = 0.002 s (b = 2 N s/m)" in text and "K_max 2000 N/m" in text
    data = json.loads((out / "analysis.json").read_text())
    assert [r["dt"] for r in data["passive_z_width"]] == [1e-3, 2e-3]
    # a planar scenario: one line, status 2, before any analysis
    assert main(["analyze", "paper-fig5", "--passive-z-width", "--out",
                 str(tmp_path / "no")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "expected master.robot = 'mass-damper'" in err[0]
    assert not (tmp_path / "no").exists()
    # without the option, --sweep-dt stays refused on the 1-DOF closed form
    assert main(["analyze", "mass-damper-pp", "--sweep-dt", "1e-3", "--no-figures", "--out",
                 str(tmp_path / "sw")]) == 2
    assert "expected --sine, or --sweep-dt with --passive-z-width" in capsys.readouterr().err
