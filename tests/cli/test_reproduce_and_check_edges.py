"""Edges of reproduce, metrics and check found by review."""

import numpy as np

from bilateral import compute_metrics, load_scenario, simulate
from bilateral.cli.main import main


def test_reproduce_refuses_a_complete_reproduction(tmp_path, capsys):
    # summary.json, written last, marks a complete reproduction (docs/cli.md); a folder
    # without it is an interrupted one, rerun in place (tests/cli/test_policy.py)
    out = tmp_path / "rep"
    out.mkdir()
    (out / "report.md").write_text("# OLD REPORT\n")
    (out / "summary.json").write_text("{}\n")
    assert main(["reproduce", "--out", str(out)]) == 2
    assert "holds a reproduction (summary.json)" in capsys.readouterr().err
    assert (out / "report.md").read_text() == "# OLD REPORT\n"  # untouched
    assert (out / "summary.json").read_text() == "{}\n"


def test_chattering_index_needs_every_tick():
    s = load_scenario("paper-fig4", {"simulation.duration": 2.0})
    full = compute_metrics(simulate(s))["chattering_index"]
    decimated = compute_metrics(simulate(s.replace(**{"simulation.log_every": 10})))
    assert full > 0
    assert decimated["chattering_index"] is None  # a decimated log would alias it
    assert decimated["steps"] == 201  # every 10th of 2000 ticks, and the end


def test_check_of_an_unbounded_loop_fails_instead_of_erroring(capsys):
    # alpha_s = -30: the ideal closed loop grows without bound; every condition that depends
    # on bounded signals fails, and check says so with status 1 (not bad input, 2)
    assert main(["check", "paper-fig4", "--set", "interaction.alpha_s=-30"]) == 1
    out = capsys.readouterr()
    assert "FAILS" in out.out and "unbounded" in out.out
    assert "Warning" not in out.err


def test_duration_covered():
    import bilateral

    ok = compute_metrics(simulate(load_scenario("paper-fig4", {"simulation.duration": 5.0})))
    assert ok["duration_s"] == 5.0
    bad = compute_metrics(simulate(load_scenario("paper-fig7", {"interaction.alpha_s": -4.0})))
    assert bad["duration_s"] == bad["t_fail"] and bad["status"] == "diverged"
    # the batch path is part of the public API and gives the single path's trace
    s = load_scenario("paper-fig4", {"simulation.duration": 1.0})
    np.testing.assert_array_equal(bilateral.simulate_batch([s])[0].data, simulate(s).data)
