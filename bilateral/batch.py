"""Many scenarios in one compiled call, on every core: :func:`simulate_batch`.

Each run is packed exactly as :func:`bilateral.simulate` packs it
(:func:`~bilateral.simulate.pack_scenario`) and executes exactly the same compiled loop
(the loop compiled for its controller pair, :func:`~bilateral.loop.compiled_loop`), called
from a numba ``prange`` over worker threads (:func:`~bilateral.loop.compiled_batch`; runs of
different pairs go in one call per pair). So a run gives bit-identical results alone or in a
batch, with or without other runs beside it, on any number of workers.

Threads rather than processes: the runs share nothing but read-only parameters, a thread costs
nothing to start, and no trace is pickled back. ``bench/batch_scaling.py`` measures both.
"""

from __future__ import annotations

import time
from collections.abc import Iterable

import numba
import numpy as np
from numba.core.errors import NumbaError

from .controllers.layout import (
    N_MASTER_IN, N_MASTER_OUT, N_MASTER_STATE, N_SLAVE_IN, N_SLAVE_OUT, N_SLAVE_STATE)
from .mapping.channel import channel_named
from .errors import ParameterError, SimulationInterrupted
from .controllers import CONTROLLER_PAIRS
from .interaction import ENVIRONMENTS, OPERATORS
from .loop import compiled_batch
from .interrupts import catch_interrupt
from .loop.assembly import Parts
from .loop.spans import STATUS_INTERRUPTED, compile_failure, span_ticks
from .loop.status import STATUS_OK
from .robots.planar3r import SINGULARITY_TOL
from .robots.registry import is_closed_form
from .scenario import Scenario, load_scenario
from .simulate import PackedRun, make_trace, pack_scenario
from .trace import Trace
from .trace_channel import log_width

__all__ = ["simulate_batch", "default_workers", "log_bytes"]


def default_workers() -> int:
    """Worker threads used when none are asked for: numba's thread count (the cores)."""
    return int(numba.config.NUMBA_NUM_THREADS)


def log_bytes(scenario: Scenario) -> int:
    """Memory [bytes] of one run's logged trace: ``n_steps // log_every + 1`` rows of
    ``N_COLUMNS`` float64 values (and the channel's own columns, if it logs any; on chain arms,
    the columns of their dimensions)."""
    sim = scenario.simulation
    rows = sim.n_steps // sim.log_every + 1
    if not is_closed_form(scenario):  # chain arms: the columns of their dimensions
        from .trace_layout_nd import column_names_for

        m, s = scenario.master.arms(), scenario.slave.arms()
        return rows * len(column_names_for(m.dof, s.dof, m.task_dim, m.nominal.base.count)) * 8
    return rows * log_width(scenario) * 8


def _stack(runs: list[PackedRun], name: str, dtype=float) -> np.ndarray:
    return np.ascontiguousarray(np.array([getattr(r, name) for r in runs], dtype=dtype))


def _stack_ragged(arrays: list[np.ndarray], dtype=float) -> tuple[np.ndarray, np.ndarray]:
    width = max(max(a.shape[0] for a in arrays), 1)
    out = np.zeros((len(arrays), width), dtype=dtype)
    for i, a in enumerate(arrays):
        out[i, :a.shape[0]] = a
    return out, np.array([a.shape[0] for a in arrays], dtype=np.int64)


def _stack_direction(runs: list[PackedRun], d: int) -> tuple:
    ip, ip_len = _stack_ragged([r.chan[d].ip for r in runs], np.int64)
    fp, fp_len = _stack_ragged([r.chan[d].fp for r in runs])
    return (np.array([r.chan[d].rows for r in runs], dtype=np.int64),
            np.array([r.chan[d].int_state for r in runs], dtype=np.int64), ip, ip_len, fp, fp_len)


