"""Simulate a scenario whose arms are chain arms: the dimension-generic loop, a :class:`Trace`.

:func:`bilateral.simulate` comes here when either arm is not the paper's closed-form planar 3R
(:func:`bilateral.robots.registry.is_closed_form`); the trace's columns are generated from the
arms' dimensions (:mod:`bilateral.trace_layout_nd`), and ``last_state`` is ``(q_m, qd_m, q_s,
qd_s)`` of their lengths.
"""

from __future__ import annotations

import time

import numpy as np

from .errors import SimulationDiverged, SimulationInterrupted
from .interrupts import catch_interrupt
from .loop.nd import ND_STATUS_MESSAGES, loop_of, pack_nd, run_nd_in_spans
from .loop.spans import STATUS_INTERRUPTED
from .loop.status import STATUS_OK
from .trace import Trace


def simulate_nd(scenario, *, raise_on_divergence: bool = False, progress=None) -> Trace:
    """:func:`bilateral.simulate` for a validated scenario with chain arms (same arguments,
    same results and exceptions)."""
    run = pack_nd(scenario)
    log = np.empty((run.n_rows, len(run.columns)))
    loop = loop_of(run)
    t0 = time.perf_counter()
    with catch_interrupt() as flag:
        rows, status, t_fail, y_last = run_nd_in_spans(loop, run, log, flag=flag,
                                                       progress=progress)
    wall = time.perf_counter() - t0
    trace = nd_trace(scenario, run, log, rows, status, t_fail, y_last, wall)
    if trace.status == "interrupted":
        raise SimulationInterrupted(f"simulation interrupted at t = {t_fail:.6g} s; "
                                    f"{trace.n_rows} rows kept", trace=trace, time=t_fail)
    if trace.status == "diverged" and raise_on_divergence:
        raise_diverged(trace, run)
    return trace


def nd_trace(scenario, run, log, rows, status, t_fail, y_last, wall) -> Trace:
    """The :class:`Trace` of a finished run of the dimension-generic loop (``status`` a
    ``STATUS_*`` code of the loop, or ``STATUS_INTERRUPTED``, whose ``t_fail`` is the time
    reached)."""
    cols = run.columns
    if status == STATUS_OK:
        return Trace(log, "ok", "", float("nan"), y_last, scenario, wall, cols)
    if status == STATUS_INTERRUPTED:
        return Trace(log[:rows], "interrupted", f"interrupted by the user at t = {t_fail:.6g} "
                     "s", float(t_fail), y_last, scenario, wall, cols)
    cause = ND_STATUS_MESSAGES[status]
    return Trace(log[:rows], "diverged", cause, float(t_fail), y_last, scenario, wall, cols)


def raise_diverged(trace, run) -> None:
    """Raise :class:`SimulationDiverged` for the diverged ``trace`` of ``run``."""
    nm, y_last = run.dims.n_m, trace.last_state
    raise SimulationDiverged(
        f"simulation diverged at t = {trace.t_fail:.6g} s: {trace.cause}; last good state q_m = "
        f"{np.round(y_last[:nm], 6).tolist()}, q_s = "
        f"{np.round(y_last[2 * nm:2 * nm + run.dims.n_s], 6).tolist()}",
        trace, float(trace.t_fail), trace.cause)
