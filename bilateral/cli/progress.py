"""Progress on a terminal: one line on stderr, rewritten in place, for work that takes more
than a couple of seconds; a line saying so when the loop is being compiled. Silent when stderr
is not a terminal or with ``--quiet``."""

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

_NOTICE_GIVEN = [False]


def enabled(stream=None) -> bool:
    """True when progress should be shown on ``stream`` (stderr by default)."""
    stream = stream or sys.stderr
    return not QUIET and hasattr(stream, "isatty") and stream.isatty()


class Progress:
    """A callable ``progress(done, total)`` for :func:`bilateral.simulate` and
    :func:`bilateral.simulate_batch`; use as a context manager (it clears its line)."""

    def __init__(self, label: str, unit: str = "ticks", stream=None):
        self.label, self.unit = label, unit
        self.stream = stream or sys.stderr
        self.on = enabled(self.stream)
        self.t0 = time.perf_counter()
        self.shown = False
        self.last = 0.0
        self.first = True
        self.timer = None
        if self.on and not _NOTICE_GIVEN[0]:
            self.timer = threading.Timer(COMPILE_NOTICE_S, self._compiling)
            self.timer.daemon = True
            self.timer.start()

    def _compiling(self):
        if self.first:
            _NOTICE_GIVEN[0] = True
            self.stream.write(f"{self.label}: compiling the loop for these parts (once; later "
                              "runs load it from the cache) ...\n")
            self.stream.flush()

    def __call__(self, done: int, total: int) -> None:
        now = time.perf_counter()
        if self.first:
            self.first = False
            if self.timer is not None:
                self.timer.cancel()
            self.t0 = now if done < total else self.t0  # rate after compilation
            self.start_done = done
            return
        if not self.on or now - self.t0 < SHOW_AFTER_S or now - self.last < 0.25:
            return
        self.last = now
        rate = (done - self.start_done) / max(now - self.t0, 1e-9)
        eta = (total - done) / rate if rate > 0 else float("nan")
        self.stream.write(f"\r{self.label}: {100 * done / total:5.1f} % of {total:,} "
                          f"{self.unit}, {rate:,.0f} {self.unit}/s, {eta:5.0f} s left ")
        self.stream.flush()
        self.shown = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.timer is not None:
            self.timer.cancel()
        if self.shown:
            self.stream.write("\r" + " " * 78 + "\r")
            self.stream.flush()
        return False
