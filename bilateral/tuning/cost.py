"""The cost a tuning minimises, and the limits that make a run infeasible.

The default cost of a run (``docs/tuning.md``)::

    J = RMS ||e_s||_xy + w_phi RMS e_phi + w_f RMS ||f_h - f_e||_xy        [m]

with ``e_s = x_s - x_m``: the tracking error of the position, of the orientation (weighted by
``w_phi = 0.3 m/rad``, the length of the last link: an orientation error ``phi`` moves the tool
tip by about ``l_3 phi``), and the force error, the transparency of the force (weighted by
``w_f = 0.01 m/N``: a newton of force error counts as a centimetre of tracking error).

A run is *infeasible*, never best, when it diverged (or did not finish), when a metric is not
finite, or when it breaks a limit:

- ``max_effort`` (default 20 N): the RMS of ``||f_m||`` and of ``||f_s||`` [N, N m summed], each;
  about 3.5 times the effort of the paper's own controller on ``paper-fig5`` (5.8 N, most of it
  the sliding mode's switching);
- ``max_chattering`` (default 50,000 N/s): the total variation of ``f_s`` per second, summed
  over the axes; about three times the paper's sign-switching slave on ``paper-fig5``
  (16,900 N/s), so that the paper's controller as published is admissible and a setting that
  chatters much harder is not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from ..errors import ParameterError
from ..task_axes import task_axes

__all__ = ["COST_FIELDS", "Cost", "RunScore", "parse_cost", "run_measures", "score_run"]


@dataclass(frozen=True)
class Cost:
    """Weights and limits of a tuning's cost (module doc).

    Parameters
    ----------
    w_orientation : float
        Weight of RMS ``e_phi`` [m/rad], >= 0.
    w_force : float
        Weight of RMS ``||f_h - f_e||`` [m/N], >= 0.
    max_effort : float
        Limit on the RMS of ``||f_m||`` and of ``||f_s||`` [N], > 0.
    max_chattering : float
        Limit on the total variation of ``f_s`` per second [N/s], > 0.

    Raises
    ------
    ParameterError
        A weight that is negative or not finite, a limit that is not a number > 0.
    """

    w_orientation: float = 0.3
    w_force: float = 0.01
    max_effort: float = 20.0
    max_chattering: float = 50_000.0

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            flag = f"--cost {f.name}={v!r}"
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise ParameterError(f"{flag}: expected a number")
            v = float(v)
            if f.name.startswith("w_"):
                if not math.isfinite(v) or v < 0:
                    raise ParameterError(f"{flag}: a cost weight must be a finite number >= 0")
            elif not v > 0 or math.isnan(v):
                raise ParameterError(f"{flag}: a limit must be a number > 0 (inf: no limit)")
            object.__setattr__(self, f.name, v)

    def text(self) -> str:
        """The cost in one line, for tables and reports."""
        return (f"J = RMS ‖e_s‖xy + {self.w_orientation:g} m/rad · RMS e_φ + "
                f"{self.w_force:g} m/N · RMS ‖f_h − f_e‖xy; infeasible if diverged, RMS ‖f_m‖ "
                f"or RMS ‖f_s‖ > {self.max_effort:g} N, or chattering of f_s > "
                f"{self.max_chattering:g} N/s")


COST_FIELDS = tuple(f.name for f in fields(Cost))
"""The names ``bilateral tune --cost NAME=VALUE`` accepts."""


def parse_cost(items) -> Cost:
    """``["w_force=0.02", "max_effort=10"]`` (``--cost``) as a :class:`Cost`.

    Raises
    ------
    ParameterError
        An unknown name (the message lists them), a value that is not a number, or a value
        :class:`Cost` refuses.
    """
    values = {}
    for item in items or ():
        name, sep, text = str(item).partition("=")
        name = name.strip()
        if not sep:
            raise ParameterError(f"--cost {item}: expected NAME=VALUE, e.g. w_force=0.02")
        if name not in COST_FIELDS:
            raise ParameterError(f"--cost {name}: unknown; expected one of "
                                 f"{', '.join(COST_FIELDS)}")
        try:
            values[name] = float(text)
        except ValueError:
            raise ParameterError(f"--cost {name}={text}: expected a number") from None
    return Cost(**values)


def run_measures(trace) -> dict:
    """What the cost reads from one run: ``status``, ``t_fail`` [s] (``None`` if it finished),
    ``duration`` [s] (the scenario's),
    ``rms_position_error`` [m], ``rms_orientation_error`` [rad] (0 for a task without
    orientation axes), ``rms_force_error`` [N],
    ``rms_master_effort``, ``rms_slave_effort`` [N], ``chattering_index`` [N/s]; ``None``
    where undefined (definitions as in :data:`bilateral.compare.METRICS`)."""
    n = trace.n_rows
    out = {"status": trace.status,
           "t_fail": None if not np.isfinite(trace.t_fail) else float(trace.t_fail),
           "duration": (float(trace.scenario.simulation.duration)
                        if trace.scenario is not None else None)}
    if n < 2:
        for k in ("rms_position_error", "rms_orientation_error", "rms_force_error",
                  "rms_master_effort", "rms_slave_effort", "chattering_index"):
            out[k] = None
        return out
    pos, rot = (list(a) for a in task_axes(trace.scenario))  # x, y and phi on the paper's arm
    e = trace["xs"] - trace["xm"]
    ef = trace["fh"][:, pos] - trace["fe"][:, pos]
    fs = trace["fs"]
    span = float(trace.t[-1] - trace.t[0])
    vals = {
        "rms_position_error": math.sqrt(float(np.mean(np.sum(e[:, pos] ** 2, axis=1)))),
        # a task without orientation axes (position, x) has no orientation to err in
        "rms_orientation_error": (math.sqrt(float(np.mean(np.sum(e[:, rot] ** 2, axis=1))))
                                  if rot else 0.0),
        "rms_force_error": math.sqrt(float(np.mean(np.sum(ef ** 2, axis=1)))),
        "rms_master_effort": math.sqrt(float(np.mean(np.sum(trace["fm"] ** 2, axis=1)))),
        "rms_slave_effort": math.sqrt(float(np.mean(np.sum(fs ** 2, axis=1)))),
        "chattering_index": float(np.abs(np.diff(fs, axis=0)).sum() / span) if span > 0
        else None,
    }
    for k, v in vals.items():
        out[k] = v if v is not None and math.isfinite(v) else None
    return out


@dataclass(frozen=True)
class RunScore:
    """The cost of one run and whether it may be chosen."""

    cost: float
    """``J`` [m]; ``inf`` when infeasible."""
    feasible: bool
    reason: str
    """Why it is infeasible, in words (``""`` when feasible)."""
    violation: float = 0.0
    """How far from feasible [-]: 0 when feasible; in (0, 1] for a broken limit
    (``min(1, ln(value / limit))``); ``2 - t_fail / duration`` in [1, 2] for a run that did not
    finish (so one that lasted longer is nearer); 2 for a metric that is not finite. The search
    uses it to steer towards stability when no point is feasible yet."""


def _excess(value: float, limit: float) -> float:
    return min(1.0, max(math.log(value / limit), 1e-12))


def score_run(measures: dict, cost: Cost) -> RunScore:
    """The :class:`RunScore` of one run's :func:`run_measures` under ``cost``."""
    if measures["status"] != "ok":
        at = measures.get("t_fail")
        span = measures.get("duration")
        lasted = at / span if at is not None and span else 0.0
        return RunScore(math.inf, False, f"{measures['status']}"
                        + (f" at {at:.3g} s" if at is not None else ""),
                        2.0 - min(max(lasted, 0.0), 1.0))
    names = ("rms_position_error", "rms_orientation_error", "rms_force_error",
             "rms_master_effort", "rms_slave_effort", "chattering_index")
    missing = [k for k in names if measures.get(k) is None]
    if missing:
        return RunScore(math.inf, False, f"{missing[0]} not finite", 2.0)
    for k, label in (("rms_master_effort", "RMS ‖f_m‖"), ("rms_slave_effort", "RMS ‖f_s‖")):
        if measures[k] > cost.max_effort:
            return RunScore(math.inf, False, f"{label} {measures[k]:.3g} N > max_effort "
                                             f"{cost.max_effort:g} N",
                            _excess(measures[k], cost.max_effort))
    if measures["chattering_index"] > cost.max_chattering:
        return RunScore(math.inf, False, f"chattering {measures['chattering_index']:.3g} N/s > "
                                         f"max_chattering {cost.max_chattering:g} N/s",
                        _excess(measures["chattering_index"], cost.max_chattering))
    j = (measures["rms_position_error"] + cost.w_orientation * measures["rms_orientation_error"]
         + cost.w_force * measures["rms_force_error"])
    return RunScore(j, True, "")
