"""Selecting a controller: names, parameters, and the messages that reject bad ones."""

import pytest

from bilateral.compare import parse_controllers, parse_uncertainties, plot_overlay, with_controller
from bilateral.controllers.common import compensation_code, nonnegative_diagonal
from bilateral.controllers.four_channel import FourChannel
from bilateral.errors import ParameterError, ScenarioError
from bilateral.robots.planar3r import Planar3R
from bilateral.scenario import CONTROLLER_KINDS, ControllersSpec, load_scenario, validate_scenario

VALID = "proposed, model-based, position-position, position-force, four-channel"
TABLE = {"position-position": "position_position", "position-force": "position_force",
         "four-channel": "four_channel"}


def _ctrl(**controllers):
    return validate_scenario({"controllers": controllers})


def test_every_kind_builds_and_round_trips():
    for kind in CONTROLLER_KINDS:
        sc = with_controller("paper-fig5", kind)
        assert sc.controllers.kind == kind
        again = validate_scenario(sc.resolved())
        assert again.sha256() == sc.sha256()
        assert set(sc.resolved()["controllers"]) == {"kind", *ControllersSpec.reads(kind)}


def test_model_based_keeps_only_the_impedance_targets():
    sc = with_controller("paper-fig5", "model-based")
    assert sc.resolved()["controllers"]["master"] == {"M_d": 1.0, "B_d": 10.0, "K_d": 4.0}
    assert sc.resolved()["controllers"]["slave"] == {"M_d": 1.0, "B_d": 20.0, "K_d": 20.0}


def test_unknown_kind_lists_the_valid_ones():
    with pytest.raises(ScenarioError, match="controllers.kind: input should be 'proposed', "
                                            "'model-based', 'position-position', "
                                            "'position-force' or 'four-channel'"):
        _ctrl(kind="pd")
    with pytest.raises(ScenarioError, match=f"unknown controller pair 'pd'; expected one of {VALID}"):
        ControllersSpec.reads("pd")


@pytest.mark.parametrize("kind, key, valid", [
    ("position-position", "kq", "kp, kd, b_m, b_s, compensation, M_n"),
    ("position-force", "kf", "kp, kd, k_f, b_m, compensation, M_n"),
    ("four-channel", "C5", "K_m, B_m, K_s, B_s, M_n, c5, c6"),
])
def test_unknown_parameter_lists_the_valid_ones(kind, key, valid):
    table = TABLE[kind]
    with pytest.raises(ScenarioError, match=f"controllers.{table}.{key}: unknown key.*"
                                            f"expected one of {valid}"):
        _ctrl(kind=kind, **{table: {key: 1.0}})


@pytest.mark.parametrize("kind, table, key, takes", [
    ("proposed", "four_channel", "K_m", r"'proposed' takes \[controllers.master\] and "
                                        r"\[controllers.slave\]"),
    ("model-based", "master", "gamma", r"'model-based' takes M_d, B_d, K_d of "
                                       r"\[controllers.master\]"),
    ("position-force", "slave", "k_g", r"'position-force' takes \[controllers.position_force\]"),
    ("four-channel", "position_position", "kp", r"'four-channel' takes "
                                                r"\[controllers.four_channel\]"),
])
def test_parameter_of_another_kind_is_rejected(kind, table, key, takes):
    with pytest.raises(ScenarioError, match=f"controllers: {table}.{key} is given, but kind = "
                                            f"'{kind}' does not use it; {takes}"):
        _ctrl(kind=kind, **{table: {key: 1.0}})


def test_switching_kind_with_set_names_the_offending_parameter():
    # paper-fig5 gives [controllers.master] (M_d ... gamma); the first, alphabetically, is named
    with pytest.raises(ScenarioError, match="master.B_d is given, but kind = 'four-channel'.*"
                                            "set kind = 'proposed' or 'model-based'"):
        load_scenario("paper-fig5", {"controllers.kind": "four-channel"})