def _stack_work(runs: list[PackedRun]) -> tuple:
    """Every run's loop buffers (:func:`~bilateral.loop.run.work_buffers`), stacked with room
    for the largest."""
    n = len(runs)
    ms_rows = max(r.chan[0].rows for r in runs)
    sm_rows = max(r.chan[1].rows for r in runs)
    return (np.empty((n, N_MASTER_IN)), np.empty((n, N_MASTER_OUT)), np.empty((n, N_SLAVE_IN)),
            np.empty((n, N_SLAVE_OUT)), np.empty((n, sm_rows, 6)), np.empty((n, ms_rows, 9)),
            np.zeros((n, max(r.chan[1].int_state for r in runs)), dtype=np.int64),
            np.zeros((n, max(r.chan[0].int_state for r in runs)), dtype=np.int64))


class _Group:
    """The runs of one combination of parts, stacked for the batch kernel, advanced span by
    span; logs into one buffer of its own (copied back unless the group is the whole batch)."""

    def __init__(self, parts: tuple[str, str, str, str, tuple, tuple], runs: list[PackedRun],
                 log, starts, ends, whole: bool):
        n = len(runs)
        self.runs, self.starts, self.ends, self.whole = runs, starts, ends, whole
        self.n_steps = _stack(runs, "n_steps", np.int64)
        self.order = np.argsort(-self.n_steps, kind="stable").astype(np.int64)
        self.start = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(ends - starts, out=self.start[1:])
        self.log = log if whole else np.empty((int(self.start[-1]), log.shape[1]))
        self.rows = np.zeros(n, dtype=np.int64)
        self.status = np.zeros(n, dtype=np.int64)
        self.t_fail = np.full(n, np.nan)
        self.y = _stack(runs, "y0")
        mp, mp_len = _stack_ragged([r.master_params for r in runs])
        sp, sp_len = _stack_ragged([r.slave_params for r in runs])
        mstate = np.array([r.master_state0 for r in runs], dtype=float).reshape(n, N_MASTER_STATE)
        sstate = np.array([r.slave_state0 for r in runs], dtype=float).reshape(n, N_SLAVE_STATE)
        op, op_len = _stack_ragged([r.op_params for r in runs])
        env, env_len = _stack_ragged([r.env_params for r in runs])
        grid = (self.n_steps, _stack(runs, "dt"), _stack(runs, "substeps", np.int64),
                _stack(runs, "log_every", np.int64), _stack(runs, "max_speed"), SINGULARITY_TOL)
        plant = (_stack(runs, "kin_m"), _stack(runs, "theta_m"), _stack(runs, "xhome_m"),
                 _stack(runs, "kin_s"), _stack(runs, "theta_s"), _stack(runs, "xhome_s"))
        chan = _stack_direction(runs, 0) + _stack_direction(runs, 1)
        self.parts = parts
        self.kernel = compiled_batch(Parts(CONTROLLER_PAIRS.get(parts[0]), channel_named(parts[1]),
                                           OPERATORS.get(parts[2]), ENVIRONMENTS.get(parts[3]),
                                           parts[4], parts[5]))
        self.fixed = (grid, plant, (op, op_len, env, env_len), mp, mp_len, mstate, sp, sp_len,
                      sstate, chan)
        self.work = _stack_work(runs)

    def advance(self, span: tuple[int, int]) -> None:
        """Every run still going, over ticks ``span``."""
        grid, plant, forces, mp, mp_len, mstate, sp, sp_len, sstate, chan = self.fixed
        # chunks of one run: a free thread takes the next run (dynamic load balancing)
        try:
            with numba.parallel_chunksize(1):
                self.kernel(self.order, grid, self.y, plant, forces, mp, mp_len, mstate, sp,
                            sp_len, sstate, chan, self.log, self.start, span, self.work,
                            self.rows, self.status, self.t_fail)
        except NumbaError as exc:
            raise compile_failure(self.parts[:4], exc) from None

    def store(self, log, rows, status, t_fail, y_last, index, reached: int) -> None:
        """Copy the group's results to the batch's arrays at ``index``; runs still going at
        tick ``reached`` are marked interrupted there."""
        for j, i in enumerate(index):
            if not self.whole:
                log[self.starts[j]:self.ends[j]] = self.log[self.start[j]:self.start[j + 1]]
            rows[i], status[i], t_fail[i] = self.rows[j], self.status[j], self.t_fail[j]
            if status[i] == STATUS_OK and reached < self.n_steps[j]:
                status[i] = STATUS_INTERRUPTED
                t_fail[i] = reached * self.runs[j].dt
            y_last[i] = self.y[j]


