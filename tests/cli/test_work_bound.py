"""Every run's work is known and bounded before it starts; integers are integers."""

import pytest

import bilateral
from bilateral.cli.main import main
from bilateral.errors import ScenarioError


@pytest.mark.parametrize("value", ["1.7e16", "3.06e16", "2.0", "true"])
def test_substeps_must_be_an_integer(value, capsys):
    assert main(["run", "paper-fig4", "--set", f"simulation.substeps={value}", "--resolved"]) == 2
    err = capsys.readouterr().err
    assert "simulation.substeps" in err and "integer" in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("key", ["simulation.log_every", "seed",
                                 "simulation.max_integrator_steps"])
def test_every_integer_key_rejects_floats_and_booleans(key):
    for value in (3.0, True):
        with pytest.raises(ScenarioError, match=key.split(".")[-1]):
            bilateral.load_scenario("paper-fig4", overrides={key: value})


@pytest.mark.parametrize("key", ["simulation.duration", "simulation.dt", "interaction.alpha_s",
                                 "master.masses", "controllers.slave.phi"])
def test_a_number_given_as_a_boolean_is_rejected(key):
    with pytest.raises(ScenarioError, match=rf"{key}: expected a number, not a boolean"):
        bilateral.load_scenario("paper-fig4", overrides={key: [1.0, True, 1.0]
                                                         if key == "master.masses" else True})


def test_boolean_fields_still_take_booleans():
    s = bilateral.load_scenario("paper-fig4", overrides={"controllers.master.projection": False})
    assert s.controllers.master.projection is False


def test_work_above_the_bound_is_refused_with_the_estimate(capsys):
    # 1e6 s at 1 ms with 2 substeps: 2e9 integrator steps > the default 5e8
    args = ["run", "paper-fig4", "--resolved", "--set", "simulation.duration=1000000",
            "--set", "simulation.log_every=1000", "--set", "simulation.substeps=2"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "2,000,000,000 integrator steps" in err
    for key in ("simulation.duration", "simulation.substeps", "simulation.max_integrator_steps"):
        assert key in err
    # an explicit option raises the bound
    assert main(args + ["--set", "simulation.max_integrator_steps=2000000000"]) == 0


def test_the_bound_is_exact():
    ok = bilateral.load_scenario("paper-fig4", overrides={
        "simulation.max_integrator_steps": 20000 * 3, "simulation.substeps": 3})
    assert ok.simulation.n_steps * ok.simulation.substeps == 60000
    with pytest.raises(ScenarioError, match="60,000 integrator steps"):
        bilateral.load_scenario("paper-fig4", overrides={
            "simulation.max_integrator_steps": 59999, "simulation.substeps": 3})
