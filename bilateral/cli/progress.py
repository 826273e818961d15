"""Progress on a terminal: one line on stderr, rewritten in place, for work that takes more
than a couple of seconds; a line saying so when the loop is being compiled. Silent when stderr
is not a terminal or with ``--quiet``.

:class:`Progress` follows one run, or several one after the other (:meth:`Progress.run`
names the next: ``compare``, ``reproduce``); :class:`RunsProgress` follows the chunks of runs
of ``bilateral batch``, counting the runs done and the time left for all of them.
"""

from __future__ import annotations

import sys
import threading
import time

QUIET = False
"""Set by the CLI's ``--quiet``."""

SHOW_AFTER_S = 2.0
"""Progress appears only for work still running after this long [s]."""
COMPILE_NOTICE_S = 1.5
"""A first span not back after this long [s] is compiling: say so, once per process."""
REFRESH_S = 0.25
"""The line is rewritten at most this often [s]."""

_NOTICE_GIVEN = [False]


def enabled(stream=None) -> bool:
    """True when progress should be shown on ``stream`` (stderr by default)."""
    stream = stream or sys.stderr
    return not QUIET and hasattr(stream, "isatty") and stream.isatty()


def _eta(seconds: float) -> str:
    if not seconds == seconds or seconds == float("inf"):  # NaN or no rate yet
        return "? s left"
    return f"{seconds:.0f} s left"


class Progress:
    """A callable ``progress(done, total)`` for :func:`bilateral.simulate` and
    :func:`bilateral.simulate_batch`; use as a context manager (it clears its line).

    Parameters
    ----------
    label : str
        What runs, at the start of the line.
    unit : str
        What ``done`` and ``total`` count.
    stream : file, optional
        Where the line goes (stderr by default); nothing is written unless it is a terminal.
    """

    def __init__(self, label: str, unit: str = "ticks", stream=None):
        self.label, self.unit = label, unit
        self.name = label
        self.stream = stream or sys.stderr
        self.on = enabled(self.stream)
        self.t_start = time.perf_counter()
        self.shown = False
        self.width = 0
        self.last = 0.0
        self._fresh()
        self.timer = None
        if self.on and not _NOTICE_GIVEN[0]:
            self.timer = threading.Timer(COMPILE_NOTICE_S, self._compiling)
            self.timer.daemon = True
            self.timer.start()

    def _fresh(self) -> None:
        """Measure the rate afresh from the next call (a new run: maybe a new compilation)."""
        self.first = True
        self.t0 = time.perf_counter()
        self.start_done = 0

    def _compiling(self):
        if self.first:
            _NOTICE_GIVEN[0] = True
            self._write(f"{self.label}: compiling the loop for these parts (once; later runs "
                        "load it from the cache) ...", end="\n")

    def run(self, index: int, count: int, name: str):
        """The next of several runs, ``index`` (from 1) of ``count``: returns ``self``, to be
        passed as the run's ``progress``."""
        self.label = f"{self.name}: run {index} of {count} ({name})"
        self._fresh()
        if self.on and time.perf_counter() - self.t_start >= SHOW_AFTER_S:
            self._write(self.label)
        return self

    def __call__(self, done: int, total: int) -> None:
        now = time.perf_counter()
        if self.first:  # the first span includes loading or compiling the loop: rate from here
            self.first = False
            if self.timer is not None:
                self.timer.cancel()
            self.t0, self.start_done = now, done
            rate = float("nan")
        else:
            rate = (done - self.start_done) / max(now - self.t0, 1e-9)
        if not self.on or now - self.t_start < SHOW_AFTER_S or now - self.last < REFRESH_S:
            return
        self.last = now
        self._write(self.line(done, total, rate))

    def line(self, done: int, total: int, rate: float) -> str:
        """The text shown after ``done`` of ``total`` at ``rate`` [unit/s] (NaN: not known)."""
        text = f"{self.label}: {100 * done / max(total, 1):5.1f} % of {total:,} {self.unit}"
        if rate == rate:
            eta = (total - done) / rate if rate > 0 else float("nan")
            text += f", {rate:,.0f} {self.unit}/s, {_eta(eta)}"
        return text

    def _write(self, text: str, end: str = "") -> None:
        if end:  # a line of its own: clear the progress line first
            self.stream.write("\r" + " " * self.width + "\r" + text + end)
            self.shown = False
            self.width = 0
        else:
            self.width = max(self.width, len(text))
            self.stream.write("\r" + text.ljust(self.width))
            self.shown = True
        self.stream.flush()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.timer is not None:
            self.timer.cancel()
        if self.shown:
            self.stream.write("\r" + " " * self.width + "\r")
            self.stream.flush()
        return False


class RunsProgress(Progress):
    """Progress of many runs executed in chunks (``bilateral batch``): the runs done of all,
    the current chunk's ticks, and the time left for every run.

    Call :meth:`chunk` before each chunk, then pass the object as the chunk's ``progress``.
    Within a chunk the runs advance together, tick by tick, so after ``done`` ticks a run of
    ``n`` ticks has done ``min(done, n)`` of them: the work done is counted in ticks over every
    run (a run that diverged counts as going on until its length).

    Parameters
    ----------
    label : str
        What runs, at the start of the line.
    n_steps : sequence of int
        Ticks of every run, in run order.
    stream : file, optional
        As for :class:`Progress`.
    """

    def __init__(self, label: str, n_steps, stream=None):
        super().__init__(label, "ticks", stream)
        self.n_steps = [int(n) for n in n_steps]
        self.total_work = max(sum(self.n_steps), 1)
        self.before_runs = 0     # runs of the chunks done
        self.before_work = 0     # their ticks
        self.steps = []          # ticks of the runs of the current chunk
        self.chunks = 0
        self.t_rate, self.work_rate = None, 0

    def chunk(self, first: int, count: int) -> "RunsProgress":
        """The next chunk: runs ``first`` to ``first + count - 1`` (from 0); returns ``self``."""
        self.before_runs = first
        self.before_work = sum(self.n_steps[:first])
        self.steps = self.n_steps[first:first + count]
        self.chunks += 1
        return self

    def runs_done(self, done: int) -> int:
        """Runs finished after ``done`` ticks of the current chunk."""
        return self.before_runs + sum(1 for n in self.steps if n <= done)

    def __call__(self, done: int, total: int) -> None:
        now = time.perf_counter()
        work = self.before_work + sum(min(done, n) for n in self.steps)
        if self.t_rate is None:  # the first span includes loading or compiling: rate from here
            if self.timer is not None:
                self.timer.cancel()
            self.first = False
            self.t_rate, self.work_rate = now, work
            rate = float("nan")
        else:
            rate = (work - self.work_rate) / max(now - self.t_rate, 1e-9)
        if not self.on or now - self.t_start < SHOW_AFTER_S or now - self.last < REFRESH_S:
            return
        self.last = now
        n = len(self.n_steps)
        text = (f"{self.label}: {self.runs_done(done):,} of {n:,} runs done; chunk "
                f"{self.chunks}, {100 * done / max(total, 1):5.1f} % of {total:,} ticks")
        if rate == rate:
            eta = (self.total_work - work) / rate if rate > 0 else float("nan")
            text += f"; {_eta(eta)}"
        self._write(text)
