"""``bilateral compare``: what it tells the user and what it leaves in its folder."""

import json
import re
import warnings
from pathlib import Path

import pytest

from bilateral.cli.main import main
from bilateral.compare import (
    UNCERTAINTY_RANGE,
    check_uncertainty,
    compare,
    comparison_markdown,
    parse_uncertainties,
    run_comparison,
    with_controller,
)
from bilateral.errors import BilateralWarning, ScenarioError

REPO = Path(__file__).resolve().parents[2]


def _row(controller, u, rms):
    return {"controller": controller, "uncertainty": u, "status": "ok", "t_fail": None,
            "rms_position_error": rms, "max_position_error": rms, "rms_orientation_error": 0.0,
            "rms_force_error": 0.0, "rms_master_effort": 0.0, "rms_slave_effort": 0.0,
            "chattering_index": 0.0, "rms_eq6_deviation": None}


def test_verdicts_point_to_a_document_the_user_has():
    md = comparison_markdown([_row("proposed", 0.3, 1.0), _row("model-based", 0.3, 2.0)])
    assert "DESIGN" not in md
    line = next(x for x in md.splitlines() if x.startswith("Proposed against"))
    assert 'docs/baselines.md, "Model-based nonlinear impedance"' in line
    # the pointer names a section that exists
    assert "## Model-based nonlinear impedance" in (REPO / "docs" / "baselines.md").read_text(
        encoding="utf-8")


@pytest.mark.parametrize("text, shown", [("50", "50"), ("30", "30"), ("2.0000001", "2.0000001"),
                                         ("-0.9", "-0.9"), ("-0.95", "-0.95"), ("nan", "nan"),
                                         ("-inf", "-inf")])
def test_uncertainty_outside_the_range_is_rejected(text, shown):
    with pytest.raises(ScenarioError, match=rf"^--uncertainty: expected levels -0\.9 < u <= 2 "
                                            rf"\(true masses = nominal \(1 \+ u\); 30 % is 0\.3\), "
                                            rf"got {re.escape(shown)}$"):
        parse_uncertainties(f"0,{text}")


def test_uncertainty_range_ends():
    lo, hi = UNCERTAINTY_RANGE
    assert parse_uncertainties([hi, -0.8999, 0.0]) == (2.0, -0.8999, 0.0)
    assert check_uncertainty(hi) == hi
    with pytest.raises(ScenarioError, match="got -0.9$"):
        check_uncertainty(lo)


def test_with_controller_checks_the_uncertainty_range():
    with pytest.raises(ScenarioError, match=r"--uncertainty: expected levels -0\.9 < u <= 2 .* "
                                            r"got 50$"):
        with_controller("paper-fig5", "proposed", 50)


def test_cli_rejects_a_percentage_typed_as_uncertainty(tmp_path, capsys):
    out = tmp_path / "cmp"
    rc = main(["compare", "paper-fig5", "--controllers", "proposed", "--uncertainty", "0,50",
               "--out", str(out)])
    assert rc == 2
    err = capsys.readouterr().err
    assert err == ("bilateral: error: --uncertainty: expected levels -0.9 < u <= 2 (true masses "
                   "= nominal (1 + u); 30 % is 0.3), got 50\n")
    assert not out.exists()


TINY = {"simulation.duration": 0.05}
REPLACED = ("--uncertainty 0, 0.3 replaces the scenario's own master.mass_error = 0.3 and "
            "slave.mass_error = 0.3: at each level both true plants get mass_error = u")


def test_compare_warns_when_levels_replace_the_scenarios_mass_error(tmp_path):
    with pytest.warns(BilateralWarning, match=f"^{re.escape(REPLACED)}$") as record:
        res = compare("paper-fig5", "proposed", "0,0.3", tmp_path, figures=False,
                      overrides=TINY)
    assert len(record) == 1
    assert record[0].filename == __file__  # stacklevel: the caller's line
    assert res["replaced_mass_error"] == {"master.mass_error": 0.3, "slave.mass_error": 0.3}
    done = json.loads((tmp_path / "comparison.json").read_text(encoding="utf-8"))
    assert done["replaced_mass_error"] == {"master.mass_error": 0.3, "slave.mass_error": 0.3}
    assert f"{REPLACED}.\n" in (tmp_path / "comparison.md").read_text(encoding="utf-8")


def test_run_comparison_warns_too_and_names_per_link_values():
    with pytest.warns(BilateralWarning, match=r"master\.mass_error = \[0\.3, 0, 0\.1\] and "
                                              r"slave\.mass_error = 0\.3:") as record:
        run_comparison("paper-fig5", "proposed", "0",
                       overrides={**TINY, "master.mass_error": [0.3, 0.0, 0.1]})
    assert record[0].filename == __file__


