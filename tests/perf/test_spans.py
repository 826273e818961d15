"""The loop in spans of ticks gives the bits of one span over the whole run, alone and in
batches, for every kind of run; progress is reported between spans."""

from __future__ import annotations

import numpy as np
import pytest

import bilateral
from bilateral.loop import spans
from bilateral.loop.assembly import loop_for
from bilateral.loop.run import work_buffers
from bilateral.simulate import pack_scenario
from bilateral.trace_layout import N_COLUMNS

from .conftest import VARIANTS, variant


def _one_span(scenario):
    r = pack_scenario(scenario)
    log = np.full((r.n_rows, N_COLUMNS), np.nan)
    args = r.loop_args(log)
    rows, status, t_fail, y = loop_for(scenario, r.modes)(*args, (0, r.n_steps),
                                                          work_buffers(args[5]))
    return log[:rows], status, y


@pytest.mark.parametrize("name", sorted(VARIANTS))
@pytest.mark.parametrize("span", [1, 7, 333])
def test_spans_give_the_bits_of_one_span(name, span, monkeypatch):
    scenario = variant(name)
    whole, status, y = _one_span(scenario)
    sub = scenario.simulation.substeps
    monkeypatch.setattr(spans, "SPAN_STEPS", span * sub)  # spans of `span` ticks
    trace = bilateral.simulate(scenario)
    assert np.array_equal(trace.data, whole)
    assert (trace.status == "ok") == (status == 0)
    assert np.array_equal(trace.last_state, y)


def test_batches_in_spans_give_the_bits_of_single_runs(monkeypatch):
    runs = [variant(n) for n in ("fig4", "delay", "diverges", "substeps")]
    runs.append(variant("log-every"))
    alone = [bilateral.simulate(s) for s in runs]
    monkeypatch.setattr(spans, "SPAN_STEPS", 97)
    together = bilateral.simulate_batch(runs, workers=2)
    for a, b in zip(alone, together):
        assert np.array_equal(a.data, b.data) and a.status == b.status
        assert np.array_equal(a.last_state, b.last_state)


def test_progress_is_reported_up_to_the_end(monkeypatch):
    monkeypatch.setattr(spans, "SPAN_STEPS", 500)
    seen = []
    bilateral.simulate(variant("fig4"), progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (2000, 2000) and len(seen) == 4
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_span_sizes():
    assert spans.span_ticks(1) == spans.SPAN_STEPS
    assert spans.span_ticks(4) == spans.SPAN_STEPS // 4
    assert spans.span_ticks(1, runs=10 * spans.SPAN_STEPS, workers=2) == 1  # never 0
