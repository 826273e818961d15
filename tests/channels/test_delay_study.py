"""The delay study finds where a loop breaks with delay, and the command writes it."""

import json

import pytest

from bilateral.cli.main import main
from bilateral.delay_study import delay_study, study_markdown
from bilateral.errors import ParameterError

STIFF = {"simulation.duration": 10.0, "controllers.position_position.kp": 1000.0,
         "controllers.position_position.kd": 10.0}


@pytest.mark.slow  # about 30 s of runs; the command's policy test keeps it in the default suite
def test_study_brackets_the_delay_where_position_position_breaks():
    # measured (tests/channels/test_wave.py): stable at 20 ms one way, diverged at 50 ms;
    # with waves stable at every point of the grid
    rows = delay_study("paper-fig4", ["position-position"], layers=("none", "wave"),
                       delays=(0.02, 0.05, 0.1), losses=(0.0,), overrides=STIFF, bisections=3)
    plain, wave = rows
    assert (plain.layer, wave.layer) == ("none", "wave")
    assert plain.stable == (True, False, False)
    assert 0.02 <= plain.max_stable_delay < plain.first_unstable_delay <= 0.05
    # three bisections of 30 ms: a bracket of 30 / 8 ms, on whole ticks
    assert plain.first_unstable_delay - plain.max_stable_delay <= 0.03 / 8 + 1e-3
    assert wave.stable == (True, True, True) and wave.first_unstable_delay is None
    text = study_markdown(rows)
    assert "| position-position | wave | 0 % | >= 100 (whole grid) |" in text


@pytest.mark.parametrize("kw, words", [
    ({"delays": (0.1, 0.05)}, "delays: expected increasing"),
    ({"delays": (-0.01,)}, "delays: expected increasing finite values >= 0"),
    ({"losses": (1.5,)}, r"losses: expected probabilities in \[0, 1\]"),
    ({"layers": ("fourier",)}, "layers: expected some of none, wave, tdpa, got 'fourier'"),
])
def test_bad_study_settings(kw, words):
    with pytest.raises(ParameterError, match=words):
        delay_study("paper-fig4", ["proposed"], **kw)


@pytest.mark.slow  # about 15 s of runs
def test_command_writes_the_study(tmp_path, capsys):
    out = tmp_path / "study"
    args = ["delay-study", "--controllers", "proposed", "--delays", "0,0.01",
            "--losses", "0", "--layers", "none", "--set", "simulation.duration=0.5",
            "--out", str(out), "--no-figures"]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "| proposed | none | 0 % | >= 10 (whole grid) |" in printed
    summary = json.loads((out / "delay_study.json").read_text())
    assert summary["rows"][0]["max_stable_delay_s"] == 0.01
    assert (out / "delay_study.csv").read_text().count("\n") == 3
    assert main(args) == 2   # a complete study is replaced only with --force
    assert "delay_study.json" in capsys.readouterr().err
    assert main(args + ["--force"]) == 0


@pytest.mark.parametrize("option, value, words", [
    ("--delays", "0,abc", "--delays: expected comma-separated numbers"),
    ("--delays", "0.1,0", "--delays: expected increasing"),
    ("--losses", "2", "--losses: expected probabilities"),
    ("--layers", "fourier", "--layers: expected some of none, wave, tdpa"),
])
def test_command_bad_input_is_one_line(option, value, words, tmp_path, capsys):
    status = main(["delay-study", "--controllers", "proposed", option, value,
                   "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert status == 2 and len(err.strip().splitlines()) == 1 and words in err, err


@pytest.mark.slow
def test_stability_map_shrinks_the_stable_delay_as_the_coupling_stiffens(tmp_path, capsys):
    # measured: K_p = 300 N/m holds to 100 ms one way, 1000 N/m to 27 ms (K_d = 10 N s/m);
    # waves hold over the grid for both
    out = tmp_path / "map"
    assert main(["delay-study", "--controllers", "position-position", "--losses", "0",
                 "--layers", "none,wave", "--delays", "0.02,0.05,0.1,0.2", "--bisections", "0",
                 "--map", "controllers.position_position.kp=300,1000",
                 "--set", "simulation.duration=10", "--set", "controllers.position_position.kd=10",
                 "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "| 300 | 100 | >= 200 |" in text
    assert "| 1000 | 20 | >= 200 |" in text   # no bisection: the last stable grid point
    assert (out / "delay_map.png").is_file()
    assert (out / "delay_map.csv").read_text().count("\n") == 5


@pytest.mark.parametrize("args, words", [
    (["--map", "kp"], "--map: expected KEY=V1,V2"),
    (["--map", "controllers.position_position.kp=1,x", "--controllers", "position-position"],
     "--map: expected comma-separated numbers"),
    (["--map", "controllers.position_position.kp=1"], "--map: expected --controllers to name one"),
])
def test_bad_map_is_one_line(args, words, tmp_path, capsys):
    assert main(["delay-study", *args, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and words in err, err
