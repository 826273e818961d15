"""``bilateral check`` and ``bilateral design`` through ``bilateral.cli.main.main``."""

import pytest

from bilateral import load_scenario
from bilateral.cli.main import main
from bilateral.stability import check_scenario

KEYS = ("commute", "Dm_pd", "Ds_pd", "A1", "A2", "A3", "B1", "B2", "B3", "B4", "V_pd", "Q_pd",
        "sliding")


def _run(capsys, argv):
    status = main(argv)
    out = capsys.readouterr()
    return status, out.out, out.err


@pytest.mark.parametrize("name", ["paper-fig4", "paper-fig5", "paper-fig6", "paper-fig7"])
def test_check_builtins_pass(name, capsys):
    status, out, err = _run(capsys, ["check", name])
    assert status == 0 and err == ""
    lines = out.splitlines()
    for key in KEYS:
        assert any(line.startswith(key + " ") for line in lines), key
    assert "ultimate bound" in out and "paper, as printed" in out
    assert lines[-1].startswith("All 10 applicable conditions hold")
    # A2 is shown, fails, and does not count (the operator is not passive)
    a2 = next(line for line in lines if line.startswith("A2 "))
    assert a2.rstrip().endswith("n/a (fails)")


def test_check_prints_the_analysis_numbers(capsys):
    _, out, _ = _run(capsys, ["check", "paper-fig4", "--delta", "0.25"])
    a = check_scenario(load_scenario("paper-fig4"), 0.25)
    assert f"= {a.bounds.paper:.4g}" in out
    assert f"= {a.bounds.ultimate:.4g}" in out
    assert "delta = 0.25" in out


def test_check_names_the_failing_condition(capsys):
    status, out, _ = _run(capsys, ["check", "paper-fig4", "--set", "controllers.master.K_d=5"])
    assert status == 1
    last = out.splitlines()[-1]
    assert last.startswith("FAILS: B1 (l_max(K_dm) <= 2 alpha_m); B2 ")
    row = next(line for line in out.splitlines() if line.startswith("B1 "))
    assert "FAILS" in row and "-1" in row  # margin 2 alpha_m - K_dm = 4 - 5


def test_check_non_passive_environment_too_strong(capsys):
    status, out, _ = _run(capsys, ["check", "paper-fig7", "--set", "interaction.alpha_s=-5"])
    assert status == 1
    assert "FAILS: B4 (K_min = kappa - kappa_m > 0)" in out.splitlines()[-1]


def test_check_passive_operator_fails_the_printed_condition_2(capsys):
    status, out, _ = _run(capsys, ["check", "paper-fig4", "--set",
                                   "interaction.alpha_0.amplitude=0"])
    assert status == 1
    assert "passive operator (alpha_0 = 0)" in out
    assert out.splitlines()[-1].startswith("FAILS: A2 ")


def test_check_uncertainty_box_fails_the_sliding_condition(capsys):
    status, out, _ = _run(capsys, ["check", "paper-fig4", "--uncertainty", "0.3"])
    assert status == 1
    assert out.splitlines()[-1].startswith("FAILS: sliding ")
    assert "every vertex of masses x (1 +/- 0.3)" in out


def test_check_simulate(capsys):
    status, out, _ = _run(capsys, ["check", "paper-fig4", "--simulate"])
    assert status == 0
    assert "after the transient (t >= 10 s)" in out
    assert "max ||x_bar|| = 0.1962" in out  # the measured number quoted in docs/stability.md
    assert "not exercised" in out
    assert "sliding along the trace" in out and "(holds)" in out
    assert out.splitlines()[-1] == ("All 13 counted checks hold (10 conditions, 3 along the "
                                    "simulated trace).")


@pytest.mark.parametrize("argv, words", [
    (["check", "paper-fig4", "--delta", "1.5"], "delta: expected 0 < delta < 1, got 1.5"),
    (["check", "paper-fig4", "--delta", "x"], "argument --delta: expected a number, got 'x'"),
    (["check", "paper-fig4", "--delta", "inf"], "expected a finite number"),
    (["check", "paper-fig9"], "unknown name 'paper-fig9'"),
    (["check", "paper-fig4", "--set", "controllers.master.K_d=[[4, 1, 0], [0, 4, 0], [0, 0, 4]]"],
     "controllers.master.K_d: expected a symmetric matrix"),
    (["check", "paper-fig4", "--set", "controllers.slave.B_d=[20, -1, 20]"],
     "controllers.slave.B_d: expected a positive definite matrix"),
    (["check", "paper-fig4", "--set", "controllers.slave.K_d=[[1, 0], [0, 1]]"],
     "controllers.slave.K_d"),
    (["check", "paper-fig4", "--uncertainty", "1.2"],
     "uncertainty: expected a relative mass error 0 <= uncertainty < 1, got 1.2"),
    (["check", "paper-fig4", "--motion-factor", "0.5"],
     "argument --motion-factor: expected a value >= 1, got 0.5"),
    (["check", "paper-fig4", "--case", "active"], "invalid choice: 'active'"),
])
def test_check_bad_input(argv, words, capsys):
    status, out, err = _run(capsys, argv)
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err, err


