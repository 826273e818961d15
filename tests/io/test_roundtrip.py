"""Every trace format reads back bit for bit: data, columns, status, cause, t_fail, last state,
wall time and scenario."""

import hashlib
import json
import math

import numpy as np
import pytest

import bilateral
from bilateral import Trace, read_trace, write_trace
from bilateral.trace_io import FORMATS, trace_file_name

from .conftest import bits

ALL = list(FORMATS)


def _same_float(a: float, b: float) -> bool:
    return bits(np.array([a]))[0] == bits(np.array([b]))[0]


def _assert_same(back: Trace, trace: Trace, with_metadata: bool = True):
    assert back.columns == list(trace.columns)
    assert back.data.shape == trace.data.shape and back.data.dtype == np.float64
    np.testing.assert_array_equal(bits(back.data), bits(trace.data))
    if with_metadata:
        assert back.status == trace.status
        assert back.cause == trace.cause
        assert _same_float(back.t_fail, trace.t_fail)
        assert _same_float(back.wall_time_s, trace.wall_time_s)
        np.testing.assert_array_equal(bits(back.last_state), bits(trace.last_state))
        assert back.scenario == trace.scenario


@pytest.mark.parametrize("fmt", ALL)
def test_simulated_trace_round_trips_bit_for_bit(tmp_path, run_trace, fmt):
    path = write_trace(run_trace, tmp_path / trace_file_name(fmt))
    back = read_trace(path)
    # CSV holds no metadata (and no metrics.json lists this file): data and columns only
    _assert_same(back, run_trace, with_metadata=fmt != "csv")
    # the scenario read back is a validated Scenario with the recorded hash
    if fmt != "csv":
        assert back.scenario.sha256() == run_trace.scenario.sha256()


@pytest.mark.parametrize("fmt", ALL)
def test_diverged_trace_keeps_status_cause_and_failure_time(tmp_path, diverged_trace, fmt):
    back = read_trace(write_trace(diverged_trace, tmp_path / trace_file_name(fmt)))
    _assert_same(back, diverged_trace, with_metadata=fmt != "csv")
    if fmt != "csv":
        assert back.status == "diverged" and "singularity" in back.cause
        assert 0 < back.t_fail < 20


@pytest.mark.parametrize("fmt", [f for f in ALL if f != "csv"])
def test_special_floats_and_any_column_layout_round_trip(tmp_path, synthetic_trace, fmt):
    # signed zeros, infinities, NaN, subnormals, the extremes; columns of no fixed layout
    back = read_trace(write_trace(synthetic_trace, tmp_path / f"x{FORMATS[fmt].suffix}"))
    _assert_same(back, synthetic_trace)
    assert back.scenario is None
    assert back["qm"].shape == (40, 7)


def test_csv_round_trips_special_floats(tmp_path, synthetic_trace):
    # %.17g is exact for every finite float64 and for the infinities; NaN reads back as NaN
    # (its sign is not written: the simulator's NaN columns are the positive quiet NaN)
    back = read_trace(write_trace(synthetic_trace, tmp_path / "x.csv"))
    _assert_same(back, synthetic_trace, with_metadata=False)


@pytest.mark.parametrize("fmt", ALL)
@pytest.mark.parametrize("rows", [0, 1])
def test_empty_and_single_row_traces(tmp_path, run_trace, fmt, rows):
    tr = Trace(run_trace.data[:rows].copy(), columns=list(run_trace.columns))
    back = read_trace(write_trace(tr, tmp_path / trace_file_name(fmt)))
    _assert_same(back, tr, with_metadata=fmt != "csv")


def test_csv_is_the_bytes_of_csv_text(tmp_path, run_trace):
    path = write_trace(run_trace, tmp_path / "trace.csv")
    assert path.read_bytes() == run_trace.csv_text().encode("utf-8")


def test_metrics_of_a_read_back_trace_are_those_of_the_run(tmp_path, run_trace):
    back = read_trace(write_trace(run_trace, tmp_path / "trace.npz"))
    assert bilateral.compute_metrics(back) == bilateral.compute_metrics(run_trace)


