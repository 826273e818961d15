"""``bilateral compare``: what it tells the user and what it leaves in its folder."""

from pathlib import Path

from bilateral.compare import comparison_markdown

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
