"""Bad ``[mapping]`` settings: status 2 and one line naming the key, from the CLI and the API.

Every case fails before the loop is compiled or run (validation, or building the run), so
each takes a fraction of a second.
"""

from __future__ import annotations

import pytest

import bilateral
from bilateral.cli.main import main
from bilateral.errors import ParameterError, ScenarioError
from bilateral.mapping.schedule import intervals_from_states, merge
from bilateral.mapping.spec import check_intervals

# (case id, overrides, clutch-file text or None, words the message must contain)
CASES = [
    ("zero scale", ["mapping.position_scale=0"], None, ["mapping.position_scale", "> 0"]),
    ("negative scale", ["mapping.position_scale=[1, -2, 1]"], None,
     ["mapping.position_scale", "> 0", "-2"]),
    ("nan scale", ["mapping.position_scale=nan"], None, ["mapping.position_scale", "finite"]),
    ("zero force scale", ["mapping.force_scale=0.0"], None, ["mapping.force_scale", "> 0"]),
    ("nan force scale", ["mapping.force_scale=nan"], None, ["mapping.force_scale", "finite"]),
    ("inf origin", ["mapping.slave_origin=inf"], None, ["mapping.slave_origin", "finite"]),
    ("scale of wrong length", ["mapping.position_scale=[1, 2]"], None,
     ["mapping.position_scale", "list of 3", "2 values"]),
    ("origin of wrong length", ["mapping.master_origin=[0, 0]"], None,
     ["mapping.master_origin", "list of 3"]),
    ("force scale of wrong length", ["mapping.force_scale=[1, 1, 1, 1]"], None,
     ["mapping.force_scale", "list of 3", "4 values"]),
    ("empty scale", ["mapping.position_scale=[]"], None, ["mapping.position_scale", "one number"]),
    ("unsorted clutch", ["mapping.clutch=[[2, 3], [1, 1.5]]"], None,
     ["mapping.clutch", "interval 1", "sorted"]),
    ("overlapping clutch", ["mapping.clutch=[[1, 3], [2, 4]]"], None,
     ["mapping.clutch", "interval 1", "overlapping"]),
    ("reversed interval", ["mapping.clutch=[[3, 1]]"], None, ["mapping.clutch", "t0 < t1"]),
    ("negative start", ["mapping.clutch=[[-1, 1]]"], None, ["mapping.clutch", "0 <= t0"]),
    ("nan interval", ["mapping.clutch=[[nan, 1]]"], None, ["mapping.clutch", "finite"]),
    ("short interval", ["mapping.clutch=[[1]]"], None, ["mapping.clutch"]),
    ("unknown key", ["mapping.scale=2"], None, ["mapping.scale", "did you mean"]),
    ("wave channel", ["mapping.position_scale=2", "channel.kind=wave", "channel.delay=0.005"],
     None,
     ["mapping", "'wave'", "ideal, delay, network"]),
    ("missing clutch file", ["mapping.clutch_csv=nowhere.csv"], None,
     ["mapping.clutch_csv", "nowhere.csv", "t,clutch"]),
    ("clutch file bad header", ["mapping.clutch_csv=clutch.csv"], "time,pedal\n0,1\n1,0\n",
     ["mapping.clutch_csv", "header", "t,clutch"]),
    ("clutch file bad state", ["mapping.clutch_csv=clutch.csv"], "t,clutch\n0,0\n1,2\n",
     ["mapping.clutch_csv", "line 3", "0 or 1"]),
    ("clutch file bad number", ["mapping.clutch_csv=clutch.csv"], "t,clutch\n0,0\n1,abc\n",
     ["mapping.clutch_csv", "line 3", "'1,abc'"]),
    ("clutch file times back", ["mapping.clutch_csv=clutch.csv"], "t,clutch\n0,0\n1,1\n0.5,0\n",
     ["mapping.clutch_csv"]),
]


@pytest.mark.parametrize("case, overrides, csv, words", CASES, ids=[c[0] for c in CASES])
def test_bad_mapping_setting_is_one_line(case, overrides, csv, words, tmp_path, capsys,
                                         monkeypatch):
    monkeypatch.chdir(tmp_path)
    if csv is not None:
        (tmp_path / "clutch.csv").write_text(csv)
    args = ["run", "paper-fig4", "--out", str(tmp_path / "out"), "--no-figures",
            "--set", "simulation.duration=0.01"]
    for o in overrides:
        args += ["--set", o]
    status = main(args)
    err = capsys.readouterr().err
    assert status == 2, err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    for word in words:
        assert word in err, (word, err)


def test_the_api_raises_the_same_lines():
    with pytest.raises(ScenarioError, match=r"mapping\.position_scale: expected values > 0"):
        bilateral.load_scenario("paper-fig4", {"mapping.position_scale": -1.0})
    with pytest.raises(ScenarioError, match=r"mapping\.clutch: interval 1: .* not overlapping"):
        bilateral.load_scenario("paper-fig4", {"mapping.clutch": [[0, 2], [1, 3]]})
    sc = bilateral.load_scenario("paper-fig4", {"mapping.force_scale": [1.0, 2.0]})
    with pytest.raises(ParameterError, match=r"mapping\.force_scale: expected a number or a list "
                                             r"of 3"):
        bilateral.simulate(sc)


def test_interval_checks_and_the_recorded_state():
    check_intervals([(0.0, 1.0), (1.0, 2.0)])        # touching intervals are allowed
    with pytest.raises(ValueError, match=r"interval 0: expected 0 <= t0 < t1"):
        check_intervals([(1.0, 1.0)])
    assert merge([(0.0, 1.0)], [(1.0, 2.0), (3.0, 4.0)]) == [(0.0, 2.0), (3.0, 4.0)]
    import numpy as np

    rows = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 1.0], [3.0, 0.0], [4.0, 1.0]])
    assert intervals_from_states(rows, "k", "f.csv") == [(1.0, 3.0), (4.0, float("inf"))]
    with pytest.raises(ParameterError, match=r"k: 'f.csv': line 3: expected clutch 0 or 1, "
                                             r"got 0.5"):
        intervals_from_states(np.array([[0.0, 0.0], [1.0, 0.5]]), "k", "f.csv")
