"""Running a compiled loop in spans of ticks: interrupts, progress, the same bits.

The loop keeps its whole state in the arrays it is given (plant state, controller states, the
channel's buffers), so running ``[0, n)`` as ``[0, a), [a, b), ..., [z, n)`` gives the bits of
one call (``tests/perf``). Between spans the driver checks the interrupt flag
(:mod:`bilateral.interrupts`) and reports progress.
"""

from __future__ import annotations

import numpy as np
from numba.core.errors import NumbaError

from ..errors import ParameterError
from .run import work_buffers
from .status import STATUS_OK

SPAN_STEPS = 250_000
"""Integrator steps (ticks x substeps, summed over the runs of a batch, per worker) in one span:
about a quarter of a second at the paper pair's speed, a second for the slowest pair."""

STATUS_INTERRUPTED = -1
"""Status of a run stopped by the user between two spans (never the loop's own)."""


def span_ticks(substeps: int, runs: int = 1, workers: int = 1) -> int:
    """Ticks per span for ``runs`` runs of ``substeps`` RK4 steps per tick on ``workers``
    threads (at least 1)."""
    return max(1, SPAN_STEPS * max(1, workers) // (max(1, substeps) * max(1, runs)))


def compile_failure(parts: tuple[str, str, str, str], exc: Exception) -> ParameterError:
    """The one-line error for a combination of parts whose kernels numba could not compile
    into the loop (a plug-in's kernel that returns the wrong shape, say)."""
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    detail = next((ln for ln in lines if not ln.startswith(("Failed in", "During:", "File "))),
                  lines[0] if lines else type(exc).__name__)
    pair, channel, operator, environment = parts
    return ParameterError(
        f"controllers.kind = {pair!r}, channel.kind = {channel!r}, operator.kind = "
        f"{operator!r}, environment.kind = {environment!r}: the loop could not be compiled with "
        f"these parts ({detail[:200]}); expected kernels of the documented signatures "
        "(docs/extending.md)")


def run_in_spans(loop, run, log, *, flag=None, progress=None):
    """Run the packed ``run`` (:class:`bilateral.simulate.PackedRun`) with the compiled
    ``loop``; returns ``(rows, status, t_fail, y_last)``, ``status`` the loop's or
    :data:`STATUS_INTERRUPTED`.

    ``flag`` (an :class:`~bilateral.interrupts.InterruptFlag`) is checked between spans;
    ``progress(ticks_done, ticks_total)`` is called after each span.
    """
    grid, y, plant, forces, ctrl, chan, _ = run.loop_args(log)
    work = work_buffers(chan)
    n = run.n_steps
    step = span_ticks(run.substeps)
    k, rows, status, t_fail = 0, 0, STATUS_OK, np.nan
    while k < n:
        stop = min(n, k + step)
        try:
            rows, status, t_fail, y = loop(grid, y, plant, forces, ctrl, chan, log, (k, stop),
                                           work)
        except NumbaError as exc:
            raise compile_failure((run.pair, run.channel, run.operator, run.environment),
                                  exc) from None
        if status != STATUS_OK:
            return rows, status, t_fail, y
        k = stop
        if progress is not None:
            progress(k, n)
        if flag is not None and flag.raised and k < n:
            return rows, STATUS_INTERRUPTED, k * run.dt, y
    return rows, status, t_fail, y
