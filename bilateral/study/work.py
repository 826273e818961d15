"""What a worker does with a chunk of runs: one compiled batch, metrics, kept rows of traces.

:func:`run_chunk` is the one function every executor calls (in this process, in a pool
process, on a Dask worker): the same scenarios give the same bits wherever it runs, since
:func:`bilateral.simulate_batch` gives each run the bits of ``simulate(scenario)``. A worker
process compiles the loop once, on its first chunk (or loads it from numba's cache), and
reuses it for every chunk after.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..trace_layout import N_COLUMNS

from ..batch import simulate_batch
from ..errors import SimulationInterrupted
from ..metrics import compute_metrics


class RunResult(NamedTuple):
    """What a worker sends back for one run.

    Attributes
    ----------
    status : str
        ``"ok"`` or ``"diverged"``.
    cause : str
        Why a diverged run stopped.
    metrics : dict
        The JSON form of :func:`~bilateral.compute_metrics`.
    rows : ndarray, shape (n_kept, n_columns), or None
        The kept rows of the trace (``keep`` ``"decimated"`` or ``"full"``).
    """

    status: str
    cause: str
    metrics: dict
    rows: np.ndarray | None


def kept_rows(data: np.ndarray, keep: str, decimate: int) -> np.ndarray | None:
    """The rows of a trace that a study keeps: none, every ``decimate``-th, or all.

    A study's trace files hold the columns of :mod:`bilateral.trace_layout`; the columns a
    channel adds after them (the energy columns of ``wave`` and ``tdpa``) are not kept, so one
    chunk may mix runs over every channel.
    """
    if keep == "metrics":
        return None
    data = data[:, :N_COLUMNS]
    if keep == "decimated":
        return np.ascontiguousarray(data[::decimate])
    return np.ascontiguousarray(data)


def run_chunk(scenarios: list, keep: str = "metrics", decimate: int = 1,
              threads: int = 1, progress=None) -> list[RunResult | None]:
    """Simulate a chunk of scenarios in one batch on ``threads`` threads.

    Returns
    -------
    list of RunResult or None
        One per scenario, in order; ``None`` for a run that Ctrl-C stopped before it finished
        (only in the process that received the interrupt).
    """
    try:
        traces = simulate_batch(scenarios, workers=threads, progress=progress)
    except SimulationInterrupted as exc:
        traces = exc.traces
    out = []
    for trace in traces:
        if trace.status == "interrupted":
            out.append(None)
            continue
        out.append(RunResult(trace.status, trace.cause, compute_metrics(trace).to_json_dict(),
                             kept_rows(trace.data, keep, decimate)))
    return out
