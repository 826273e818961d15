"""``bilateral batch``: sweeps, the metrics CSV, the manifest, bad input (never timed)."""

from __future__ import annotations

import csv
import json

import pytest

from bilateral import compute_metrics, load_scenario, simulate
from bilateral.cli.batch import parse_sweeps, split_values
from bilateral.cli.main import main
from bilateral.errors import ScenarioError

SHORT = ["--set", "simulation.duration=0.5"]


def _rows(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_sweep_grid_writes_one_row_per_run(tmp_path, capsys):
    out = tmp_path / "b"
    argv = ["batch", "paper-fig4", "paper-fig7", *SHORT, "--sweep",
            "controllers.slave.k_g=1,2", "--sweep", "controllers.slave.switching=\"sign\","
            "\"saturation\"", "--out", str(out), "--workers", "2"]
    assert main(argv) == 0
    assert "8 runs, 8 ok, 0 diverged" in capsys.readouterr().out
    rows = _rows(out / "batch.csv")
    assert [int(r["run"]) for r in rows] == list(range(8))
    assert [r["scenario"] for r in rows] == ["paper-fig4"] * 4 + ["paper-fig7"] * 4
    assert [r["controllers.slave.k_g"] for r in rows[:4]] == ["1", "1", "2", "2"]
    assert [r["controllers.slave.switching"] for r in rows[:2]] == ["sign", "saturation"]
    # a row holds the metrics of the same run done alone
    sc = load_scenario("paper-fig7", {"simulation.duration": 0.5, "controllers.slave.k_g": 2,
                                      "controllers.slave.switching": "saturation"})
    m = compute_metrics(simulate(sc))
    row = rows[7]
    assert row["scenario_sha256"] == sc.sha256()
    assert float(row["rms_position_error_norm"]) == m["rms_position_error_norm"]
    assert [float(row[f"rms_force_error_{i}"]) for i in range(3)] == m["rms_force_error"].tolist()
    assert row["status"] == "ok" and int(row["steps"]) == 501
    manifest = json.loads((out / "batch.json").read_text())
    assert manifest["sweeps"] == {"controllers.slave.k_g": [1, 2],
                                  "controllers.slave.switching": ["sign", "saturation"]}
    assert len(manifest["runs"]) == 8
    assert manifest["runs"][7]["scenario"] == sc.resolved()


def test_small_memory_budget_splits_into_chunks(tmp_path):
    # 0.01 MB is less than one run's log: one run per chunk, same rows
    a, b = tmp_path / "a", tmp_path / "b"
    sweep = ["--sweep", "interaction.alpha_m=1.5,2,2.5"]
    assert main(["batch", "paper-fig4", *SHORT, *sweep, "--out", str(a)]) == 0
    assert main(["batch", "paper-fig4", *SHORT, *sweep, "--out", str(b),
                 "--max-memory", "0.01", "--workers", "1"]) == 0
    ra, rb = _rows(a / "batch.csv"), _rows(b / "batch.csv")
    drop = ("wall_time_s",)
    assert [{k: v for k, v in r.items() if k not in drop} for r in ra] == \
        [{k: v for k, v in r.items() if k not in drop} for r in rb]


def test_diverged_runs_are_rows_and_status_3(tmp_path, capsys):
    # a diverged run exits 3 from every command (docs/cli.md); batch.csv is written all the same
    argv = ["batch", "paper-fig4", "--set", "simulation.duration=1.0", "--sweep",
            "interaction.alpha_s=1,-10", "--out", str(tmp_path / "d")]
    assert main(argv) == 3
    rows = _rows(tmp_path / "d" / "batch.csv")
    assert [r["status"] for r in rows] == ["ok", "diverged"]
    assert "singularity" in rows[1]["cause"] and float(rows[1]["t_fail"]) == 0.794
    # the option of earlier versions is still accepted, and changes nothing
    assert main([*argv, "--force", "--fail-on-divergence"]) == 3
    assert "1 diverged" in capsys.readouterr().out


def test_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["batch", "paper-fig4", *SHORT, "--out", str(out)]) == 0
    assert main(["batch", "paper-fig4", *SHORT, "--out", str(out)]) == 2
    assert "holds a batch (batch.csv)" in capsys.readouterr().err
    assert main(["batch", "paper-fig4", *SHORT, "--out", str(out), "--force"]) == 0


@pytest.mark.parametrize("argv, message", [
    (["--sweep", "controllers.slave.k_g"], "expected key=v1,v2"),
    (["--sweep", "=1,2"], "expected key=v1,v2"),
    (["--sweep", "a.b=1", "--sweep", "a.b=2"], "each key once"),
    (["--sweep", "controllers.slave.k_g=1,-2"], "k_g"),
    (["--sweep", "simulation.nope=1"], "unknown key"),
    (["--workers", "0"], "--workers: expected an integer >= 1"),
    (["--max-memory", "0"], "--max-memory: expected a value > 0"),
])
def test_bad_input_exits_2_naming_the_field(tmp_path, capsys, argv, message):
    assert main(["batch", "paper-fig4", *SHORT, *argv, "--out", str(tmp_path / "x")]) == 2
    assert message in capsys.readouterr().err


def test_unknown_scenario_exits_2(tmp_path, capsys):
    assert main(["batch", "paper-fig99", "--out", str(tmp_path / "x")]) == 2
    assert "unknown name" in capsys.readouterr().err


def test_split_values_respects_brackets_and_quotes():
    assert split_values("1, [2, 3], 'a,b', \"c\"") == ["1", "[2, 3]", "'a,b'", "\"c\""]
    assert parse_sweeps(["x.y=[1, 2],[3, 4]"]) == [("x.y", [[1, 2], [3, 4]])]
    with pytest.raises(ScenarioError, match="expected key=v1,v2"):
        parse_sweeps(["x.y="])


def test_chunks_fit_the_budget_in_multiples_of_the_workers():
    from bilateral.cli.batch import _chunks

    sc = load_scenario("paper-fig4")  # 20,000 rows: 8.32 MB of trace
    runs = [(i, {}, sc) for i in range(7)]
    # 32 MB holds 3 runs; trimmed to 2 (one per worker) except the last chunk
    assert [len(c) for c in _chunks(runs, 32e6, 2)] == [2, 2, 3]
    assert [len(c) for c in _chunks(runs, 1e3, 2)] == [1] * 7  # a run is never split
    assert [len(c) for c in _chunks(runs, 1e9, 2)] == [7]
    assert [r[0] for c in _chunks(runs, 32e6, 2) for r in c] == list(range(7))
