"""Settings that used to be accepted and silently replaced or ignored (docs/cli.md): each is now
either refused with one line naming both keys, or warned about, once, with one line on stderr
(a ``BilateralWarning`` in the Python API)."""

from __future__ import annotations

import warnings

import pytest

from bilateral import load_scenario
from bilateral.cli.main import main
from bilateral.errors import BilateralWarning, ScenarioError

SHORT = ["--set", "simulation.duration=0.2"]


def _warnings(err: str) -> list[str]:
    return [line for line in err.splitlines() if line.startswith("bilateral: warning: ")]


# ---------------------------------------------------------------- true_masses with mass_error

def test_true_masses_with_a_mass_error_is_refused_naming_both():
    with pytest.raises(ScenarioError, match=r"^master\.true_masses: given together with "
                                            r"mass_error = 0\.3 in the same table; expected one "
                                            r"of the two"):
        load_scenario("paper-fig4", {"master.true_masses": [1.3, 1.3, 1.3]})


def test_true_masses_alone_and_its_resolved_file_load(tmp_path):
    sc = load_scenario("paper-fig4", {"master.mass_error": 0.0,
                                      "master.true_masses": [1.3, 1.3, 1.3]})
    # the resolved scenario writes mass_error = 0.0 beside true_masses: that is no conflict
    (tmp_path / "r.toml").write_text(sc.to_toml())
    assert load_scenario(tmp_path / "r.toml") == sc


# ---------------------------------------------------------------- phi with sign switching

def test_phi_with_sign_switching_warns_in_the_api():
    with pytest.warns(BilateralWarning, match=r"controllers\.slave\.phi = 0\.1 is given with "
                                              r"switching = \"sign\", which does not read it"):
        load_scenario("paper-fig4", {"controllers.slave.phi": 0.1})


def test_phi_with_saturation_or_the_default_phi_does_not_warn(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error", BilateralWarning)
        load_scenario("paper-fig4", {"controllers.slave.phi": 0.1,
                                     "controllers.slave.switching": "saturation"})
        sc = load_scenario("paper-fig4")  # sign, phi left at its default
        # its resolved file holds phi = 0.05 beside sign: read back, still no warning
        (tmp_path / "r.toml").write_text(sc.to_toml())
        load_scenario(tmp_path / "r.toml")


def test_phi_with_sign_switching_is_one_warning_line_from_the_cli(tmp_path, capsys):
    assert main(["run", "paper-fig4", "--out", str(tmp_path / "o"), "--no-figures", *SHORT,
                 "--set", "controllers.slave.phi=0.1"]) == 0
    err = capsys.readouterr().err
    assert _warnings(err) == [
        'bilateral: warning: controllers.slave.phi = 0.1 is given with switching = "sign", '
        'which does not read it; set switching = "saturation" for a boundary layer of width '
        'phi, or remove phi']
    assert err.count("\n") == 1


# ---------------------------------------------------------------- batch --workers

def test_more_workers_than_cores_are_capped_with_a_warning(tmp_path, capsys):
    from bilateral.batch import default_workers

    cores = default_workers()
    assert main(["batch", "paper-fig4", "--out", str(tmp_path / "b"), *SHORT, "--workers",
                 str(cores + 62)]) == 0
    err = capsys.readouterr().err
    assert err == (f"bilateral: warning: --workers {cores + 62}: this machine runs {cores} "
                   f"threads at once (its cores); using {cores}\n")
    assert (tmp_path / "b" / "batch.csv").is_file()


def test_workers_within_the_cores_do_not_warn(tmp_path, capsys):
    assert main(["batch", "paper-fig4", "--out", str(tmp_path / "b"), *SHORT, "--workers",
                 "1"]) == 0
    assert capsys.readouterr().err == ""


# ---------------------------------------------------------------- design --base

BASE = """name = "mine"
[simulation]
duration = 2.0
[master]
mass_error = 0.1
[slave]
mass_error = 0.1
[interaction.alpha_0]
amplitude = 0.5
phase = 0.25
"""


def test_design_names_the_base_values_it_replaces(tmp_path):
    from bilateral.stability.design import design_gains

    (tmp_path / "mine.toml").write_text(BASE)
    with pytest.warns(BilateralWarning) as caught:
        d = design_gains(2.0, 1.0, base=tmp_path / "mine.toml")
    assert len(caught) == 1
    assert str(caught[0].message) == (
        "design: replaces values of the base scenario 'mine': interaction.alpha_0.amplitude = "
        "0.5 by 1 (alpha_0), interaction.alpha_0.phase = 0.25 by 0 (the design's alpha_0 is A "
        "sin(w t)), master.mass_error = 0.1 by 0.3 (uncertainty), slave.mass_error = 0.1 by 0.3 "
        "(uncertainty)")
    assert d.scenario.simulation.duration == 2.0  # what the design does not set is kept


def test_design_cli_warns_once_with_the_options_as_typed(tmp_path, capsys):
    (tmp_path / "mine.toml").write_text(BASE)
    assert main(["design", "--alpha-m", "2", "--alpha-s", "1", "--base",
                 str(tmp_path / "mine.toml"), "--out", str(tmp_path / "d.toml")]) == 0
    err = capsys.readouterr().err
    assert len(_warnings(err)) == 1 and err.count("\n") == 1, err
    assert "interaction.alpha_0.amplitude = 0.5 by 1 (--alpha-0)" in err
    assert "master.mass_error = 0.1 by 0.3 (--uncertainty)" in err


def test_design_given_the_base_values_does_not_warn(tmp_path, capsys):
    (tmp_path / "mine.toml").write_text(BASE.replace("phase = 0.25\n", ""))
    assert main(["design", "--alpha-m", "2", "--alpha-s", "1", "--base",
                 str(tmp_path / "mine.toml"), "--alpha-0", "0.5", "--uncertainty", "0.1",
                 "--out", str(tmp_path / "d.toml")]) == 0
    assert capsys.readouterr().err == ""


def test_design_on_the_default_base_does_not_warn():
    # the default base only supplies arms and simulation settings: nothing of the user's is
    # replaced, whatever alpha_0 and uncertainty are asked for
    from bilateral.stability.design import design_gains

    with warnings.catch_warnings():
        warnings.simplefilter("error", BilateralWarning)
        d = design_gains(2.0, 1.0, alpha_0=0.0, uncertainty=0.1)
    assert d.scenario.interaction.alpha_0.amplitude == 0.0


def test_design_on_a_base_of_another_controller_pair(tmp_path, capsys):
    # the base's tables belong to another pair: the design starts from the proposed pair's
    # defaults, and says that it replaced the kind
    (tmp_path / "pp.toml").write_text('name = "pp"\n[controllers]\nkind = "position-position"\n'
                                      "[master]\nmass_error = 0.3\n[slave]\nmass_error = 0.3\n")
    assert main(["design", "--alpha-m", "2", "--alpha-s", "1", "--base",
                 str(tmp_path / "pp.toml"), "--out", str(tmp_path / "d.toml")]) == 0
    err = capsys.readouterr().err
    assert err == ("bilateral: warning: design: replaces values of the base scenario 'pp': "
                   "controllers.kind = 'position-position' by 'proposed' (the design is for the "
                   "proposed pair)\n")
    assert load_scenario(tmp_path / "d.toml").controllers.kind == "proposed"
