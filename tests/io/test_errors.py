"""Every refusal of the trace writers and readers, with its message."""

import json
import warnings

import numpy as np
import pytest

from bilateral import ParameterError, Trace, read_trace, write_trace
from bilateral.trace_io import format_of, parse_formats, trace_file_name
from bilateral.trace_io.metadata import check_version


def _trace(columns):
    return Trace(np.zeros((3, len(columns))), columns=columns)


def test_parse_formats():
    assert parse_formats(None) == ("csv",)
    assert parse_formats([]) == ()
    assert parse_formats(["csv,npz", "MAT", "npz"]) == ("csv", "npz", "mat")
    assert parse_formats("parquet") == ("parquet",)
    with pytest.raises(ParameterError, match=r"--format: unknown trace format 'xls'; expected "
                       r"one of csv, parquet, npz, mat"):
        parse_formats(["csv,xls"], "--format")
    with pytest.raises(ParameterError, match=r"formats: empty format name in 'csv,'"):
        parse_formats(["csv,"])


def test_unknown_suffix_and_format(tmp_path):
    with pytest.raises(ParameterError, match=r"unknown trace file suffix '\.xlsx'; expected one "
                       r"of \.csv, \.parquet, \.npz, \.mat or format="):
        format_of(tmp_path / "t.xlsx")
    with pytest.raises(ParameterError, match=r"format: unknown trace format 'hdf5'"):
        write_trace(_trace(["t"]), tmp_path / "t.h5", format="hdf5")
    with pytest.raises(ParameterError, match=r"format: unknown trace format 'json'"):
        trace_file_name("json")


@pytest.mark.parametrize("columns, data_cols, match", [
    (["t", "a"], 3, r"trace\.columns: expected 3 names \(one per column of data\), got 2"),
    (["t", ""], 2, r"trace\.columns: expected non-empty names, got ''"),
    (["t", "a", "a"], 3, r"trace\.columns: column 'a' appears twice; expected unique names"),
    (["time", "a"], 2, r"trace\.columns: expected a time column 't'"),
])
def test_column_names_are_checked_before_writing(tmp_path, columns, data_cols, match):
    tr = Trace(np.zeros((2, data_cols)), columns=columns)
    with pytest.raises(ParameterError, match=match):
        write_trace(tr, tmp_path / "x.npz")
    assert not (tmp_path / "x.npz").exists()


@pytest.mark.parametrize("fmt", ["npz", "mat"])
def test_meta_prefix_is_reserved(tmp_path, fmt):
    with pytest.raises(ParameterError, match=rf"{fmt}: column 'meta_x': expected a name not "
                       r"starting with 'meta_'"):
        write_trace(_trace(["t", "meta_x"]), tmp_path / f"x.{fmt}")


@pytest.mark.parametrize("bad", ["2x", "x-y", "_x", "a" * 64, "é"])
def test_mat_needs_matlab_names(tmp_path, bad):
    with pytest.raises(ParameterError, match=r"mat: column .*: expected a MATLAB variable name"):
        write_trace(_trace(["t", bad]), tmp_path / "x.mat")
    # the other binary formats take any unique name
    back = read_trace(write_trace(_trace(["t", bad]), tmp_path / "x.npz"))
    assert back.columns == ["t", bad]


def test_parquet_refuses_columns_that_are_not_float64(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.table({"t": [0.0, 1.0], "n": pa.array([1, 2], pa.int64())}),
                   tmp_path / "i.parquet")
    with pytest.raises(ParameterError, match=r"column 'n': expected float64 \(double\), got int64"):
        read_trace(tmp_path / "i.parquet")
    pq.write_table(pa.table({"t": [0.0, None]}), tmp_path / "n.parquet")
    with pytest.raises(ParameterError, match=r"column 't': expected numbers, got 1 null values"):
        read_trace(tmp_path / "n.parquet")


