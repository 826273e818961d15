"""Many chain-arm scenarios at once, on every core: :func:`simulate_batch_nd`.

The planar batch (:mod:`bilateral.batch`) runs one compiled ``prange`` over its runs. The
dimension-generic loop has one specialisation per combination of parts *and dimensions*, so a
batch of chain-arm runs is a pool of worker threads instead, each calling the same compiled
loop :func:`bilateral.simulate` calls, with its own arms and buffers (``pack_nd``,
``loop_args``). The loop is compiled with ``nogil=True``: a thread runs it with the GIL
released, so the threads run in parallel (``bench/batch_nd.py`` measures it). Each run is
packed and run exactly as ``simulate`` runs it, so a run gives bit-identical results alone or
in a batch, on any number of workers.
"""

from __future__ import annotations

import threading
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

import numpy as np

from .errors import SimulationInterrupted
from .interrupts import catch_interrupt
from .loop.nd import loop_of, pack_nd, run_nd_in_spans
from .simulate_nd import nd_trace, raise_diverged
from .trace import Trace

__all__ = ["simulate_batch_nd"]


def simulate_batch_nd(scenarios: list, workers: int, *, raise_on_divergence: bool = False,
                      progress=None) -> list[Trace]:
    """Simulate validated scenarios with chain arms on ``workers`` threads (the arguments,
    results and exceptions of :func:`bilateral.simulate_batch`, which comes here for them).

    Runs start longest first, each on the next free thread; every loop is compiled (or read
    from numba's cache) before the threads start. ``progress(ticks_done, ticks_total)`` is
    called about four times a second with the ticks of every run together.
    """
    runs = [pack_nd(s) for s in scenarios]
    loops = [loop_of(r) for r in runs]
    logs = [np.empty((r.n_rows, len(r.columns))) for r in runs]
    done = [0] * len(runs)
    lock = threading.Lock()
    total = sum(r.n_steps for r in runs)
    results: list = [None] * len(runs)

    def one(i, flag):
        def count(k, n):
            with lock:
                done[i] = k

        t0 = time.perf_counter()
        out = run_nd_in_spans(loops[i], runs[i], logs[i], flag=flag, progress=count)
        results[i] = (*out, time.perf_counter() - t0)

    order = sorted(range(len(runs)), key=lambda i: -runs[i].n_steps)
    with catch_interrupt() as flag, ThreadPoolExecutor(max_workers=workers) as pool:
        pending = {pool.submit(one, i, flag) for i in order}
        while pending:
            finished, pending = wait(pending, timeout=0.25, return_when=FIRST_COMPLETED)
            for f in finished:
                f.result()  # a run's exception (a compile failure) ends the batch with it
            if progress is not None:
                with lock:
                    progress(sum(done), total)
    traces = []
    for i, (scenario, run) in enumerate(zip(scenarios, runs)):
        rows, status, t_fail, y_last, wall = results[i]
        traces.append(nd_trace(scenario, run, logs[i], rows, status, t_fail, y_last, wall))
    if any(t.status == "interrupted" for t in traces):
        ok = sum(t.status != "interrupted" for t in traces)
        raise SimulationInterrupted(f"batch interrupted: {ok} of {len(traces)} runs had "
                                    "finished", traces=traces)
    if raise_on_divergence:
        for trace, run in zip(traces, runs):
            if trace.status == "diverged":
                raise_diverged(trace, run)
    return traces
