"""``bilateral run`` end to end: outputs, provenance, overwrite protection, --resolved."""

import json
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np

from bilateral import load_scenario, read_trace_csv, simulate
from bilateral.cli.main import main
from bilateral.scenario import validate_scenario

SHORT = ["--set", "simulation.duration=1.0"]


def test_run_writes_documented_outputs(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["run", "paper-fig4", "--out", str(out), *SHORT]) == 0
    assert "ok" in capsys.readouterr().out
    for name in ("trace.csv", "metrics.json", "scenario.toml", "position.png", "error.png",
                 "velocity.png", "force.png"):
        assert (out / name).exists(), name
    trace = read_trace_csv(out / "trace.csv")
    for col in ["t", "qm_0", "qs_2", "xm_0", "xs_1", "vm_2", "vs_0", "fh_0", "fe_1", "fm_2",
                "fs_0", "am_1", "S_2", "theta_0", "theta_5"]:
        assert col in trace.columns, col
    assert trace.n_rows == 1001  # 1000 ticks and the state at the end
    m = json.loads((out / "metrics.json").read_text())
    assert m["status"] == "ok" and m["steps"] == 1001
    for key in ("rms_position_error", "rms_position_error_norm", "max_position_error",
                "rms_velocity_error", "rms_force_error", "wall_time_s"):
        assert key in m
    prov = m["provenance"]
    scenario = load_scenario("paper-fig4", {"simulation.duration": 1.0})
    assert prov["scenario"] == "paper-fig4"
    assert prov["scenario_sha256"] == scenario.sha256()
    assert {"version", "seed", "numpy", "numba"} <= set(prov)
    # the written scenario reproduces the run bit for bit
    again = validate_scenario(tomllib.loads((out / "scenario.toml").read_text()))
    assert again == scenario
    np.testing.assert_array_equal(simulate(again).data, trace.data[:, :simulate(again).data.shape[1]])


def test_trace_csv_is_bit_identical_across_runs(tmp_path):
    for d in ("a", "b"):
        assert main(["run", "paper-fig4", "--out", str(tmp_path / d), "--no-figures", *SHORT]) == 0
    assert (tmp_path / "a" / "trace.csv").read_bytes() == (tmp_path / "b" / "trace.csv").read_bytes()


def test_refuses_to_overwrite_a_result(tmp_path, capsys):
    out = str(tmp_path / "r")
    assert main(["run", "paper-fig4", "--out", out, "--no-figures", *SHORT]) == 0
    assert main(["run", "paper-fig7", "--out", out, "--no-figures", *SHORT]) == 2
    assert "holds the result of paper-fig4 (metrics.json)" in capsys.readouterr().err
    # nor the same scenario's (docs/cli.md: one rule for every command); --force replaces it
    assert main(["run", "paper-fig4", "--out", out, "--no-figures", *SHORT]) == 2
    assert main(["run", "paper-fig7", "--out", out, "--no-figures", "--force", *SHORT]) == 0


def test_resolved_prints_a_loadable_scenario(capsys):
    assert main(["run", "paper-fig7", "--resolved", "--set", "simulation.dt=5e-4"]) == 0
    text = capsys.readouterr().out
    s = validate_scenario(tomllib.loads(text))
    assert s == load_scenario("paper-fig7", {"simulation.dt": 5e-4})


def test_list(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "paper-fig4" in out and "paper-fig7" in out


def test_installed_command_runs(tmp_path):
    # the console script that `pip install` put beside the interpreter, as a user calls it
    script = Path(sys.executable).parent / "bilateral"
    assert script.exists(), "install the package first (make test does)"
    proc = subprocess.run([str(script), "run", "paper-fig4", "--out", str(tmp_path / "r"),
                           "--no-figures", "--set", "simulation.duration=0.5"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert json.loads((tmp_path / "r" / "metrics.json").read_text())["status"] == "ok"
