"""The batch path gives, bit for bit, the traces of the single path (never timed)."""

from __future__ import annotations

import numpy as np
import pytest

import bilateral
from bilateral.batch import default_workers, log_bytes, simulate_batch
from bilateral.errors import ParameterError, SimulationDiverged

from .conftest import VARIANTS, variant


def _assert_same(a: bilateral.Trace, b: bilateral.Trace) -> None:
    # exact: the two paths execute the same compiled loop on the same packed numbers
    assert np.array_equal(a.data, b.data)
    assert np.array_equal(a.last_state, b.last_state)
    assert (a.status, a.cause) == (b.status, b.cause)
    assert np.array_equal(a.t_fail, b.t_fail, equal_nan=True)
    assert a.scenario is b.scenario or a.scenario == b.scenario


@pytest.fixture(scope="module")
def scenarios():
    # every variant, plus runs of different lengths so that the workers' shares differ
    out = [variant(name) for name in sorted(VARIANTS)]
    out.append(variant("fig4", **{"simulation.duration": 0.5}))
    out.append(variant("delay", **{"simulation.duration": 1.25, "simulation.log_every": 4}))
    return out


@pytest.fixture(scope="module")
def singles(scenarios):
    return [bilateral.simulate(s) for s in scenarios]


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_batch_equals_single_runs(scenarios, singles, workers):
    traces = simulate_batch(scenarios, workers=workers)
    assert len(traces) == len(scenarios)
    for single, batched in zip(singles, traces):
        _assert_same(single, batched)


def test_batch_is_independent_of_order_and_company(scenarios, singles):
    order = list(reversed(range(len(scenarios))))
    traces = simulate_batch([scenarios[i] for i in order], workers=2)
    for i, trace in zip(order, traces):
        _assert_same(singles[i], trace)
    alone = simulate_batch([scenarios[3]])
    _assert_same(singles[3], alone[0])


def test_batch_of_names_and_repeats():
    traces = simulate_batch(["paper-fig4"] * 3, workers=2)
    single = bilateral.simulate("paper-fig4")
    for trace in traces:
        _assert_same(single, trace)
        assert trace.status == "ok" and trace.wall_time_s > 0


def test_empty_batch():
    assert simulate_batch([]) == []


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_bad_workers(bad):
    with pytest.raises(ParameterError, match="workers: expected an integer >= 1"):
        simulate_batch([variant("fig4")], workers=bad)


def test_raise_on_divergence_names_the_run():
    runs = [variant("fig4"), variant("diverges")]
    with pytest.raises(SimulationDiverged, match="diverged at t = 0.794 s") as info:
        simulate_batch(runs, raise_on_divergence=True)
    assert info.value.trace.status == "diverged"
    traces = simulate_batch(runs)
    assert [t.status for t in traces] == ["ok", "diverged"]


def test_log_bytes_and_default_workers():
    sc = variant("log-every")  # 2000 ticks, every 7th logged: ceil(2000 / 7) = 286 rows
    assert log_bytes(sc) == 286 * bilateral.simulate(sc).data.shape[1] * 8
    assert default_workers() >= 1