def simulate_batch(scenarios: Iterable, workers: int | None = None, *,
                   raise_on_divergence: bool = False, progress=None) -> list[Trace]:
    """Simulate many scenarios in one compiled call, spread over ``workers`` threads.

    Parameters
    ----------
    scenarios : iterable of Scenario, str or Path
        The runs (built-in names and TOML paths are loaded).
    workers : int, optional
        Worker threads, >= 1; default :func:`default_workers` (every core), which is also the
        most that is used. Runs start longest first, each on the next free thread, so that
        the threads finish together.
    raise_on_divergence : bool
        Raise :class:`~bilateral.errors.SimulationDiverged` for the first run (in input order)
        that diverged, instead of returning its trace marked ``status = "diverged"``.
    progress : callable, optional
        ``progress(ticks_done, ticks_total)`` over the longest run, about four times a second.

    Scenarios with chain arms run on a pool of threads (:mod:`bilateral.batch_nd`), the
    planar ones as above, each group in turn.

    Returns
    -------
    list of Trace
        One per scenario, in input order; each equal, bit for bit, to ``simulate(scenario)``.
        Their ``data`` arrays are views into one buffer of
        ``sum(log_bytes(s) for s in scenarios)`` bytes. ``wall_time_s`` of each is its share of
        the batch's wall time in proportion to its ticks, times the number of workers (an
        estimate of the time the run alone would take).

    Raises
    ------
    ParameterError
        ``workers`` is not an integer >= 1.
    SimulationInterrupted
        Ctrl-C while it ran: it stops within about a second; the exception's ``traces`` hold
        every run, finished ones as they ended and the others marked ``"interrupted"``.
    """

    scenarios = [s if isinstance(s, Scenario) else load_scenario(s) for s in scenarios]
    if workers is None:
        workers = default_workers()
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise ParameterError(f"workers: expected an integer >= 1, got {workers!r}")
    if not scenarios:
        return []
    if not all(is_closed_form(s) for s in scenarios):  # chain arms: a pool of threads
        return _with_chain_arms(scenarios, workers, raise_on_divergence, progress)
    runs = [pack_scenario(s) for s in scenarios]
    n = len(runs)
    # numba's threads exist up front (NUMBA_NUM_THREADS, the cores by default)
    workers = int(min(workers, n, default_workers()))
    n_rows = np.array([r.n_rows for r in runs], dtype=np.int64)
    log_start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(n_rows, out=log_start[1:])
    # one width for every run (the widest channel's); each trace keeps its own columns
    widths = [log_width(s) for s in scenarios]
    log = np.empty((int(log_start[-1]), max(widths)))
    n_steps = _stack(runs, "n_steps", np.int64)
    rows = np.zeros(n, dtype=np.int64)
    status = np.zeros(n, dtype=np.int64)
    t_fail = np.full(n, np.nan)
    y_last = np.empty((n, runs[0].y0.shape[0]))
    groups = {}
    for i, r in enumerate(runs):  # one compiled kernel per combination of parts and modes
        groups.setdefault((r.pair, r.channel, r.operator, r.environment, r.modes,
                           r.part_modes), []).append(i)
    built = [(np.asarray(members, dtype=np.int64),
              _Group(parts, [runs[i] for i in members], log, log_start[members],
                     log_start[np.asarray(members) + 1], len(members) == n))
             for parts, members in groups.items()]
    # spans of ticks common to every run, sized so that a span takes about a quarter of a
    # second; between spans an interrupt is noticed and progress reported
    longest = int(n_steps.max())
    step = span_ticks(max(r.substeps for r in runs), n, workers)
    threads = numba.get_num_threads()
    t0 = time.perf_counter()
    k = 0
    try:
        numba.set_num_threads(workers)
        with catch_interrupt() as flag:
            while k < longest and not flag.raised:
                stop = min(longest, k + step)
                for _, group in built:
                    group.advance((k, stop))
                k = stop
                if progress is not None:
                    progress(k, longest)
    finally:
        numba.set_num_threads(threads)
    for index, group in built:
        group.store(log, rows, status, t_fail, y_last, index, k)
    wall = time.perf_counter() - t0
    # ticks each run executed (a diverged run stopped at t_fail)
    ticks = np.where(status == STATUS_OK, n_steps,
                     np.rint(np.nan_to_num(t_fail) / _stack(runs, "dt")).astype(np.int64))
    total = max(int(ticks.sum()), 1)
    traces = [make_trace(scenarios[i], log[log_start[i]:log_start[i + 1], :widths[i]],
                         int(rows[i]), int(status[i]), float(t_fail[i]), y_last[i].copy(),
                         wall * workers * int(ticks[i]) / total)
              for i in range(n)]
    if k < longest:
        done = sum(t.status != "interrupted" for t in traces)
        raise SimulationInterrupted(f"batch interrupted after {k:,} ticks: {done} of {n} runs "
                                    "had finished", traces=traces)
    if raise_on_divergence:
        for i, trace in enumerate(traces):
            if trace.status == "diverged":
                make_trace(scenarios[i], log[log_start[i]:log_start[i + 1], :widths[i]],
                           int(rows[i]),
                           int(status[i]), float(t_fail[i]), y_last[i].copy(),
                           trace.wall_time_s, raise_on_divergence=True)
    return traces


