"""The 1-DOF mass-damper as a robot of the simulator, and its two-port against the classic
closed form (``robot = "mass-damper"``, :mod:`bilateral.twoport.onedof_scenario`)."""

import json

import numpy as np
import pytest

from bilateral import load_scenario, simulate
from bilateral.cli.main import main
from bilateral.compare.scenarios import with_controller
from bilateral.errors import ParameterError, ScenarioError
from bilateral.robots.registry import ROBOTS
from bilateral.twoport import analyze
from bilateral.twoport.hybrid import transmitted_impedance
from bilateral.twoport.onedof import hybrid_closed_form, hybrid_network
from bilateral.twoport.onedof_scenario import (
    closed_loop_model, pair_of, sine_identification, terminations,
)

NAME = "mass-damper-pp"


@pytest.fixture(scope="module")
def sc():
    return load_scenario(NAME)


def test_the_robot_is_registered_and_the_scenario_maps_to_the_pair(sc):
    assert "mass-damper" in ROBOTS.names()
    p = pair_of(sc)
    assert (p.M_m, p.M_s, p.B_m, p.B_s, p.K_p, p.K_d, p.b_m, p.b_s, p.delay) == (
        1.0, 1.0, 2.0, 2.0, 100.0, 10.0, 2.0, 2.0, 0.0)
    heavy = pair_of(load_scenario(NAME, {"slave.mass_error": 0.5}))
    assert heavy.M_s == pytest.approx(1.5)   # the true plant, which the closed form models


@pytest.mark.slow   # a cold compilation of the 1-DOF loop (minutes), as every chain-arm run
def test_the_simulated_axis_is_a_mass_with_damping(sc):
    # the free master alone (no coupling force, no local damping, no operator stiffness):
    # M v' = a sin(w t) - (B + alpha_m) v, both terms inside the RK4 integration, whose steady
    # state is a / (j w M + B + alpha_m). Measured 4.1e-5 relative (w dt = 3e-3); the bound
    # 1e-4 still fails a term held over the tick (half a tick of lag): b_m v with b_m = 2
    # gives 4.5e-4 here, which is why b_m = 0.
    s = load_scenario(NAME, {"controllers.position_position.kp": 1e-9,
                             "controllers.position_position.kd": 1e-9,
                             "controllers.position_position.b_m": 0.0,
                             "interaction.lambda": 1e-9, "interaction.alpha_s": 0.0,
                             "interaction.alpha_0.frequency": 3.0,
                             "simulation.duration": 6.0, "simulation.log_every": 1})
    tr = simulate(s)
    assert tr.status == "ok" and tr["xm"].shape == (6001, 1) and tr["vs"].shape == (6001, 1)
    t, v = tr.t, tr["vm"][:, 0]
    sel = t >= 6.0 - 2 * np.pi / 3.0 * 2
    M = np.column_stack([np.sin(3 * t[sel]), np.cos(3 * t[sel]), np.ones(sel.sum())])
    c = np.linalg.lstsq(M, v[sel], rcond=None)[0]
    want = 1.0 / (3j * 1.0 + 2.0 + 2.0)   # B = 2, alpha_m = 2
    assert abs((c[0] + 1j * c[1]) - want) / abs(want) < 1e-4


def test_closed_form_two_port_and_the_terminated_model(sc):
    w = np.logspace(-1, 3, 41)
    an = analyze(sc, w=w)
    assert an.H.shape == (41, 2, 2) and an.Z_t.shape == (41, 1, 1)
    # the closed form equals the network's equations solved numerically (independent route)
    np.testing.assert_allclose(an.H, hybrid_network(an.pair, w), rtol=1e-9)
    # the terminated state-space model: v_h = alpha_0 / (Z_t + Z_h)
    Zh, Ze = terminations(sc, w)
    vh = np.asarray(closed_loop_model(sc)(1j * w))[0, 0]
    np.testing.assert_allclose(vh, 1.0 / (an.Z_t[:, 0, 0] + Zh), rtol=1e-9)
    assert an.max_real_pole() < 0
    # no delay: h12 h21 = -h22^2 ... and Llewellyn with the precondition holds (P-P with
    # damping is passive)
    checks = {c: v for c, _, v in an.verdicts()}
    assert checks["h11, h22 poles in the open left half plane"] == "holds"
    assert checks["Llewellyn, axis x"] == "holds"
    data = json.loads(json.dumps(an.to_dict()))
    assert data["model"] == "1-DOF closed form" and len(data["w"]) == 41


