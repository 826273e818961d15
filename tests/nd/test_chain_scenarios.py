"""Chain-arm scenarios end to end: the built-ins from the CLI, refusals in one line, the docs'
robot example as a plug-in."""

import json
from pathlib import Path

import numpy as np
import pytest

from bilateral import load_scenario, simulate
from bilateral.cli.main import main
from bilateral.errors import ParameterError

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "docs" / "examples" / "elbow3_robot.py"

# a cold numba cache compiles the loop of each combination of parts and dimensions first
# (minutes on a loaded 2-core machine); warm, each test takes seconds
pytestmark = pytest.mark.timeout(1200)


# slow: each runs the CLI in a fresh specialisation (a minute or more of compilation on a cold
# cache); the default suite runs both scenarios' loops in test_closed_loop.py and below
@pytest.mark.slow
@pytest.mark.parametrize("name, d, n_m, n_s", [("puma560-fig4", 6, 6, 6),
                                               ("haptic3-puma560", 3, 3, 3)])
def test_a_builtin_chain_scenario_runs_from_the_cli(tmp_path, name, d, n_m, n_s):
    out = tmp_path / name
    assert main(["run", name, "--out", str(out), "--set", "simulation.duration=0.5"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok" and len(metrics["rms_position_error"]) == d
    header = (out / "trace.csv").read_text().splitlines()[0].split(",")
    assert header.count("qm_0") == 1 and f"qm_{n_m - 1}" in header and f"qm_{n_m}" not in header
    assert f"qs_{n_s - 1}" in header and f"xm_{d - 1}" in header and f"xm_{d}" not in header
    assert (out / "position.png").is_file()


# slow: the only default-suite user of the haptic3-puma560 loop (a minute or more of
# compilation on a cold cache); the default suite runs the chain loop on puma560-fig4
@pytest.mark.slow
def test_the_haptic_master_drives_the_arm_under_gravity():
    tr = simulate(load_scenario("haptic3-puma560", {"simulation.duration": 3.0}))
    assert tr.status == "ok"
    late = tr.t > 1.0
    # exact models: the slave follows within the sliding mode's band; the error is set by
    # the slave's target impedance driven by f_e (~0.1 N over K_ds = 20 N/m: millimetres)
    assert np.abs(tr["xs"] - tr["xm"])[late].max() < 1e-2
    assert np.abs(tr["xm"]).max() > 5e-3  # and the master does move


@pytest.mark.parametrize("overrides, message", [
    ({"slave": {"robot": "planar3r"}}, r"^slave\.robot: 'planar3r' \(the closed form\) runs "
                                       r"only with another 'planar3r'"),
    ({"master": {"robot": "haptic3"}, "slave": {"robot": "puma560"}},
     r"^slave\.task: the slave's task 'pose' has 6 dimensions and the master's 'position' 3"),
    ({"controllers.master.adaptation": "reference"}, r"^controllers\.master\.adaptation: "
                                                     r"'reference' is not available"),
    ({"controllers.master.theta0": [1.0] * 6}, r"^controllers\.master\.theta0: not available"),
    ({"controllers.master.gamma": [1.0] * 6}, r"^controllers\.master\.gamma: expected one "
                                              r"number"),
    ({"controllers.slave.K_d": [1.0, 2.0, 3.0]}, r"^controllers\.slave\.K_d: expected one "
                                                 r"number .* for a task of 6 dimensions"),
    ({"controllers.slave.k_g": [1.0, 2.0, 3.0]}, r"^controllers\.slave\.k_g: expected one "
                                                 r"number or 6"),
    ({"interaction.alpha_0.amplitude": [1.0, 0.0, 0.0]},
     r"^interaction\.alpha_0\.amplitude: expected one number or 6"),
])
def test_what_the_generic_loop_cannot_run_is_refused_in_one_line(overrides, message):
    data = {"master": {"robot": "puma560"}, "slave": {"robot": "puma560"}}
    for key in ("master", "slave"):
        if key in overrides:
            data[key] = overrides[key]
    rest = {k: v for k, v in overrides.items() if k not in ("master", "slave")}
    try:
        scenario = load_scenario("puma560-fig4", {**data, **rest})
    except ParameterError as exc:  # a key the scenario itself refuses
        pytest.fail(f"refused at loading: {exc}")
    with pytest.raises(ParameterError, match=message) as err:
        simulate(scenario)
    assert "\n" not in str(err.value)


def test_a_refusal_ends_the_cli_with_status_2(tmp_path, capsys):
    # every built-in pair runs on chain arms; a plug-in pair written for the planar arm only
    # does not, and says so in one line listing those that do
    pair = ROOT / "docs" / "examples" / "spring_damper_pair.py"
    code = main(["--plugin", str(pair), "run", "puma560-fig4", "--out", str(tmp_path / "x"),
                 "--set", 'controllers={kind = "spring-damper"}'])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].endswith(
        "controllers.kind: 'spring-damper' has no version for chain arms yet; expected one of "
        "proposed, model-based, position-position, position-force, four-channel")


@pytest.mark.slow
def test_the_robot_example_of_the_docs_runs_as_a_plugin(tmp_path):
    scenario = tmp_path / "elbow.toml"
    scenario.write_text('name = "elbow"\n[simulation]\nduration = 0.5\n'
                        '[master]\nrobot = "elbow3"\n[slave]\nrobot = "elbow3"\n'
                        'mass_error = 0.1\n')
    out = tmp_path / "run"
    assert main(["--plugin", str(EXAMPLE), "run", str(scenario), "--out", str(out),
                 "--no-figures"]) == 0
    assert json.loads((out / "metrics.json").read_text())["status"] == "ok"
    assert main(["--plugin", str(EXAMPLE), "list", "--parts"]) == 0


@pytest.mark.slow
def test_an_operator_of_3_vectors_is_refused_on_a_6d_task_and_runs_on_a_3d_one():
    from tests.parts.conftest import examples_loaded

    with examples_loaded():
        scenario = load_scenario("puma560-fig4", {"operator.kind": "spring"})
        with pytest.raises(ParameterError, match=r"^operator\.kind: 'spring' acts on "
                                                 r"3-vectors and the arms' task has 6"):
            simulate(scenario)
        tr = simulate(load_scenario("haptic3-puma560", {"operator.kind": "spring",
                                                        "simulation.duration": 0.2}))
        assert tr.status == "ok" and np.isfinite(tr["fh"]).all()


@pytest.mark.parametrize("command", [
    ["check", "puma560-fig4"],
    ["design", "--alpha-m", "1", "--alpha-s", "1", "--base", "puma560-fig4", "--out", "d.toml"],
])
def test_the_planar_only_commands_refuse_chain_arms_in_one_line(tmp_path, capsys, monkeypatch,
                                                                 command):
    monkeypatch.chdir(tmp_path)
    code = main(command)
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].endswith("is a chain arm, and this works on the planar 3R (robot = "
                            "'planar3r') only; bilateral run, batch, compare and simulate() "
                            "take chain arms (docs/chain-loop.md)")
