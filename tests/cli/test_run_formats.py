"""``bilateral run --format ... / --no-trace``: which trace files a run writes, and what
metrics.json says about them."""

import json

import numpy as np
import pytest

from bilateral import read_trace, read_trace_csv
from bilateral.cli.main import main
from bilateral.results import RUN_FILES
from bilateral.scenario import PLOTS
from bilateral.trace_io import FORMATS, trace_file_name

SHORT = ["--set", "simulation.duration=0.3", "--no-figures"]


def _files(out):
    return json.loads((out / "metrics.json").read_text())["files"]


def test_default_is_csv_alone(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "paper-fig4", "--out", str(out), *SHORT]) == 0
    assert _files(out) == ["scenario.toml", "trace.csv"]
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json", "scenario.toml", "trace.csv"]


def test_every_format_repeatable_and_comma_listed(tmp_path, capsys):
    out, ref = tmp_path / "r", tmp_path / "ref"
    assert main(["run", "paper-fig4", "--out", str(ref), *SHORT]) == 0
    assert main(["run", "paper-fig4", "--out", str(out), *SHORT, "--format", "parquet,csv",
                 "--format", "mat", "--format", "npz,mat"]) == 0
    assert _files(out) == ["scenario.toml", "trace.parquet", "trace.csv", "trace.mat",
                           "trace.npz"]
    # the CSV is byte for byte the one a default run writes
    assert (out / "trace.csv").read_bytes() == (ref / "trace.csv").read_bytes()
    csv = read_trace_csv(out / "trace.csv")
    for fmt in FORMATS:
        back = read_trace(out / trace_file_name(fmt))
        assert back.columns == csv.columns
        np.testing.assert_array_equal(back.data.view(np.uint64), csv.data.view(np.uint64))
        assert back.status == "ok" and back.scenario.name == "paper-fig4"


def test_no_trace_writes_metrics_and_scenario_only(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "paper-fig4", "--out", str(out), "--no-trace",
                 "--set", "simulation.duration=0.3"]) == 0
    assert _files(out) == ["scenario.toml", "position.png", "error.png", "velocity.png",
                           "force.png"]
    assert not any(p.name.startswith("trace") for p in out.iterdir())
    m = json.loads((out / "metrics.json").read_text())
    assert m["status"] == "ok" and m["steps"] == 301


def test_no_trace_with_format_is_bad_input(tmp_path, capsys):
    assert main(["run", "paper-fig4", "--out", str(tmp_path / "r"), "--no-trace",
                 "--format", "npz"]) == 2
    assert "--no-trace: given with --format npz; expected one of them" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_unknown_format_is_bad_input_before_simulating(tmp_path, capsys):
    assert main(["run", "paper-fig4", "--out", str(tmp_path / "r"), "--format", "csv,hdf5"]) == 2
    err = capsys.readouterr().err
    assert "--format: unknown trace format 'hdf5'; expected one of csv, parquet, npz, mat" in err
    assert not (tmp_path / "r").exists()


def test_a_rerun_removes_trace_files_of_other_formats(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "paper-fig4", "--out", str(out), *SHORT, "--format", "npz,mat"]) == 0
    assert main(["run", "paper-fig4", "--out", str(out), *SHORT, "--format", "parquet",
                 "--force"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json", "scenario.toml",
                                                    "trace.parquet"]


def test_diverged_run_records_status_in_the_trace_files(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "paper-fig7", "--out", str(out), "--no-figures", "--set",
                 "interaction.alpha_s=-4", "--format", "npz,csv"]) == 3
    m = json.loads((out / "metrics.json").read_text())
    for name in ("trace.npz", "trace.csv"):  # the CSV's from metrics.json beside it
        tr = read_trace(out / name)
        assert tr.status == "diverged" and tr.cause == m["cause"] and tr.t_fail == m["t_fail"]


def test_csv_sidecar_needs_a_metrics_json_that_lists_the_file(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "paper-fig4", "--out", str(out), *SHORT]) == 0
    tr = read_trace(out / "trace.csv")
    assert tr.scenario is not None and tr.scenario.name == "paper-fig4"
    assert tr.wall_time_s == json.loads((out / "metrics.json").read_text())["wall_time_s"]
    assert read_trace(out / "trace.csv", sidecar=False).scenario is None
    # a copy under another name is not the file metrics.json describes
    (out / "other.csv").write_bytes((out / "trace.csv").read_bytes())
    assert read_trace(out / "other.csv").scenario is None
    # an edited scenario.toml (another hash) is not attached
    (out / "scenario.toml").write_text((out / "scenario.toml").read_text()
                                       .replace("seed = 0", "seed = 1"))
    tr = read_trace(out / "trace.csv")
    assert tr.scenario is None and tr.status == "ok"


def test_run_files_cover_every_format_and_figure():
    # prepare_out_dir clears RUN_FILES: a new format or figure must be listed there
    for fmt in FORMATS:
        assert trace_file_name(fmt) in RUN_FILES, fmt
    for kind in PLOTS:
        assert f"{kind}.png" in RUN_FILES, kind


def test_write_run_takes_a_format_name_or_a_list(tmp_path):
    from bilateral import load_scenario, simulate
    from bilateral.run_outputs import write_run

    tr = simulate(load_scenario("paper-fig4", {"simulation.duration": 0.05}))
    assert write_run(tmp_path / "a", tr, formats="parquet", figures=False).files == \
        ("scenario.toml", "trace.parquet")
    assert write_run(tmp_path / "b", tr, formats=["npz", "mat"], figures=False).files == \
        ("scenario.toml", "trace.npz", "trace.mat")
    assert write_run(tmp_path / "c", tr, formats=(), figures=False).files == ("scenario.toml",)


@pytest.mark.parametrize("bad", [["xls"], ["csv", ""]])
def test_write_run_checks_formats(tmp_path, bad):
    from bilateral import ParameterError, load_scenario, simulate
    from bilateral.run_outputs import write_run

    tr = simulate(load_scenario("paper-fig4", {"simulation.duration": 0.05}))
    with pytest.raises(ParameterError, match=r"formats: (unknown trace format 'xls'|empty "
                       "format name)"):
        write_run(tmp_path / "r", tr, formats=bad, figures=False)