def test_delayed_terminated_model_matches_the_exact_delay_at_low_w_T():
    s = load_scenario(NAME, {"channel.kind": "delay", "channel.delay": 0.01})
    w = np.logspace(-1, 1.5, 12)            # w T <= 0.32: a 6th-order Pade to ~1e-9
    an = analyze(s, w=w)
    Zh, _ = terminations(s, w)
    vh = np.asarray(closed_loop_model(s)(1j * w))[0, 0]
    np.testing.assert_allclose(vh, 1.0 / (an.Z_t[:, 0, 0] + Zh), rtol=1e-7)


def test_parts_without_a_closed_form():
    with pytest.raises(ParameterError, match=r"controllers.kind = 'model-based' has no "
                                             r"closed-form two-port on the 1-DOF axis"):
        analyze(with_controller(NAME, "model-based"))
    with pytest.raises(ParameterError, match=r"compensation = 'inverse-dynamics'.*expected "
                                             r"'none'"):
        analyze(load_scenario(NAME, {"controllers.position_position.compensation":
                                     "inverse-dynamics"}))


def test_pose_and_sine_identification_errors(sc):
    with pytest.raises(ParameterError, match=r"pose: the 1-DOF mass-damper pair is linear"):
        analyze(sc, pose=[0.3, 1.4, -0.9])
    with pytest.raises(ParameterError, match=r"interaction.alpha_s: expected an environment"):
        sine_identification(load_scenario(NAME, {"interaction.alpha_s": 0.0}), [5.0])
    with pytest.raises(ParameterError, match=r"expected both 'mass-damper'"):
        pair_of(load_scenario("paper-fig5"))


@pytest.mark.parametrize("table, match", [
    ({"mass": 0.0}, r"master\.mass: .*expected a value > 0"),
    ({"damping": -1.0}, r"master\.damping: .*expected a finite value >= 0"),
    ({"q0": [0.0, 1.0]}, r"master\.q0: .*expected 1 value"),
    ({"mass_error": -1.0}, r"master\.mass_error: .*expected a value > -1"),
])
def test_bad_tables(table, match):
    with pytest.raises(ScenarioError, match=match):
        load_scenario(NAME, {"master": {"robot": "mass-damper", **table}})


def _identified_error(s, w_list):
    Hs = sine_identification(s, w_list)
    Hc = hybrid_closed_form(pair_of(s), w_list)
    return np.abs(Hs - Hc) / np.abs(Hc)


@pytest.mark.slow
def test_simulated_pp_reproduces_the_closed_form_hybrid_matrix(sc):
    # the sampled loop holds each command over the tick and the master differentiates the
    # received x_s backwards: half a tick each, a relative error of about w dt / 2 per lag.
    # Measured 0.13 to 0.57 w dt at 5 rad/s, so the bound is w dt.
    w = [5.0]
    err = _identified_error(sc, w)
    assert np.all(err < w[0] * sc.simulation.dt), err


@pytest.mark.slow
def test_simulated_pp_reproduces_the_closed_form_over_frequencies_and_delay(sc):
    # measured on mass-damper-pp: at most 0.51 w dt at 1 rad/s, 0.93 w dt at 20 rad/s
    w = [1.0, 20.0]
    err = _identified_error(sc, w)
    assert np.all(err < np.array(w)[:, None, None] * sc.simulation.dt), err
    # over a 10 ms delay each way (the closed form's D = exp(-j w T), exact)
    s = load_scenario(NAME, {"channel.kind": "delay", "channel.delay": 0.01})
    err = _identified_error(s, [5.0])
    assert np.all(err < 5.0 * s.simulation.dt), err


def test_cli_analyze(tmp_path, capsys):
    out = tmp_path / "an"
    assert main(["analyze", NAME, "--out", str(out), "--points", "9", "--no-figures"]) == 0
    data = json.loads((out / "analysis.json").read_text())
    assert data["pair"]["K_p"] == 100.0 and len(data["w"]) == 9
    assert "1-DOF mass-damper pair" in capsys.readouterr().out
    for args, words in ((["--delay-boundary", "30"], "delay_boundary: the 1-DOF closed form"),
                        (["--sweep-dt", "1e-3"], "sweep_dt, sweep_delay: the 1-DOF"),
                        (["--pose", "0.3,1.4,-0.9"], "pose: the 1-DOF mass-damper pair")):
        assert main(["analyze", NAME, "--out", str(tmp_path / "x"), "--no-figures",
                     *args]) == 2
        err = capsys.readouterr().err.strip()
        assert words in err and len(err.splitlines()) == 1


@pytest.mark.slow
def test_cli_run(tmp_path, capsys):
    assert main(["run", NAME, "--out", str(tmp_path / "run"), "--no-figures",
                 "--set", "simulation.duration=1"]) == 0
    assert "rms position error [" in capsys.readouterr().out