@pytest.mark.parametrize("kind, params, match", [
    ("position-position", {"b_m": -1.0}, "position_position.b_m: expected values >= 0"),
    ("position-position", {"kp": [1.0, -1.0, 1.0]}, "position_position.kp: expected a positive "
                                                    "definite"),
    ("position-position", {"compensation": "full"}, "compensation: input should be 'none', "
                                                    "'coriolis' or 'inverse-dynamics'"),
    ("position-force", {"k_f": float("nan")}, "position_force.k_f: expected finite"),
    ("position-force", {"M_n": 0.0}, "position_force.M_n: expected a positive definite"),
    ("four-channel", {"c5": -1.5}, "four_channel.c5: expected a finite value >= -1"),
    ("four-channel", {"c5": -1.0, "c6": -1.0}, "four_channel: c5, c6: expected at most one"),
])
def test_bad_values_are_rejected(kind, params, match):
    with pytest.raises(ScenarioError, match=match):
        _ctrl(kind=kind, **{TABLE[kind]: params})


def test_packing_checks():
    arm = Planar3R()
    with pytest.raises(ParameterError, match="c6: expected a value >= -1"):
        FourChannel(1.0, 1.0, 1.0, 1.0, 1.0, 0.0, -2.0, arm.theta, arm.theta, arm.kin, arm.kin)
    with pytest.raises(ParameterError, match="c5, c6: expected at most one of them = -1"):
        FourChannel(1.0, 1.0, 1.0, 1.0, 1.0, -1.0, -1.0, arm.theta, arm.theta, arm.kin,
                    arm.kin)
    with pytest.raises(ParameterError, match="compensation: expected one of none, coriolis, "
                                             "inverse-dynamics"):
        compensation_code("full")
    with pytest.raises(ParameterError, match=r"b_s: expected values >= 0, got \[1.0, -1.0, 1.0\]"):
        nonnegative_diagonal("b_s", [1.0, -1.0, 1.0])


def test_compare_inputs():
    assert parse_controllers("proposed, four-channel") == ("proposed", "four-channel")
    assert parse_uncertainties("0,0.15, 0.3") == (0.0, 0.15, 0.3)
    with pytest.raises(ScenarioError, match=f"--controllers: unknown controller 'pp'; "
                                            f"expected one of {VALID}"):
        parse_controllers("proposed,pp")
    with pytest.raises(ScenarioError, match="--controllers: expected a comma-separated list"):
        parse_controllers(" , ")
    with pytest.raises(ScenarioError, match="--controllers: expected each controller once"):
        parse_controllers("proposed,proposed")
    with pytest.raises(ScenarioError, match="--uncertainty: expected numbers such as 0,0.15,0.3, "
                                            "got 'x'"):
        parse_uncertainties("0,x")
    with pytest.raises(ScenarioError, match="--uncertainty: expected levels -0.9 < u <= 2"):
        parse_uncertainties("-1")
    with pytest.raises(ScenarioError, match="--uncertainty: expected levels -0.9 < u <= 2"):
        parse_uncertainties("inf")
    with pytest.raises(ScenarioError, match="--uncertainty: expected at least one value"):
        parse_uncertainties("")
    with pytest.raises(ScenarioError, match="--uncertainty: expected each level once"):
        parse_uncertainties("0.3,0.3")


def test_with_controller_checks():
    with pytest.raises(ScenarioError, match="master.true_masses: is set, and overrides the "
                                            "uncertainty level"):
        with_controller("paper-fig5", "proposed", 0.3,
                        overrides={"master.true_masses": [1.0, 1.0, 2.0]})
    with pytest.raises(ScenarioError, match="controllers: expected a table"):
        with_controller({"controllers": 3}, "proposed")
    with pytest.raises(ScenarioError, match="unknown controller 'x'"):
        with_controller("paper-fig5", "x")
    sc = with_controller("paper-fig5", "position-force", 0.15)
    assert sc.master.mass_error == sc.slave.mass_error == 0.15


def test_plot_overlay_rejects_unknown_signal():
    with pytest.raises(ValueError, match="signal: expected 'error' or 'force', got 'speed'"):
        plot_overlay({}, "speed")


@pytest.mark.parametrize("kind", ["proposed", "model-based", "four-channel"])
def test_a_scenario_pickles_and_copies_to_an_equal_one(kind):
    # process pools and clusters ship scenarios by pickle; [controllers] is a generated model
    import copy
    import pickle

    sc = with_controller("paper-fig5", kind)
    for other in (pickle.loads(pickle.dumps(sc)), copy.deepcopy(sc)):
        assert other == sc and other.sha256() == sc.sha256()
