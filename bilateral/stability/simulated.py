"""Section IV's claims against a simulated trace, and which of them count in the verdict.

Section IV claims that, under its conditions, the loop with the slave on its sliding surface is
ultimately bounded. A simulation can contradict that in three ways, and these three checks
count in ``bilateral check --simulate``'s verdict:

``sim_status``
    The run reaches the end of ``simulation.duration``: no singular configuration, joint speed
    limit or non-finite state. A bounded loop does not diverge.
``ultimate_trace``
    ``max ||x_bar||`` over the whole run is within ``max(ultimate, sqrt(l_max(P_V) /
    l_min(P_V)) ||x_bar(0)||)``: the bound the derivation proves at every ``t`` (Khalil,
    Thm. 4.18: ``V_x`` grows only inside the decrease radius, so the ideal loop never leaves
    the level set of ``V_x`` through the larger of the two). No transient window is needed;
    a trajectory that starts at rest at home (every built-in scenario) is held to the
    ultimate bound itself.
``sliding_trace``
    The sliding condition evaluated exactly along the trace
    (:func:`~bilateral.stability.sliding.sliding_along_trace`): where it fails, ``K_g`` does not
    dominate the slave's model error, ``S`` can leave its surface, and the hypothesis of the
    whole analysis (``S = 0``, eq. 6) is not met.

The other comparisons are printed for what they tell, and do not count (each item's
``reason`` says why): the printed bound ``2 alpha_0 / (K_min delta)`` (not implied by the
derivation), the decrease radius and the radius (radii beyond which ``V_x`` decreases, not
bounds on the trajectory), ``dV/dt < 0`` outside the decrease radius (a finite difference along
the real loop, where the ideal loop's claim is not proven; what it rests on is counted), and the
measured signal peaks against the a priori sliding row's assumptions (``sliding_trace``
evaluates ``d(t)`` without them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .items import CheckItem, plain
from .sliding import sliding_along_trace
from .storage import measure_bound

COUNTED = ("sim_status", "ultimate_trace", "sliding_trace")
"""The simulated checks that count in the verdict."""

SLIDING_EVERY = 10
"""``sliding_along_trace`` evaluates every 10th row (each costs a few task-space evaluations;
the sliding margin moves by less than 1 % of itself between rows on the built-in scenarios)."""


@dataclass(frozen=True, eq=False)
class SimulatedChecks:
    """A simulation of the scenario against its analysis.

    Attributes
    ----------
    duration : float
        ``simulation.duration`` [s].
    status, cause : str
        How the run ended (``"ok"`` or ``"diverged"``) and why it stopped early.
    t_fail : float
        Time of the failure [s] (NaN when none).
    n_rows : int
        Logged rows.
    bound : BoundCheck or None
        ``||x_bar||`` against the bounds (:func:`~bilateral.stability.storage.measure_bound`);
        None for an empty trace.
    sliding : TraceSliding or None
        The sliding condition along the trace; None for an empty trace.
    signal_ratios : dict or None
        ``name -> max_i peak_i / bound_i`` for the a priori sliding row's assumed signal
        bounds (> 1: the assumption is violated); None without a sliding row.
    estimate_drift : float
        Largest ``|theta_hat(t) - theta_hat(0)| / |theta_hat(0)|`` over the parameters and the
        trace [1]: how far the master's adaptation moved its estimate.
    estimate_index : int
        The parameter where it is largest.
    items : tuple of CheckItem
        The checks, counted and informational.
    """

    duration: float
    status: str
    cause: str
    t_fail: float
    n_rows: int
    bound: object
    sliding: object
    signal_ratios: dict | None
    estimate_drift: float
    estimate_index: int
    items: tuple

    def to_dict(self) -> dict:
        """JSON-ready Python (``docs/stability.md``, "``bilateral check --json``")."""
        b = self.bound
        return plain({
            "duration": self.duration, "status": self.status, "cause": self.cause,
            "t_fail": self.t_fail, "n_rows": self.n_rows,
            "t_after": None if b is None else b.t_after,
            "max_xbar": None if b is None else b.max_xbar,
            "max_xbar_all": None if b is None else b.max_xbar_all,
            "ideal_peak": None if b is None else b.ideal_peak,
            "ratios": None if b is None else b.ratios,
            "decrease": None if b is None else {
                "radius": b.decrease.radius, "n_outside": b.decrease.n_outside,
                "n_decreasing": b.decrease.n_decreasing, "worst_vdot": b.decrease.worst_vdot},
            "sliding": None if self.sliding is None else self.sliding.to_dict(),
            "signal_ratios": self.signal_ratios,
            "estimate_drift": {"max_relative": self.estimate_drift,
                               "parameter": self.estimate_index},
            "checks": [i.to_dict() for i in self.items],
        })


def _item(key, text, value, relation, bound, margin, holds, reason="", note=""):
    counted = key in COUNTED and holds is not None
    if key in COUNTED and holds is None:
        reason = reason or "not evaluated"
    return CheckItem(key, "simulation", "simulation", text, value, relation, bound, margin,
                     holds, counted, "" if counted else reason, note)


def _le(value, bound):
    """``value <= bound`` as (margin, holds); holds is None when ``value`` is NaN."""
    if value is None or math.isnan(value):
        return None, None
    return bound - value, bool(value <= bound)


def _xbar0_norm(trace) -> float:
    if trace.n_rows == 0:
        return float("nan")
    return float(np.linalg.norm(np.concatenate([trace[k][0] for k in ("xm", "xs", "vm", "vs")])))


def _level_bound(b, x0: float) -> float:
    """``max(ultimate, sqrt(p_max / p_min) ||x_bar(0)||)``: a bound on ``||x_bar(t)||`` at
    every ``t`` of the ideal loop (``V_x`` can grow only inside the decrease radius, so
    ``V_x(t) <= max(V_x(0), p_max radius^2)``); ``inf`` when ``P_V`` is not positive definite.
    """
    if not (b.p_min > 0 and math.isfinite(b.ultimate)):
        return math.inf
    return max(b.ultimate, math.sqrt(b.p_max / b.p_min) * (0.0 if math.isnan(x0) else x0))


def _estimate_drift(trace) -> tuple[float, int]:
    if trace.n_rows == 0:
        return 0.0, 0
    th = trace["theta"]
    th0 = np.abs(th[0])
    drift = np.abs(th - th[0]).max(axis=0) / np.where(th0 > 0, th0, 1.0)
    drift = np.where(np.isfinite(drift), drift, 0.0)
    i = int(np.argmax(drift))
    return float(drift[i]), i


def simulated_checks(trace, analysis, scenario) -> SimulatedChecks:
    """Compare a trace of ``scenario`` with its ``analysis``.

    Parameters
    ----------
    trace : Trace
        A simulation of ``scenario`` (diverged or not).
    analysis : Analysis
        :func:`~bilateral.stability.conditions.check_scenario` of the same scenario.
    scenario : Scenario

    Returns
    -------
    SimulatedChecks

    Raises
    ------
    ParameterError
        The channel delay is not a whole number of logged rows
        (:func:`~bilateral.stability.sliding.sliding_along_trace`).
    """
    dur = scenario.simulation.duration
    covered = dur if trace.status == "ok" else float(trace.t_fail)
    items = [_item("sim_status", "the run reaches simulation.duration [s]", covered, ">=", dur,
                   covered - dur, trace.status == "ok",
                   note=f"stopped: {trace.cause}" if trace.status != "ok" else "")]
    m = measure_bound(trace, analysis, scenario) if trace.n_rows else None
    ts = sliding_along_trace(trace, scenario, SLIDING_EVERY) if trace.n_rows else None
    b = analysis.bounds
    peak = float("nan") if m is None else m.max_xbar
    whole = float("nan") if m is None else m.max_xbar_all
    x0 = _xbar0_norm(trace)
    level = _level_bound(b, x0)
    margin, holds = _le(whole, level)
    items.append(_item(
        "ultimate_trace", "max ||x_bar|| <= max(ultimate, sqrt(l_max/l_min(P_V)) ||x_bar(0)||)",
        whole, "<=", level, margin, holds, reason="not evaluated: the trace is empty",
        note=f"over the whole run; ||x_bar(0)|| = {x0:.4g}; outside the decrease radius V_x "
             "decreases, so the ideal loop never leaves the level set of V_x through the larger "
             "of the two"))
    if ts is not None:
        row, axis = ts.worst
        items.append(_item(
            "sliding_trace", "A_ii k_i - sum_(j!=i) |A_ij| k_j > |d_i(t)| along the trace",
            ts.capability[row, axis], ">", abs(ts.d[row, axis]), ts.margin, ts.holds,
            note=f"worst at t = {ts.t[row]:.4g} s on axis {axis}; every {SLIDING_EVERY}th row; "
                 "d(t) from the true plants and the signals the slave received"))
    else:
        items.append(_item("sliding_trace", "A_ii k_i - sum_(j!=i) |A_ij| k_j > |d_i(t)| along "
                           "the trace", None, ">", None, None, None,
                           reason="not evaluated: the trace is empty"))
    for key, text, bound, reason in (
            ("paper_trace", "max ||x_bar|| after the transient <= paper's bound", b.paper,
             "the printed bound; the derivation does not imply it"),
            ("decrease_radius_trace", "max ||x_bar|| after the transient <= decrease radius",
             b.decrease_radius, "V_x decreases beyond this radius; it is not a bound on the "
             "trajectory"),
            ("radius_trace", "max ||x_bar|| after the transient <= radius", b.radius,
             "decrease radius / delta; not a bound on the trajectory")):
        margin, holds = _le(peak, bound)
        items.append(_item(key, text, peak, "<=", bound, margin, holds, reason=reason))
    vdot_reason = ("dV/dt is a finite difference along the real loop (model error, chattering, "
                   "adaptation), where the ideal loop's claim is not proven; what it rests on "
                   "counts: sliding_trace, ultimate_trace")
    if m is not None and m.decrease.n_outside:
        d = m.decrease
        items.append(_item(
            "vdot_trace", "dV/dt < 0 on every row with ||x_bar|| > decrease radius",
            d.fraction, ">=", 1.0, d.fraction - 1.0, d.n_decreasing == d.n_outside,
            reason=vdot_reason, note=f"{d.n_decreasing} of {d.n_outside} rows, largest dV/dt "
                                     f"there {d.worst_vdot:.4g}"))
    else:
        items.append(_item("vdot_trace", "dV/dt < 0 on every row with ||x_bar|| > decrease "
                           "radius", None, ">=", 1.0, None, None, reason=vdot_reason,
                           note="not exercised (the trajectory stays inside the decrease "
                                "radius)"))
    ratios = None
    if ts is not None and analysis.sliding is not None:
        sb = analysis.sliding.signal_bounds
        with np.errstate(divide="ignore", invalid="ignore"):
            ratios = {k: float(np.nan_to_num(ts.peaks[k] / getattr(sb, k), nan=0.0,
                                              posinf=math.inf).max()) for k in ts.peaks}
        worst = max(ratios, key=ratios.get)
        items.append(_item(
            "signals_trace", "measured peak / the sliding row's assumed bound <= 1",
            ratios[worst], "<=", 1.0, 1.0 - ratios[worst], ratios[worst] <= 1.0,
            reason="assumptions of the a priori sliding row; sliding_trace evaluates d(t) "
                   "without them",
            note=f"largest ratio: {worst}"))
    drift, index = _estimate_drift(trace)
    return SimulatedChecks(dur, trace.status, trace.cause, float(trace.t_fail), trace.n_rows,
                           m, ts, ratios, drift, index, tuple(items))
