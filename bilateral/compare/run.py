"""Running a comparison: every controller at every uncertainty level, measured; nothing written."""

from __future__ import annotations

from .measure import comparison_metrics
from .scenarios import DEFAULT_UNCERTAINTIES, plan_comparison


def iter_runs(scenarios: dict, kinds, levels, progress=None):
    """Simulate ``scenarios[(kind, u)]`` for every level ``u`` (outermost) and kind, one after
    the other, yielding ``(kind, u, trace, row)`` as each finishes (``row`` as in
    :func:`run_comparison`).

    ``progress``, if given, is called ``progress(index, count, name)`` before each run (index
    from 1) and returns the ``progress(ticks_done, ticks_total)`` callable of that run's
    :func:`bilateral.simulate` (or ``None``). Ctrl-C raises
    :class:`~bilateral.errors.SimulationInterrupted` out of the run it stopped, its ``trace``
    the rows computed.
    """
    from ..simulate import simulate

    count = len(levels) * len(kinds)
    index = 0
    for u in levels:
        for k in kinds:
            index += 1
            each = progress(index, count, f"{k}, u = {u:g}") if progress is not None else None
            trace = simulate(scenarios[(k, u)], progress=each)
            yield k, u, trace, {"controller": k, "uncertainty": u, **comparison_metrics(trace)}


def run_scenarios(scenarios: dict, kinds, levels, progress=None) -> tuple[list[dict], dict]:
    """Simulate ``scenarios[(kind, u)]`` for every level ``u`` (outermost) and kind.

    Returns ``rows`` and ``traces`` as :func:`run_comparison` does; ``progress`` as for
    :func:`iter_runs`.
    """
    rows, traces = [], {}
    for k, u, trace, row in iter_runs(scenarios, kinds, levels, progress):
        traces[(k, u)] = trace
        rows.append(row)
    return rows, traces


def run_comparison(source, controllers=None, uncertainties=DEFAULT_UNCERTAINTIES,
                   overrides=None) -> tuple[list[dict], dict]:
    """Simulate every controller at every uncertainty level; nothing is written.

    Parameters are those of :func:`bilateral.compare.compare`, and so are the warning and the
    errors.

    Returns
    -------
    rows : list of dict
        One per (uncertainty, controller), levels outermost: ``controller``, ``uncertainty``
        and the :data:`bilateral.compare.METRICS`.
    traces : dict
        ``(controller, uncertainty) -> Trace``.
    """
    plan = plan_comparison(source, controllers, uncertainties, overrides, stacklevel=3)
    return run_scenarios(plan.scenarios, plan.kinds, plan.levels)