def test_save_method_and_explicit_format(tmp_path, run_trace):
    p = run_trace.save(tmp_path / "a.parquet")
    q = run_trace.save(tmp_path / "data.bin", format="npz")  # any suffix with format=
    _assert_same(read_trace(p), run_trace)
    _assert_same(read_trace(q, format="npz"), run_trace)


# ------------------------------------------------------------------ what each file holds


def test_parquet_schema_metadata(tmp_path, run_trace):
    import pyarrow.parquet as pq

    path = write_trace(run_trace, tmp_path / "trace.parquet")
    schema = pq.read_schema(path)
    assert schema.names == list(run_trace.columns)
    assert all(str(f.type) == "double" for f in schema)
    meta = json.loads(schema.metadata[b"bilateral"])
    assert meta["status"] == "ok" and meta["cause"] == "" and meta["t_fail"] is None
    assert meta["scenario_sha256"] == run_trace.scenario.sha256()
    prov = json.loads(meta["provenance"])
    assert prov["scenario_sha256"] == run_trace.scenario.sha256()
    assert prov["scenario"] == "paper-fig4" and prov["version"] == bilateral.__version__
    # the recorded scenario is the canonical JSON whose SHA-256 is the scenario's hash
    assert hashlib.sha256(meta["scenario"].encode()).hexdigest() == run_trace.scenario.sha256()


def test_npz_entries(tmp_path, diverged_trace):
    path = write_trace(diverged_trace, tmp_path / "trace.npz")
    with np.load(path) as z:  # no pickle needed
        assert set(diverged_trace.columns) <= set(z.files)
        assert list(z["meta_columns"]) == list(diverged_trace.columns)
        np.testing.assert_array_equal(z["xm_0"], diverged_trace["xm_0"])
        assert z["xm_0"].shape == (diverged_trace.n_rows,)
        assert str(z["meta_status"]) == "diverged"
        assert str(z["meta_cause"]) == diverged_trace.cause
        assert float(z["meta_t_fail"]) == diverged_trace.t_fail
        assert str(z["meta_scenario_sha256"]) == diverged_trace.scenario.sha256()
        assert json.loads(str(z["meta_provenance"]))["scenario"] == "paper-fig7"
        assert int(z["meta_format_version"]) == 1


def test_mat_variables(tmp_path, diverged_trace):
    from scipy.io import loadmat

    path = write_trace(diverged_trace, tmp_path / "trace.mat")
    m = loadmat(path)
    n = diverged_trace.n_rows
    for col in diverged_trace.columns:
        assert m[col].shape == (n, 1), col  # column vectors, as MATLAB users expect
    np.testing.assert_array_equal(m["xs_1"].ravel(), diverged_trace["xs_1"])
    assert [str(c[0]) for c in m["meta_columns"].ravel()] == list(diverged_trace.columns)
    assert str(m["meta_status"][0]) == "diverged"
    assert float(m["meta_t_fail"][0, 0]) == diverged_trace.t_fail
    assert str(m["meta_scenario_sha256"][0]) == diverged_trace.scenario.sha256()
    assert json.loads(str(m["meta_provenance"][0]))["scenario_sha256"] == \
        diverged_trace.scenario.sha256()


def test_non_ascii_text_survives_every_format(tmp_path, run_trace):
    # a scenario description and a cause with non-ASCII characters (units, dashes)
    from dataclasses import replace

    sc = run_trace.scenario.replace(description="µ-scale — 20 °C, ±5 %")
    tr = replace(run_trace, scenario=sc, cause="blocked — µ ≥ 1")
    for fmt in ("parquet", "npz", "mat"):
        back = read_trace(write_trace(tr, tmp_path / trace_file_name(fmt)))
        assert back.cause == tr.cause, fmt
        assert back.scenario.description == sc.description, fmt
        assert math.isnan(back.t_fail)