def test_parquet_from_elsewhere_reads_with_defaults(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.table({"t": [0.0, 1.0], "xm_0": [2.0, 3.0], "xm_1": [4.0, 5.0]}),
                   tmp_path / "plain.parquet")
    tr = read_trace(tmp_path / "plain.parquet")
    assert tr.status == "ok" and tr.scenario is None
    np.testing.assert_array_equal(tr.xm, [[2.0, 4.0], [3.0, 5.0]])


def test_npz_and_mat_that_are_not_traces(tmp_path):
    from scipy.io import savemat

    np.savez(tmp_path / "a.npz", x=np.zeros(3))
    with pytest.raises(ParameterError, match=r"expected a bilateral trace \(an entry "
                       r"meta_columns\), got entries \['x'\]"):
        read_trace(tmp_path / "a.npz")
    np.savez(tmp_path / "b.npz", meta_columns=np.array(["t", "y"]), t=np.zeros(3))
    with pytest.raises(ParameterError, match=r"column 'y': listed in meta_columns but missing"):
        read_trace(tmp_path / "b.npz")
    savemat(tmp_path / "a.mat", {"x": np.zeros(3)})
    with pytest.raises(ParameterError, match=r"expected a bilateral trace \(a variable "
                       r"meta_columns\), got variables \['x'\]"):
        read_trace(tmp_path / "a.mat")
    cell = np.empty((2, 1), dtype=object)
    cell[0, 0], cell[1, 0] = "t", "y"
    savemat(tmp_path / "b.mat", {"meta_columns": cell, "t": np.zeros(3)})
    with pytest.raises(ParameterError, match=r"column 'y': listed in meta_columns but missing"):
        read_trace(tmp_path / "b.mat")


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="No such trace file: .*none.parquet"):
        read_trace(tmp_path / "none.parquet")


def test_newer_layout_is_refused(tmp_path):
    with pytest.raises(ParameterError, match=r"f: format_version: expected an integer <= 1 "
                       r"\(this package's trace layout\), got 2"):
        check_version({"format_version": 2}, "f")
    with pytest.raises(ParameterError, match=r"format_version: .* got True"):
        check_version({"format_version": True}, "f")
    tr = _trace(["t", "a"])
    path = write_trace(tr, tmp_path / "x.npz")
    with np.load(path) as z:
        entries = dict(z)
    entries["meta_format_version"] = np.asarray(9)
    np.savez(path, **entries)
    with pytest.raises(ParameterError, match=r"format_version: expected an integer <= 1"):
        read_trace(path)


def _rewrite_scenario(path, edit):
    with np.load(path) as z:
        entries = dict(z)
    entries["meta_scenario"] = np.asarray(edit(str(entries["meta_scenario"])))
    np.savez(path, **entries)


def test_a_recorded_scenario_that_no_longer_validates_is_dropped_with_a_warning(tmp_path,
                                                                                run_trace):
    path = write_trace(run_trace, tmp_path / "x.npz")

    def bad(text):
        data = json.loads(text)
        data["simulation"]["dt"] = -1.0
        return json.dumps(data)

    _rewrite_scenario(path, bad)
    with pytest.warns(UserWarning, match=r"the recorded scenario does not validate "
                      r"\(simulation\.dt: .*\); the trace is read without it"):
        back = read_trace(path)
    assert back.scenario is None and back.status == "ok"


def test_a_recorded_scenario_with_another_hash_is_dropped_with_a_warning(tmp_path, run_trace):
    path = write_trace(run_trace, tmp_path / "x.npz")

    def other(text):
        data = json.loads(text)
        data["seed"] = data["seed"] + 1
        return json.dumps(data)

    _rewrite_scenario(path, other)
    with pytest.warns(UserWarning, match=r"SHA-256 .* differs from the recorded "
                      r"scenario_sha256"):
        back = read_trace(path)
    assert back.scenario is None
    with warnings.catch_warnings():  # the untouched file warns about nothing
        warnings.simplefilter("error")
        assert read_trace(write_trace(run_trace, tmp_path / "y.npz")).scenario is not None