def test_design_writes_a_runnable_scenario(tmp_path, capsys):
    out_file = tmp_path / "mine.toml"
    status, out, err = _run(capsys, ["design", "--alpha-m", "2", "--alpha-s", "1", "--lambda",
                                     "1", "--delta", "0.5", "--uncertainty", "0.3", "--out",
                                     str(out_file)])
    assert status == 0 and err == ""
    assert "<- chosen" in out and f"Wrote {out_file}" in out
    text = out_file.read_text(encoding="utf-8")
    assert text.startswith("# designed by `bilateral design`")
    sc = load_scenario(out_file)
    assert sc.name == "mine"
    status, out, _ = _run(capsys, ["check", str(out_file), "--uncertainty", "0.3"])
    assert status == 0, out
    # refuses to overwrite without --force
    status, _, err = _run(capsys, ["design", "--alpha-m", "2", "--alpha-s", "1", "--out",
                                   str(out_file)])
    assert status == 2 and "exists; expected a new file, or --force to replace it" in err


@pytest.mark.parametrize("argv, words", [
    (["design", "--alpha-m", "2", "--alpha-s", "1", "--out", "x.txt"],
     "--out: expected a file name ending in .toml, got 'x.txt'"),
    (["design", "--alpha-s", "1", "--out", "x.toml"], "the following arguments are required"),
    (["design", "--alpha-m", "2", "--alpha-s", "1", "--weight", "3", "--out", "x.toml"],
     "bilateral: error: --weight: expected 0.0 <= weight <= 1.0, got 3.0"),
    # the library's range errors name the option as it was typed
    (["design", "--alpha-m", "2", "--alpha-s", "1", "--delta", "1.5", "--out", "x.toml"],
     "bilateral: error: --delta: expected 0.0 < delta < 1.0, got 1.5"),
    (["design", "--alpha-m", "-1", "--alpha-s", "1", "--out", "x.toml"],
     "bilateral: error: --alpha-m: expected 0.0 < alpha_m, got -1.0"),
    (["design", "--alpha-m", "2", "--alpha-s", "1", "--uncertainty", "1.2", "--out", "x.toml"],
     "bilateral: error: --uncertainty: expected 0.0 <= uncertainty < 1.0, got 1.2"),
    # an error about the design as a whole keeps its own name
    (["design", "--alpha-m", "0.5", "--alpha-s", "-5", "--out", "x.toml"],
     "bilateral: error: design: no gains of the grid satisfy every condition"),
])
def test_design_bad_input(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    status, _, err = _run(capsys, argv)
    assert status == 2
    assert len(err.strip().splitlines()) == 1 and words in err, err
    assert not (tmp_path / "x.toml").exists()


def test_check_on_a_diverging_scenario(capsys):
    status, out, _ = _run(capsys, ["check", "paper-fig7", "--set", "interaction.alpha_s=-4",
                                   "--simulate"])
    assert status == 1
    assert "diverged at t = 2.061 s" in out
    assert out.splitlines()[-1].startswith("FAILS: Q_pd ")


def test_number_parsers_raise():
    import argparse

    from bilateral.cli.check import _factor
    from bilateral.cli.design import _number

    for parse in (_factor, _number):
        with pytest.raises(argparse.ArgumentTypeError, match="expected a number, got 'x'"):
            parse("x")
        with pytest.raises(argparse.ArgumentTypeError, match="expected a finite number"):
            parse("nan")


def test_design_run_raises_on_bad_out(tmp_path):
    from argparse import Namespace

    from bilateral.cli.design import run
    from bilateral.errors import ParameterError

    args = Namespace(out=str(tmp_path / "x.txt"), force=False)
    with pytest.raises(ParameterError, match="--out: expected a file name ending in .toml"):
        run(args)
    (tmp_path / "y.toml").write_text("", encoding="utf-8")
    args = Namespace(out=str(tmp_path / "y.toml"), force=False)
    with pytest.raises(ParameterError, match="exists; expected a new file, or --force"):
        run(args)
