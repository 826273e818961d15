"""Running a comparison: every controller at every uncertainty level, measured; nothing written."""

from __future__ import annotations

from .measure import comparison_metrics
from .scenarios import DEFAULT_UNCERTAINTIES, plan_comparison


def run_scenarios(scenarios: dict, kinds, levels) -> tuple[list[dict], dict]:
    """Simulate ``scenarios[(kind, u)]`` for every level ``u`` (outermost) and kind.

    Returns ``rows`` and ``traces`` as :func:`run_comparison` does.
    """
    from ..simulate import simulate

    rows, traces = [], {}
    for u in levels:
        for k in kinds:
            trace = simulate(scenarios[(k, u)])
            traces[(k, u)] = trace
            rows.append({"controller": k, "uncertainty": u, **comparison_metrics(trace)})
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
