"""Bad scenario files and overrides: exit status 2 and one line naming the field.

Each case is a scenario (TOML text or overrides on a built-in), the words its message must
contain, and nothing else: no traceback, one line on stderr.
"""

import json

import pytest

from bilateral.cli.main import main

GOOD = "paper-fig4"

# (case id, TOML text or None, overrides, words the message must contain)
CASES = [
    ("unknown top key", 'nmae = "x"\n', [], ["nmae", "unknown key", "'name'"]),
    ("unknown nested key", "[simulation]\ndtt = 0.001\n", [], ["simulation.dtt", "'simulation.dt'"]),
    ("unknown controller key", "[controllers.master]\nK_dd = 4\n", [],
     ["controllers.master.K_dd", "'controllers.master.K_d'"]),
    ("unknown section", "[simulaton]\ndt = 0.001\n", [], ["simulaton", "'simulation'"]),
    ("wrong type dt", '[simulation]\ndt = "fast"\n', [], ["simulation.dt", "valid number"]),
    ("wrong type masses", '[master]\nmasses = "heavy"\n', [], ["master.masses"]),
    ("wrong length masses", "[master]\nmasses = [1, 1]\n", [], ["master.masses"]),
    ("matrix shape", "[controllers.master]\nK_d = [[1, 0], [0, 1]]\n", [],
     ["controllers.master.K_d", "shape"]),
    ("matrix 4 diag", "[controllers.slave]\nB_d = [1, 2, 3, 4]\n", [],
     ["controllers.slave.B_d", "shape"]),
    ("non-symmetric", "[controllers.master]\nK_d = [[4, 1, 0], [0, 4, 0], [0, 0, 4]]\n", [],
     ["controllers.master.K_d", "symmetric"]),
    ("indefinite", "[controllers.master]\nB_d = [10, -1, 10]\n", [],
     ["controllers.master.B_d", "positive definite"]),
    ("zero M_d", "[controllers.slave]\nM_d = 0.0\n", [], ["controllers.slave.M_d", "positive definite"]),
    ("indefinite lambda", "[interaction]\nlambda = -1.0\n", [], ["interaction.lambda", "positive definite"]),
    ("negative mass", "[master]\nmasses = [1, -1, 1]\n", [], ["master.masses", "> 0"]),
    ("zero length", "[slave]\nlengths = [0.8, 0, 0.3]\n", [], ["slave.lengths", "> 0"]),
    ("negative duration", "[simulation]\nduration = -1.0\n", [], ["simulation.duration", "> 0"]),
    ("zero dt", "[simulation]\ndt = 0.0\n", [], ["simulation.dt", "> 0"]),
    ("zero substeps", "[simulation]\nsubsteps = 0\n", [], ["simulation.substeps", ">= 1"]),
    ("fractional substeps", "[simulation]\nsubsteps = 2.5\n", [], ["simulation.substeps", "integer"]),
    ("zero log_every", "[simulation]\nlog_every = 0\n", [], ["simulation.log_every", ">= 1"]),
    ("duration not multiple of dt", "[simulation]\nduration = 1.0005\ndt = 0.001\n", [],
     ["duration", "whole number"]),
    ("nan gain", "[controllers.master]\nB_d = nan\n", [], ["controllers.master.B_d", "finite"]),
    ("inf alpha", "[interaction]\nalpha_m = inf\n", [], ["interaction.alpha_m", "finite"]),
    ("nan home", "[master]\nhome = [0.3, nan, 0.0]\n", [], ["master.home", "finite"]),
    ("singular home", "[slave]\nhome = [0.3, 0.0, 0.2]\n", [], ["slave.home", "singular"]),
    ("singular q0", "[master]\nq0 = [0.3, 3.14159265, 0.2]\n", [], ["master.q0", "singular"]),
    ("negative alpha_m", "[interaction]\nalpha_m = -1.0\n", [], ["interaction.alpha_m", ">= 0"]),
    ("bad link model", '[master]\nlink_model = "cylinder"\n', [], ["master.link_model", "rod"]),
    ("bad adaptation", '[controllers.master]\nadaptation = "fast"\n', [],
     ["controllers.master.adaptation", "paper"]),
    ("bad switching", '[controllers.slave]\nswitching = "tanh"\n', [],
     ["controllers.slave.switching", "saturation"]),
    ("zero k_g", "[controllers.slave]\nk_g = 0.0\n", [], ["controllers.slave.k_g", "> 0"]),
    ("negative phi", "[controllers.slave]\nphi = -0.1\n", [], ["controllers.slave.phi", "> 0"]),
    ("mass_error below -1", "[master]\nmass_error = -1.5\n", [], ["master.mass_error", "> -1"]),
    ("delay not multiple", '[channel]\nkind = "delay"\ndelay = 0.0015\n', [],
     ["channel.delay", "whole number"]),
    ("toml syntax", "[simulation\ndt = 0.001\n", [], ["TOML syntax error", "line 1"]),
    ("toml syntax value", "[simulation]\ndt = 0.001.2\n", [], ["TOML syntax error", "line 2"]),
    ("override unknown key", None, ["simulation.dtt=0.001"], ["simulation.dtt", "'simulation.dt'"]),
    ("override wrong type", None, ["simulation.duration=abc"], ["simulation.duration"]),
    ("override negative", None, ["simulation.duration=-3"], ["simulation.duration", "> 0"]),
    ("override non-pd", None, ["controllers.slave.K_d=[1, 0, -1]"],
     ["controllers.slave.K_d", "positive definite"]),
    ("huge duration", None, ["simulation.duration=1e12"], ["simulation.duration", "GiB",
                                                          "log_every"]),
    ("tiny dt", None, ["simulation.dt=1e-9"], ["simulation.duration", "GiB"]),
    ("delay past the end", None, ["channel.kind=delay", "channel.delay=30"],
     ["channel.delay", "less than simulation.duration"]),
    ("empty name", 'name = ""\n', [], ["name", "non-empty"]),
    ("name with a path", 'name = "../escaped"\n', [], ["name", "path separators"]),
    ("initial speed past the limit", "[master]\nqd0 = [1000, 0, 0]\n", [],
     ["master.qd0", "max_joint_speed"]),
    ("override no equals", None, ["simulation.duration"], ["key=value"]),
    ("override into value", None, ["simulation.dt.x=1"], ["simulation.dt.x", "not a table"]),
    # what a field takes, in the scenario's words, never a union member (K_d.float) or a class
    ("matrix of a string", None, ['controllers.master.K_d="x"'],
     ['controllers.master.K_d: expected a number, a list of numbers or a matrix (a list of '
      'lists of numbers), got "x"']),
    ("vector of a string", None, ['master.mass_error="x"'],
     ['master.mass_error: expected a number or a list of numbers, got "x"']),
    ("table as a number", None, ["simulation=3"],
     ["simulation: expected a table ([simulation]), got 3"]),
    ("nested table as a string", None, ['interaction.alpha_0="x"'],
     ['interaction.alpha_0: expected a table ([interaction.alpha_0]), got "x"']),
    ("short list of 3", "[master]\nmasses = [1, 2]\n", [],
     ["master.masses: expected a list of 3 numbers, got [1, 2]"]),
    ("ragged matrix", None, ["controllers.master.gamma=[[1, 2], [3]]"],
     ["controllers.master.gamma: expected numbers in rows of equal length"]),
    # gamma and theta0 are checked with the scenario, so the message has the full key path
    ("indefinite gamma", None, ["controllers.master.gamma=-1"],
     ["controllers.master.gamma: expected a symmetric positive definite 6x6 matrix"]),
    ("gamma of 2", None, ["controllers.master.gamma=[1, 2]"],
     ["controllers.master.gamma: expected shape (6,), got shape (2,)"]),
    ("theta0 of 2", None, ["controllers.master.theta0=[1, 2]"],
     ["controllers.master.theta0: expected shape (6,), got shape (2,)"]),
    # a key of another table says where it belongs
    ("top-level key of a table", "duration = 5.0\n", [],
     ["duration: unknown key at the top level; duration belongs in [simulation]: write "
      "simulation.duration"]),
    ("key of a sibling table", "[simulation]\nalpha_m = 2.0\n", [],
     ["simulation.alpha_m: unknown key at [simulation]; alpha_m belongs in [interaction]: "
      "write interaction.alpha_m"]),
    ("key of two tables", None, ["controllers.K_d=3"],
     ["K_d belongs in [controllers.master] or [controllers.slave]: write controllers.master.K_d "
      "or controllers.slave.K_d"]),
    ("key of a table selected by kind", None, ["environment.alpha_s=1"],
     ["environment.alpha_s: unknown key for kind = 'paper'; alpha_s belongs in [interaction]"]),
    # one true plant: true_masses and a mass_error would leave one of them ignored
    ("true_masses with mass_error", "[master]\ntrue_masses = [1.3, 1.3, 1.3]\nmass_error = 0.3\n",
     [], ["master.true_masses: given together with mass_error = 0.3", "expected one of the two"]),
]

