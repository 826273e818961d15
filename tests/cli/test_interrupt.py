"""Ctrl-C stops a run within about a second, keeps what was computed marked interrupted, and
exits 130; the same from Python raises SimulationInterrupted carrying the partial trace."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np

import bilateral
from bilateral.errors import SimulationInterrupted
from bilateral.interrupts import InterruptFlag
from bilateral.loop import spans


def _warm():
    # compile the loop first, so that the interrupt arrives while it runs
    bilateral.simulate(bilateral.load_scenario("paper-fig4", {"simulation.duration": 0.01}))


def test_sigint_stops_a_long_run_within_two_seconds(tmp_path):
    _warm()
    out = tmp_path / "long"
    # SIGINT at its default in the child, whatever this process inherited (a shell's
    # background job ignores it)
    proc = subprocess.Popen(
        [sys.executable, "-c", "from bilateral.cli.main import entry; entry()", "run",
         "paper-fig4", "--out", str(out), "--set", "simulation.duration=400000",
         "--set", "simulation.log_every=1000"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=dict(os.environ), text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        time.sleep(6.0)  # past start-up and the cached loop's loading, inside the simulation
        assert proc.poll() is None
        sent = time.perf_counter()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
        elapsed = time.perf_counter() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    # a span is about 0.25 s of work (1 s on a loaded machine) and writing 400 rows takes
    # about 0.1 s: 2 s is the bound, with room for a shared machine
    assert elapsed < 2.0, elapsed
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "interrupted"
    assert "interrupted at t =" in err and err.count("\n") == 1
    rows = (out / "trace.csv").read_text().count("\n") - 1
    assert rows == metrics["steps"] >= 1


def test_an_interrupt_between_spans_raises_with_the_partial_trace(monkeypatch):
    monkeypatch.setattr(spans, "SPAN_STEPS", 300)
    calls = []

    def interrupt_after_two_spans(done, total):
        calls.append(done)
        if len(calls) == 2:
            os.kill(os.getpid(), signal.SIGINT)  # as Ctrl-C would, between two spans

    scenario = bilateral.load_scenario("paper-fig4", {"simulation.duration": 2.0})
    full = bilateral.simulate(scenario)
    try:
        bilateral.simulate(scenario, progress=interrupt_after_two_spans)
    except SimulationInterrupted as exc:
        trace, reached = exc.trace, exc.time
    else:
        raise AssertionError("no interrupt")
    assert trace.status == "interrupted" and trace.n_rows == 600
    assert reached == 0.6 and "interrupted by the user at t = 0.6 s" in trace.cause
    assert np.array_equal(trace.data, full.data[:600])  # what was computed is kept, exactly
    m = bilateral.compute_metrics(trace)
    assert m["status"] == "interrupted"


def test_a_batch_interrupt_keeps_every_finished_run(monkeypatch):
    monkeypatch.setattr(spans, "SPAN_STEPS", 400)
    short = bilateral.load_scenario("paper-fig4", {"simulation.duration": 0.2})
    long = bilateral.load_scenario("paper-fig4", {"simulation.duration": 2.0})

    def interrupt(done, total):
        if done >= 1000:
            os.kill(os.getpid(), signal.SIGINT)

    try:
        bilateral.simulate_batch([short, long], workers=2, progress=interrupt)
    except SimulationInterrupted as exc:
        traces = exc.traces
    else:
        raise AssertionError("no interrupt")
    assert [t.status for t in traces] == ["ok", "interrupted"]
    assert np.array_equal(traces[0].data, bilateral.simulate(short).data)
    # spans of 400 ticks (400 steps x 2 workers / 2 runs): the interrupt raised after the
    # span that passed 1000 ticks (it ends at 1200) stops the long run there, its rows exact
    assert traces[1].n_rows == 1200
    assert np.array_equal(traces[1].data, bilateral.simulate(long).data[:1200])


def test_outside_the_main_thread_the_signal_handler_is_left_alone():
    # Python delivers signals to the main thread only: a worker thread must not take SIGINT
    import threading

    from bilateral.interrupts import catch_interrupt

    before = signal.getsignal(signal.SIGINT)
    seen = []

    def worker():
        with catch_interrupt() as flag:
            seen.append((flag, signal.getsignal(signal.SIGINT)))

    thread = threading.Thread(target=worker)
    thread.start()
    thread.join()
    flag, during = seen[0]
    assert isinstance(flag, InterruptFlag) and not flag.raised
    assert during is before
    # in the main thread the handler is replaced inside the block and put back after it
    with catch_interrupt():
        assert signal.getsignal(signal.SIGINT) is not before
    assert signal.getsignal(signal.SIGINT) is before
