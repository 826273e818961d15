"""The CLI never ends in an unhandled exception, and an interrupted run leaves nothing that
looks complete."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bilateral.cli.main import main

KEYS = [
    "simulation.duration", "simulation.dt", "simulation.substeps", "simulation.log_every",
    "master.masses", "master.lengths", "master.home", "master.mass_error", "slave.q0",
    "interaction.lambda", "interaction.alpha_m", "interaction.alpha_s",
    "interaction.alpha_0.amplitude", "controllers.master.M_d", "controllers.master.K_d",
    "controllers.master.adaptation", "controllers.master.gamma", "controllers.slave.B_d",
    "controllers.slave.k_g", "controllers.slave.switching", "controllers.slave.phi",
    "channel.kind", "channel.delay", "bogus", "simulation.bogus", "controllers.master.theta0",
]
scalars = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=32).map(lambda v: repr(float(v))
                                                                .replace("inf", "inf")),
    st.integers(-5, 5).map(str),
    st.sampled_from(['"sign"', '"paper"', '"rod"', '"delay"', '"x"', "true", "[]", "[[1]]"]),
)
values = st.one_of(scalars, st.lists(scalars, min_size=1, max_size=4).map(
    lambda xs: "[" + ", ".join(xs) + "]"))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.sampled_from(KEYS), values), min_size=1, max_size=4))
def test_cli_never_raises(tmp_path_factory, overrides):
    out = tmp_path_factory.mktemp("h")
    # the bound on work keeps every example short: at most 100,000 RK4 steps (about 0.1 s),
    # whatever duration, dt and substeps the example draws
    args = ["run", "paper-fig4", "--out", str(out), "--no-figures", "--force",
            "--set", "simulation.max_integrator_steps=100000",
            "--set", "simulation.duration=0.02"]
    for key, value in overrides:
        args += ["--set", f"{key}={value}".replace("nan", "nan")]
    status = main(args)  # an unhandled exception fails the test
    assert status in (0, 2, 3)
    if status == 0:
        assert json.loads((out / "metrics.json").read_text())["status"] == "ok"


def _start_long_run(out, scenario="paper-fig4", extra=()):
    # 400,000 s of simulated time, a few rows logged: minutes of work, killed after seconds
    return subprocess.Popen(
        [sys.executable, "-c", "from bilateral.cli.main import entry; entry()", "run",
         scenario, "--out", str(out), "--set", "simulation.duration=400000",
         "--set", "simulation.log_every=100000", *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=dict(os.environ))


def _visible(out):
    return sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) \
        if out.exists() else []


def test_killed_run_leaves_no_complete_looking_output(tmp_path):
    out = tmp_path / "killed"
    proc = _start_long_run(out)
    time.sleep(4.0)  # past start-up, inside the simulation
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    assert proc.returncode != 0
    assert "metrics.json" not in _visible(out)
    assert "trace.csv" not in _visible(out)


def test_killed_rerun_leaves_none_of_the_old_result(tmp_path):
    out = tmp_path / "rerun"
    assert main(["run", "paper-fig4", "--out", str(out), "--set", "simulation.duration=0.5"]) == 0
    assert "metrics.json" in _visible(out) and "position.png" in _visible(out)
    proc = _start_long_run(out, "paper-fig7", ["--force"])
    time.sleep(4.0)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    # the earlier result is gone before the new run starts: nothing of either looks complete
    assert _visible(out) == []


def test_interrupt_inside_compiled_code_is_reported_not_raised(monkeypatch, capsys):
    # numba re-raises an interrupt that arrived inside compiled code as a SystemError whose
    # context is the KeyboardInterrupt
    from bilateral.cli import run as run_cmd

    def interrupted(args):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise SystemError("returned a result with an exception set")

    monkeypatch.setattr(run_cmd, "run", interrupted)
    assert main(["run", "paper-fig4"]) == 130
    assert "interrupted" in capsys.readouterr().err


def test_rerun_with_fewer_figures_removes_the_old_ones(tmp_path):
    out = str(tmp_path / "r")
    assert main(["run", "paper-fig4", "--out", out, "--set", "simulation.duration=0.5"]) == 0
    assert main(["run", "paper-fig7", "--out", out, "--force", "--set", "simulation.duration=0.5",
                 "--set", 'plots=["error"]']) == 0
    assert _visible(tmp_path / "r") == ["error.png", "metrics.json", "scenario.toml", "trace.csv"]


def test_results_are_readable_by_others(tmp_path):
    out = tmp_path / "perm"
    assert main(["run", "paper-fig4", "--out", str(out), "--no-figures",
                 "--set", "simulation.duration=0.5"]) == 0
    umask = os.umask(0)
    os.umask(umask)
    for name in ("trace.csv", "metrics.json", "scenario.toml"):
        assert (out / name).stat().st_mode & 0o777 == 0o666 & ~umask


@pytest.mark.parametrize("content", ["[1, 2]", '{"provenance": "x"}', "not json"])
def test_malformed_old_metrics_is_a_result_too(tmp_path, content, capsys):
    out = tmp_path / "m"
    out.mkdir()
    (out / "metrics.json").write_text(content)
    assert main(["run", "paper-fig4", "--out", str(out), "--no-figures",
                 "--set", "simulation.duration=0.5"]) == 2
    assert "holds an unreadable result (metrics.json)" in capsys.readouterr().err


def test_non_utf8_scenario_file(tmp_path, capsys):
    bad = tmp_path / "binary.toml"
    bad.write_bytes(b"\xff\xfe\x00name = 1")
    assert main(["run", str(bad)]) == 2
    assert "not UTF-8" in capsys.readouterr().err


def test_a_byte_order_mark_is_skipped(tmp_path, capsys):
    # some editors start a UTF-8 file with U+FEFF; it is not TOML, and not the user's mistake
    good = tmp_path / "bom.toml"
    good.write_bytes(b"\xef\xbb\xbf" + b'name = "bom"\n[simulation]\nduration = 0.2\n')
    assert main(["run", str(good), "--resolved"]) == 0
    assert 'name = "bom"' in capsys.readouterr().out


def test_folder_as_scenario_and_builtin_shadowing(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "paper-fig4").mkdir()  # a folder named like a built-in does not shadow it
    assert main(["run", "paper-fig4", "--resolved"]) == 0
    assert main(["run", "./paper-fig4"]) == 2
    assert "is a folder" in capsys.readouterr().err


def test_out_is_a_file(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["run", "paper-fig4", "--out", str(f), "--no-figures"]) == 2
    assert "is a file" in capsys.readouterr().err
