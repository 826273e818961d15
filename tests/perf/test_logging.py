"""Decimated logging keeps exactly every N-th row of the full log (never timed)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import bilateral

from .conftest import variant


@pytest.fixture(scope="module")
def full():
    return bilateral.simulate(variant("fig4"))


@pytest.mark.parametrize("every", [1, 2, 7, 1000, 1999, 2000, 5000])
def test_every_nth_row(full, every):
    trace = bilateral.simulate(variant("fig4", **{"simulation.log_every": every}))
    # the plant and the controllers do not depend on what is logged: exact equality; rows at
    # every multiple of `every` from tick 0 to tick 2000 (the end of the run) inclusive
    assert trace.data.shape[0] == 2000 // every + 1
    assert np.array_equal(trace.data, full.data[::every])
    assert np.array_equal(trace.last_state, full.last_state)


@pytest.mark.parametrize("every", [3, 50])
def test_every_nth_row_of_a_diverged_run(every):
    full = bilateral.simulate(variant("diverges"))
    trace = bilateral.simulate(variant("diverges", **{"simulation.log_every": every}))
    assert trace.status == full.status == "diverged"
    assert trace.t_fail == full.t_fail
    # rows up to the last good tick: the full log's rows 0, N, 2N, ... below its length
    assert np.array_equal(trace.data, full.data[::every])
    assert np.isfinite(trace.data).all()


def test_memory_is_bounded_by_log_every():
    from bilateral.batch import log_bytes

    hour = bilateral.load_scenario("paper-fig4", {"simulation.duration": 3600.0,
                                                  "simulation.log_every": 100})
    # 3.6e6 ticks / 100 = 36,000 rows and the end row, of 52 float64: 15 MB, independent of
    # anything else
    assert log_bytes(hour) == 36_001 * 52 * 8
