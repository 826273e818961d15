"""Running a study: one row per run with its values, seed, status and metrics; the same bits
as the runs alone; resumed without rerunning a finished run; a changed study detected."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest

import bilateral
from bilateral.errors import ScenarioError
from bilateral.study import (
    iter_cases, read_table, read_traces, run_case, run_study, study_from_dict)
from bilateral.study import runner as runner_module
from bilateral.study import work as work_module
from bilateral.study.table import LEFT_OUT, METRIC_SCALARS, METRIC_VECTORS

# alpha_s = -10 drives paper-fig4's slave into its singularity at t = 0.794 s
# (tests/perf/test_cli_batch.py): a 1 s run diverges
STUDY = {"name": "t", "base": "paper-fig4", "seed": 99, "draws": 3, "chunk_runs": 2,
         "set": {"simulation.duration": 1.0},
         "grid": {"interaction.alpha_s": [1.0, -10.0]},
         "random": {"master.mass_error": {"dist": "uniform", "low": -0.3, "high": 0.3,
                                          "per_link": True},
                    "controllers.slave.switching": {"dist": "choice",
                                                    "values": ["sign", "saturation"]}}}


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "o"
    return out, run_study(study_from_dict(STUDY), out)


def test_one_row_per_run_with_values_seed_status_and_every_metric(done):
    out, result = done
    table = result.table
    assert table.num_rows == result.runs == result.finished == 6
    assert table.equals(read_table(out)) and table.equals(read_table(out / "study.parquet"))
    study = study_from_dict(STUDY)
    cases = list(iter_cases(study))
    assert table.column("run").to_pylist() == list(range(6))
    assert table.column("seed").to_pylist() == [c.seed for c in cases]
    assert table.column("run_hash").to_pylist() == [c.scenario.sha256() for c in cases]
    assert table.column("interaction.alpha_s").to_pylist() == [1.0] * 3 + [-10.0] * 3
    for i in range(3):
        assert table.column(f"master.mass_error[{i}]").to_pylist() == \
               [c.values["master.mass_error"][i] for c in cases]
    assert table.column("controllers.slave.switching").to_pylist() == \
           [c.values["controllers.slave.switching"] for c in cases]
    # the diverged runs are rows with their cause, never lost
    status = table.column("status").to_pylist()
    assert status == ["ok"] * 3 + ["diverged"] * 3 and result.diverged == 3
    causes = table.column("cause").to_pylist()
    assert all(causes[i] for i in (3, 4, 5)) and causes[0] == ""
    # every metric, equal to that of the run alone, bit for bit
    alone = bilateral.compute_metrics(bilateral.simulate(cases[4].scenario)).to_json_dict()
    row = table.slice(4, 1).to_pylist()[0]
    for name in METRIC_SCALARS:
        assert row[name] == alone[name], name
    for name in METRIC_VECTORS:
        assert [row[f"{name}_{i}"] for i in range(3)] == alone[name], name
    assert row["cause"] == alone["cause"] and row["t_fail"] == alone["t_fail"]


def test_the_table_has_a_column_for_every_metric():
    # a metric added to compute_metrics must reach the table (or be left out on purpose)
    trace = bilateral.simulate(bilateral.load_scenario("paper-fig4",
                                                       {"simulation.duration": 0.01}))
    keys = set(bilateral.compute_metrics(trace))
    assert keys == set(METRIC_SCALARS) | set(METRIC_VECTORS) | set(LEFT_OUT)


def test_a_rerun_resumes_without_running_a_finished_run(done, monkeypatch):
    out, result = done
    before = (out / "study.parquet").read_bytes()
    calls = []
    real = work_module.run_chunk
    monkeypatch.setattr(runner_module, "ThreadsExecutor",
                        _counting(runner_module.ThreadsExecutor, calls))
    again = run_study(study_from_dict(STUDY), out)
    assert again.resumed == 6 and calls == []
    assert (out / "study.parquet").read_bytes() == before
    assert work_module.run_chunk is real
    # nothing left to run: no cluster is started for it
    assert run_study(study_from_dict(STUDY), out, dask="local").executor == "threads"


def _counting(cls, calls):
    class Counting(cls):
        def run(self, chunks, *args, **kwargs):
            for chunk, results in super().run(chunks, *args, **kwargs):
                calls.append([c.index for c in chunk[1]])
                yield chunk, results
    return Counting


def test_a_study_stopped_part_way_resumes_to_the_same_table(done, tmp_path, monkeypatch):
    out_full, result = done
    out = tmp_path / "o"
    real = work_module.run_chunk
    count = []

    def failing(scenarios, *args, **kwargs):  # the third chunk: a worker's error
        count.append(len(scenarios))
        if len(count) == 3:
            raise RuntimeError("worker lost")
        return real(scenarios, *args, **kwargs)

    monkeypatch.setattr("bilateral.study.executors.run_chunk", failing)
    with pytest.raises(RuntimeError, match="worker lost"):
        run_study(study_from_dict(STUDY), out)
    partial = read_table(out)
    assert partial.column("run").to_pylist() == [0, 1, 2, 3]  # what finished is kept
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["status"] == "stopped" and manifest["runs_finished"] == 4
    monkeypatch.setattr("bilateral.study.executors.run_chunk", real)
    calls = []
    monkeypatch.setattr(runner_module, "ThreadsExecutor",
                        _counting(runner_module.ThreadsExecutor, calls))
    again = run_study(study_from_dict(STUDY), out)
    assert again.resumed == 4 and calls == [[4, 5]]
    assert (out / "study.parquet").read_bytes() == (out_full / "study.parquet").read_bytes()


def test_a_changed_study_is_detected_and_named(done):
    out, _ = done
    changed = {**STUDY, "grid": {"interaction.alpha_s": [1.0, -5.0]}, "seed": 3}
    with pytest.raises(ScenarioError, match=r"holds the results of a different study "
                                            r"\(changed: grid\.interaction\.alpha_s, seed\); "
                                            r"expected the same study file .* or --force"):
        run_study(study_from_dict(changed), out)
    base_changed = {**STUDY, "set": {"simulation.duration": 0.5}}
    with pytest.raises(ScenarioError, match=r"changed: base scenario, set\.simulation\."
                                            r"duration"):
        run_study(study_from_dict(base_changed), out)
    # chunk_runs only changes how the work is shipped: the same study
    assert run_study(study_from_dict({**STUDY, "chunk_runs": 5}), out).resumed == 6


def test_force_discards_another_study(tmp_path):
    out = tmp_path / "o"
    small = {**STUDY, "draws": 1, "set": {"simulation.duration": 0.1}}
    run_study(study_from_dict(small), out)
    other = {**small, "seed": 5}
    result = run_study(study_from_dict(other), out, force=True)
    assert result.resumed == 0 and result.finished == 2
    assert len(list((out / "chunks").glob("rows-*.parquet"))) == 1


@pytest.mark.parametrize("executor, chunk_runs", [("threads", 50), ("processes", 1)])
def test_values_that_make_no_valid_scenario_are_rows_with_their_cause(tmp_path, executor,
                                                                     chunk_runs):
    # alpha_m >= 0: a normal draw around 0 gives negative values in about half the runs
    study = study_from_dict({"base": "paper-fig4", "seed": 1, "draws": 8,
                             "chunk_runs": chunk_runs, "set": {"simulation.duration": 0.05},
                             "random": {"interaction.alpha_m": {"dist": "normal", "mean": 0.0,
                                                                "std": 1.0}}})
    result = run_study(study, tmp_path / "o", executor=executor)
    rows = result.table.to_pylist()
    assert [r["run"] for r in rows] == list(range(8))
    bad = [r for r in rows if r["interaction.alpha_m"] < 0]
    assert 0 < len(bad) < 8 and result.invalid == len(bad)
    for r in bad:
        assert r["status"] == "invalid" and "interaction.alpha_m" in r["cause"]
        assert r["steps"] is None
    assert all(r["status"] == "ok" for r in rows if r["interaction.alpha_m"] >= 0)
    # the invalid rows go with the chunks of the others: one file per chunk of runs
    files = list((tmp_path / "o" / "chunks").glob("rows-*.parquet"))
    assert len(files) == (1 if chunk_runs == 50 else 8)


@pytest.mark.parametrize("keep, decimate, every", [("decimated", 7, 7), ("full", 1, 1)])
def test_traces_are_kept_on_request_one_file_per_chunk(tmp_path, keep, decimate, every):
    study = study_from_dict({**STUDY, "keep": keep, "decimate": decimate,
                             "set": {"simulation.duration": 0.2},
                             "grid": {"interaction.alpha_s": [1.0]}})
    out = tmp_path / "o"
    run_study(study, out)
    files = sorted((out / "traces").glob("traces-*.parquet"))
    assert len(files) == 2  # 3 runs in chunks of 2
    assert pq.read_schema(files[0]).names[:2] == ["run", "t"]
    traces = read_traces(out)
    assert sorted(traces) == [0, 1, 2]
    alone = bilateral.simulate(run_case(study, 1).scenario)
    assert np.array_equal(traces[1].data, alone.data[::every])
    assert traces[1].columns == alone.columns and traces[1].status == "ok"
    assert sorted(read_traces(out, runs=[2])) == [2]


def test_a_process_pool_gives_the_same_table_bit_for_bit(done, tmp_path):
    out_threads, _ = done
    out = tmp_path / "p"
    result = run_study(study_from_dict(STUDY), out, executor="processes", workers=2)
    assert result.executor == "processes"
    assert (out / "study.parquet").read_bytes() == (out_threads / "study.parquet").read_bytes()


def test_bad_executor_arguments_are_refused(tmp_path):
    study = study_from_dict({**STUDY, "draws": 1})
    with pytest.raises(ScenarioError, match=r"executor: expected threads, processes or dask, "
                                            r"got 'mpi'"):
        run_study(study, tmp_path / "a", executor="mpi")
    with pytest.raises(ScenarioError, match=r"workers: expected an integer >= 1, got 0"):
        run_study(study, tmp_path / "b", workers=0)
    with pytest.raises(ScenarioError, match=r"dask = 'local' with executor = 'processes'"):
        run_study(study, tmp_path / "c", executor="processes", dask="local")
    assert not (tmp_path / "a").exists() and not (tmp_path / "c").exists()  # nothing written
    (tmp_path / "file").write_text("x", encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"--out .*file': is a file; expected a folder"):
        run_study(study, tmp_path / "file")
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "study.parquet").write_bytes(b"")
    with pytest.raises(ScenarioError, match=r"holds a study.parquet without manifest.json"):
        run_study(study, tmp_path / "d")


def test_a_chunk_may_mix_channels_that_add_columns(tmp_path):
    # the wave channel logs 12 energy columns after the trace's own; a study keeps the trace's
    # own columns of every run, so runs over any channels share a chunk's file
    from bilateral.trace_layout import N_COLUMNS

    wide = np.arange(3.0 * (N_COLUMNS + 12)).reshape(3, N_COLUMNS + 12)
    assert np.array_equal(work_module.kept_rows(wide, "full", 1), wide[:, :N_COLUMNS])
    study = study_from_dict({"name": "w", "base": "wave-link", "seed": 1, "keep": "full",
                             "chunk_runs": 2, "set": {"simulation.duration": 0.3},
                             "grid": {"interaction.alpha_s": [1.0, 2.0]}})
    out = tmp_path / "o"
    run_study(study, out)
    traces = read_traces(out)
    alone = bilateral.simulate(run_case(study, 1).scenario)
    assert alone.data.shape[1] == N_COLUMNS + 12
    assert np.array_equal(traces[1].data, alone.data[:, :N_COLUMNS])
