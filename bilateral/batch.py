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

from .controllers.layout import N_MASTER_STATE, N_SLAVE_STATE
from .channels import CHANNELS
from .controllers import CONTROLLER_PAIRS
from .interaction import ENVIRONMENTS, OPERATORS
from .loop import compiled_batch
from .loop.assembly import Parts
from .robots.planar3r import SINGULARITY_TOL
from .scenario import Scenario, load_scenario
from .simulate import PackedRun, make_trace, pack_scenario
from .trace import Trace
from .trace_layout import N_COLUMNS

__all__ = ["simulate_batch", "default_workers", "log_bytes"]


def default_workers() -> int:
    """Worker threads used when none are asked for: numba's thread count (the cores)."""
    return int(numba.config.NUMBA_NUM_THREADS)


def log_bytes(scenario: Scenario) -> int:
    """Memory [bytes] of one run's logged trace: ``ceil(n_steps / log_every)`` rows of
    ``N_COLUMNS`` float64 values."""
    sim = scenario.simulation
    rows = (sim.n_steps + sim.log_every - 1) // sim.log_every
    return rows * N_COLUMNS * 8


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


def _run_group(parts: tuple[str, str, str, str], runs: list[PackedRun], log, starts, ends, rows, status,
               t_fail, y_last, index) -> None:
    """Run the packed ``runs`` of one controller pair and channel in one compiled call; their
    logs go to
    ``log[starts[j]:ends[j]]`` and their results to ``rows[index[j]]``, ... ."""
    n = len(runs)
    mp, mp_len = _stack_ragged([r.master_params for r in runs])
    sp, sp_len = _stack_ragged([r.slave_params for r in runs])
    mstate = np.array([r.master_state0 for r in runs], dtype=float).reshape(n, N_MASTER_STATE)
    sstate = np.array([r.slave_state0 for r in runs], dtype=float).reshape(n, N_SLAVE_STATE)
    n_steps = _stack(runs, "n_steps", np.int64)
    order = np.argsort(-n_steps, kind="stable").astype(np.int64)
    # the group's logs are contiguous only if its runs are; give the kernel one buffer per
    # group and copy back (a no-op view when the whole batch is one group)
    n_rows = ends - starts
    g_start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(n_rows, out=g_start[1:])
    whole = n == len(rows)
    g_log = log if whole else np.empty((int(g_start[-1]), log.shape[1]))
    g_rows = np.zeros(n, dtype=np.int64)
    g_status = np.zeros(n, dtype=np.int64)
    g_fail = np.full(n, np.nan)
    g_last = np.empty((n, y_last.shape[1]))
    grid = (n_steps, _stack(runs, "dt"), _stack(runs, "substeps", np.int64),
            _stack(runs, "log_every", np.int64), _stack(runs, "max_speed"), SINGULARITY_TOL)
    plant = (_stack(runs, "kin_m"), _stack(runs, "theta_m"), _stack(runs, "xhome_m"),
             _stack(runs, "kin_s"), _stack(runs, "theta_s"), _stack(runs, "xhome_s"))
    kernel = compiled_batch(Parts(CONTROLLER_PAIRS.get(parts[0]), CHANNELS.get(parts[1]),
                                  OPERATORS.get(parts[2]), ENVIRONMENTS.get(parts[3])))
    op, op_len = _stack_ragged([r.op_params for r in runs])
    env, env_len = _stack_ragged([r.env_params for r in runs])
    chan = _stack_direction(runs, 0) + _stack_direction(runs, 1)
    # chunks of one run: a free thread takes the next run (dynamic load balancing)
    with numba.parallel_chunksize(1):
        kernel(order, grid, _stack(runs, "y0"), plant, (op, op_len, env, env_len), mp, mp_len,
               mstate, sp, sp_len, sstate, chan, g_log,
               g_start, g_rows, g_status, g_fail, g_last)
    for j, i in enumerate(index):
        if not whole:
            log[starts[j]:ends[j]] = g_log[g_start[j]:g_start[j + 1]]
        rows[i], status[i], t_fail[i] = g_rows[j], g_status[j], g_fail[j]
        y_last[i] = g_last[j]


def simulate_batch(scenarios: Iterable, workers: int | None = None, *,
                   raise_on_divergence: bool = False) -> list[Trace]:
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
    """
    from .errors import ParameterError

    scenarios = [s if isinstance(s, Scenario) else load_scenario(s) for s in scenarios]
    if workers is None:
        workers = default_workers()
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise ParameterError(f"workers: expected an integer >= 1, got {workers!r}")
    if not scenarios:
        return []
    runs = [pack_scenario(s) for s in scenarios]
    n = len(runs)
    # numba's threads exist up front (NUMBA_NUM_THREADS, the cores by default)
    workers = int(min(workers, n, default_workers()))
    n_rows = np.array([r.n_rows for r in runs], dtype=np.int64)
    log_start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(n_rows, out=log_start[1:])
    log = np.empty((int(log_start[-1]), N_COLUMNS))
    n_steps = _stack(runs, "n_steps", np.int64)
    rows = np.zeros(n, dtype=np.int64)
    status = np.zeros(n, dtype=np.int64)
    t_fail = np.full(n, np.nan)
    y_last = np.empty((n, runs[0].y0.shape[0]))
    groups = {}
    for i, r in enumerate(runs):  # one compiled call per combination of parts
        groups.setdefault((r.pair, r.channel, r.operator, r.environment), []).append(i)
    threads = numba.get_num_threads()
    t0 = time.perf_counter()
    try:
        numba.set_num_threads(workers)
        for parts, members in groups.items():
            _run_group(parts, [runs[i] for i in members], log, log_start[members],
                       log_start[np.asarray(members) + 1], rows, status, t_fail, y_last,
                       np.asarray(members, dtype=np.int64))
    finally:
        numba.set_num_threads(threads)
    wall = time.perf_counter() - t0
    # ticks each run executed (a diverged run stopped at t_fail)
    ticks = np.where(status == 0, n_steps,
                     np.rint(np.nan_to_num(t_fail) / _stack(runs, "dt")).astype(np.int64))
    total = max(int(ticks.sum()), 1)
    traces = [make_trace(scenarios[i], log[log_start[i]:log_start[i + 1]], int(rows[i]),
                         int(status[i]), float(t_fail[i]), y_last[i].copy(),
                         wall * workers * int(ticks[i]) / total)
              for i in range(n)]
    if raise_on_divergence:
        for i, trace in enumerate(traces):
            if trace.status != "ok":
                make_trace(scenarios[i], log[log_start[i]:log_start[i + 1]], int(rows[i]),
                           int(status[i]), float(t_fail[i]), y_last[i].copy(),
                           trace.wall_time_s, raise_on_divergence=True)
    return traces
