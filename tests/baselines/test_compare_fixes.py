"""``bilateral compare``: what it tells the user and what it leaves in its folder."""

import re
from pathlib import Path

import pytest

from bilateral.cli.main import main
from bilateral.compare import (
    UNCERTAINTY_RANGE,
    check_uncertainty,
    comparison_markdown,
    parse_uncertainties,
    with_controller,
)
from bilateral.errors import ScenarioError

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