@pytest.mark.parametrize("overrides, levels", [
    ({"master.mass_error": 0.0, "slave.mass_error": 0.0}, "0,0.3"),  # an exact model
    ({}, "0.3"),  # the scenario's own level alone: nothing is replaced
])
def test_no_warning_when_nothing_of_the_scenario_is_replaced(tmp_path, overrides, levels):
    with warnings.catch_warnings():
        warnings.simplefilter("error", BilateralWarning)
        res = compare("paper-fig5", "proposed", levels, tmp_path, figures=False,
                      overrides={**TINY, **overrides})
    assert res["replaced_mass_error"] == {}
    done = json.loads((tmp_path / "comparison.json").read_text(encoding="utf-8"))
    assert done["replaced_mass_error"] == {}
    assert "replaces" not in (tmp_path / "comparison.md").read_text(encoding="utf-8")


def test_cli_prints_the_replacement_as_one_warning_line(tmp_path, capsys):
    rc = main(["compare", "paper-fig5", "--controllers", "proposed", "--uncertainty", "0,0.3",
               "--out", str(tmp_path), "--no-figures", "--set", "simulation.duration=0.05"])
    assert rc == 0
    err = capsys.readouterr().err
    assert err == f"bilateral: warning: {REPLACED}\n"


def _files(out):
    return sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())


def test_no_figures_leaves_no_figure_of_an_earlier_comparison(tmp_path, capsys):
    out = tmp_path / "cmp"
    args = ["compare", "paper-fig5", "--controllers", "proposed,model-based", "--uncertainty",
            "0,0.3", "--out", str(out), "--set", "simulation.duration=0.05"]
    assert main(args) == 0
    assert "tracking_error_u0.30.png" in _files(out)
    (out / "notes.txt").write_text("mine")  # not compare's: stays
    assert main(args + ["--no-figures", "--force"]) == 0
    capsys.readouterr()
    assert _files(out) == ["comparison.csv", "comparison.json", "comparison.md", "notes.txt",
                           "scenarios/model-based_u0.00.toml", "scenarios/model-based_u0.30.toml",
                           "scenarios/proposed_u0.00.toml", "scenarios/proposed_u0.30.toml"]
    done = json.loads((out / "comparison.json").read_text(encoding="utf-8"))
    assert not [f for f in done["files"] if f.endswith(".png")]


def test_another_comparison_replaces_every_file_of_the_earlier_one(tmp_path):
    compare("paper-fig5", "proposed,model-based", "0.3", tmp_path, overrides=TINY)
    # an earlier version's file, listed in comparison.json under a name compare no longer uses
    done = json.loads((tmp_path / "comparison.json").read_text(encoding="utf-8"))
    done["files"].append("legacy_overlay.png")
    (tmp_path / "comparison.json").write_text(json.dumps(done), encoding="utf-8")
    (tmp_path / "legacy_overlay.png").write_bytes(b"old")
    res = compare("paper-fig5", "four-channel", "0.3", tmp_path, figures=False, force=True,
                  overrides=TINY)
    assert _files(tmp_path) == sorted(res["files"] + ["comparison.json"])
    assert _files(tmp_path) == ["comparison.csv", "comparison.json", "comparison.md",
                                "scenarios/four-channel_u0.30.toml"]


def test_figures_of_an_interrupted_comparison_are_removed(tmp_path):
    # an interrupted comparison leaves no comparison.json, only some of its files
    (tmp_path / "scenarios").mkdir()
    for name in ("force_error_um0.50.png", "scenarios/proposed_u1.00.toml", "comparison.md"):
        (tmp_path / name).write_bytes(b"old")
    (tmp_path / "force_error_summary.png").write_bytes(b"mine")  # not a name compare gives
    compare("paper-fig5", "proposed", "0.3", tmp_path, figures=False, overrides=TINY)
    assert _files(tmp_path) == ["comparison.csv", "comparison.json", "comparison.md",
                                "force_error_summary.png", "scenarios/proposed_u0.30.toml"]
    assert (tmp_path / "comparison.md").read_bytes() != b"old"


def test_levels_that_would_share_their_files_are_refused(tmp_path):
    with pytest.raises(ScenarioError, match=r"^--uncertainty: levels 0\.101 and 0\.104 would "
                                            r"share the files \*_u0\.10; expected levels that "
                                            r"differ in the first two decimals$"):
        compare("paper-fig5", "proposed", "0.101,0.3,0.104", tmp_path / "x",
                overrides={**TINY, "master.mass_error": 0.0, "slave.mass_error": 0.0})
    assert not (tmp_path / "x").exists()