def _with_chain_arms(scenarios, workers, raise_on_divergence, progress) -> list[Trace]:
    """:func:`simulate_batch` of runs some of which have chain arms: the planar runs first (in
    one compiled call), then the chain-arm runs (:func:`~bilateral.batch_nd.simulate_batch_nd`);
    an interrupt in the first group leaves the second unrun (zero-row traces marked
    ``"interrupted"``)."""
    from .batch_nd import simulate_batch_nd
    from .loop.nd import pack_nd

    workers = int(min(workers, len(scenarios), default_workers()))
    chain = [i for i, s in enumerate(scenarios) if not is_closed_form(s)]
    planar = [i for i, s in enumerate(scenarios) if is_closed_form(s)]
    traces: list = [None] * len(scenarios)
    stopped = None
    for group, runner in ((planar, simulate_batch), (chain, simulate_batch_nd)):
        if not group:
            continue
        if stopped is not None:
            for i in group:
                run = pack_nd(scenarios[i])
                traces[i] = Trace(np.empty((0, len(run.columns))), "interrupted", "the batch "
                                  "was interrupted before this run started", 0.0,
                                  np.full(run.y0.shape[0], np.nan), scenarios[i], 0.0,
                                  run.columns)
            continue
        try:
            out = runner([scenarios[i] for i in group], workers,
                         raise_on_divergence=raise_on_divergence, progress=progress)
        except SimulationInterrupted as exc:
            out, stopped = exc.traces, exc
        for i, trace in zip(group, out):
            traces[i] = trace
    if stopped is not None:
        done = sum(t.status != "interrupted" for t in traces)
        raise SimulationInterrupted(f"batch interrupted: {done} of {len(traces)} runs had "
                                    "finished", traces=traces)
    return traces
