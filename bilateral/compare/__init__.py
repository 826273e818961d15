"""Controllers side by side: every listed pair on one scenario, at several mass uncertainties.

:func:`compare` runs each controller kind (``[controllers] kind``, see
:func:`controller_kinds`) on the same arms, operator, environment and channel, at each
uncertainty level ``u`` (both true plants ``nominal masses * (1 + u)``), and writes

- ``comparison.csv``: ``controller, uncertainty``, then the metrics of :data:`METRICS`;
- ``comparison.md``: the same as a markdown table, with the verdicts in words;
- ``tracking_error_u<u>.png`` and ``force_error_u<u>.png``: overlays of ``||e_s||`` and
  ``||f_h - f_e||`` over time, one figure per uncertainty level (the paper's Fig. 5
  arrangement);
- ``scenarios/<controller>_u<u>.toml``: the resolved scenario of every run;
- ``comparison.json``: everything above plus provenance and the scenario's own mass errors
  that the levels replaced (``replaced_mass_error``), written last (a folder whose
  ``comparison.json`` exists holds a complete comparison).

Levels lie in :data:`UNCERTAINTY_RANGE`; a level that replaces a ``mass_error`` the scenario
sets is a :class:`bilateral.errors.BilateralWarning`. Before writing, :func:`compare` removes
the files of an earlier comparison in the same folder.

:func:`fig5_comparison` is the paper's Fig. 5: ``paper-fig5`` with the proposed pair against
the model-based stand-in for its references [11]/[12], at the scenario's own uncertainty.

One idea per module:

- :mod:`.kinds`: the controller kinds and the tables each reads (the one place that asks the
  scenario schema);
- :mod:`.scenarios`: the inputs (controllers, levels) and the scenario of every run;
- :mod:`.measure`: the metrics of one run;
- :mod:`.run`: running the scenarios;
- :mod:`.tables`, :mod:`.figures`: the rows as CSV and markdown, the overlay figures;
- :mod:`.outputs`: writing the results folder (:func:`compare`);
- :mod:`.fig5`: the paper's Fig. 5 for ``bilateral reproduce``.
"""

from __future__ import annotations

from .fig5 import fig5_comparison
from .figures import plot_fig5, plot_overlay
from .kinds import controller_kinds, controller_tables, tables_read_by
from .measure import METRICS, comparison_metrics, slave_target_response, target_error_response
from .outputs import compare
from .run import iter_runs, run_comparison, run_scenarios
from .scenarios import (
    DEFAULT_UNCERTAINTIES,
    UNCERTAINTY_RANGE,
    ComparisonPlan,
    check_uncertainty,
    parse_controllers,
    parse_uncertainties,
    plan_comparison,
    replaced_mass_errors,
    with_controller,
)
from .tables import comparison_csv, comparison_markdown, verdicts

__all__ = [
    "DEFAULT_UNCERTAINTIES",
    "METRICS",
    "UNCERTAINTY_RANGE",
    "ComparisonPlan",
    "check_uncertainty",
    "compare",
    "comparison_csv",
    "comparison_markdown",
    "comparison_metrics",
    "controller_kinds",
    "controller_tables",
    "fig5_comparison",
    "iter_runs",
    "parse_controllers",
    "parse_uncertainties",
    "plan_comparison",
    "plot_fig5",
    "plot_overlay",
    "replaced_mass_errors",
    "run_comparison",
    "run_scenarios",
    "slave_target_response",
    "tables_read_by",
    "target_error_response",
    "verdicts",
    "with_controller",
]