INTERNALS = ("Spec", ".float", "list[", "dictionary or instance", "inhomogeneous", "value:")
"""Words of the code, not of the scenario file, that no message may show."""


def _run(tmp_path, toml, overrides, capsys):
    if toml is None:
        target = GOOD
    else:
        target = str(tmp_path / "bad.toml")
        (tmp_path / "bad.toml").write_text(toml)
    args = ["run", target, "--out", str(tmp_path / "out"), "--no-figures"]
    for o in overrides:
        args += ["--set", o]
    status = main(args)
    return status, capsys.readouterr()


@pytest.mark.parametrize("case, toml, overrides, words", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_clear_line(case, toml, overrides, words, tmp_path, capsys):
    status, cap = _run(tmp_path, toml, overrides, capsys)
    assert status == 2, cap.err
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err
    assert "Traceback" not in cap.err
    for word in words:
        assert word in lines[0], (word, lines[0])
    for word in INTERNALS:
        assert word not in lines[0], (word, lines[0])
    assert not (tmp_path / "out" / "metrics.json").exists()


def test_unknown_scenario_name_suggests(capsys):
    assert main(["run", "paper-fig44"]) == 2
    err = capsys.readouterr().err
    assert "paper-fig4" in err and "unknown name" in err


def test_missing_file(capsys, tmp_path):
    assert main(["run", str(tmp_path / "nope.toml")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_unknown_subcommand_and_option(capsys):
    assert main(["frobnicate"]) == 2
    assert main(["run", "paper-fig4", "--bogus"]) == 2
    err = capsys.readouterr().err
    assert "invalid choice" in err and "unrecognized arguments" in err


def test_divergence_is_status_3_and_marked(tmp_path, capsys):
    out = tmp_path / "div"
    status = main(["run", "paper-fig7", "--out", str(out), "--no-figures",
                   "--set", "interaction.alpha_s=-4"])
    assert status == 3
    err = capsys.readouterr().err
    assert "simulation failed at t =" in err and "singularity" in err and "last good state" in err
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "diverged"
    assert "singularity" in metrics["cause"]
    assert 0 < metrics["t_fail"] < 20


def test_absurd_gains_diverge_with_status_3(tmp_path):
    # a stiffness of 1e9 with a 1 kHz loop is far past the discrete-time stability limit
    status = main(["run", "paper-fig4", "--out", str(tmp_path / "o"), "--no-figures",
                   "--set", "controllers.master.K_d=1e9", "--set", "simulation.duration=2"])
    assert status == 3
    assert json.loads((tmp_path / "o" / "metrics.json").read_text())["status"] == "diverged"
