"""The Trace's Python API: groups as attributes, to_dict, to_pandas."""

import copy
import pickle
import sys

import numpy as np
import pytest

from bilateral import MissingDependencyError, Trace, load_scenario, simulate
from bilateral.trace_layout import GROUPS


@pytest.fixture(scope="module")
def trace():
    return simulate(load_scenario("paper-fig4", {"simulation.duration": 0.1}))


def test_every_group_is_an_attribute(trace):
    assert trace.groups == tuple(g[0] for g in GROUPS)
    for name in trace.groups:
        np.testing.assert_array_equal(getattr(trace, name), trace[name])
    # 100 ticks: rows at t_0 ... t_100, the last the state at the end of the run
    assert trace.xm.shape == (101, 3) and trace.theta.shape == (101, 6)
    assert trace.t.shape == (101,)
    # a view into data, as trace["xm"] is
    assert np.shares_memory(trace.fh, trace.data)


def test_unknown_attribute_names_the_groups(trace):
    with pytest.raises(AttributeError, match=r"Trace has no attribute or group 'xq'; the groups "
                       r"are t, qm, qdm, qs, qds, xm, .*, theta \(a single column: "
                       r"trace\['xm_0'\]\)"):
        trace.xq
    assert not hasattr(trace, "xm_0")  # a column is an item, not an attribute
    assert hasattr(trace, "xm")


def test_unknown_item_names_the_groups(trace):
    with pytest.raises(KeyError, match=r"unknown signal 'xq'; expected one of t, qm, .* or a "
                       "column such as xm_0"):
        trace["xq"]


def test_copy_and_pickle_still_work(trace):
    for other in (copy.copy(trace), copy.deepcopy(trace), pickle.loads(pickle.dumps(trace))):
        np.testing.assert_array_equal(other.xs, trace.xs)
        assert other.scenario == trace.scenario


def test_groups_follow_the_columns_not_a_fixed_layout():
    cols = ["t", "qm_0", "qm_1", "qm_2", "qm_3", "b_0", "V", "b_1", "V_s", "c_1", "c_0", "x_01"]
    data = np.arange(5 * len(cols), dtype=float).reshape(5, len(cols))
    tr = Trace(data, columns=cols)
    assert tr.groups == ("t", "qm", "b", "V", "V_s", "x_01")  # c's indices are out of order
    assert tr.qm.shape == (5, 4)
    np.testing.assert_array_equal(tr.b, data[:, [5, 7]])  # not contiguous: a copy
    assert tr.V.shape == (5,) and tr.V_s.shape == (5,)
    np.testing.assert_array_equal(tr["c_0"], data[:, 10])  # still readable by column
    with pytest.raises(AttributeError, match="the groups are t, qm, b, V, V_s, x_01"):
        tr.c


def test_to_dict(trace):
    d = trace.to_dict()
    assert list(d) == trace.columns
    for i, name in enumerate(trace.columns):
        np.testing.assert_array_equal(d[name], trace.data[:, i])
        assert d[name].shape == (trace.n_rows,)
    d["xm_0"][:] = 99.0  # copies: the trace is untouched
    assert not np.any(trace["xm_0"] == 99.0)
    g = trace.to_dict(groups=True)
    assert list(g) == list(trace.groups)
    assert g["t"].shape == (101,) and g["xm"].shape == (101, 3)
    assert not np.shares_memory(g["xm"], trace.data)


def test_to_pandas(trace):
    df = trace.to_pandas()
    assert df.index.name == "t"
    assert list(df.columns) == trace.columns[1:]
    np.testing.assert_array_equal(df.index.to_numpy().view(np.uint64),
                                  trace.t.view(np.uint64))
    np.testing.assert_array_equal(df.to_numpy().view(np.uint64),
                                  trace.data[:, 1:].view(np.uint64))
    assert df.attrs["status"] == "ok"
    assert df.attrs["scenario_sha256"] == trace.scenario.sha256()
    assert df.loc[trace.t[3], "xm_1"] == trace["xm_1"][3]


def test_to_pandas_without_pandas_says_so(trace, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    with pytest.raises(MissingDependencyError, match=r"Trace\.to_pandas: needs pandas, which is "
                       r"not installed; expected `pip install pandas`"):
        trace.to_pandas()
    with pytest.raises(ImportError):  # and it is an ImportError, as callers expect
        trace.to_pandas()
