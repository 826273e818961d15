"""Section IV of the paper: stability conditions, ultimate bound, storage function, gain design.

>>> from bilateral import load_scenario
>>> from bilateral.stability import analyse_scenario
>>> analyse_scenario(load_scenario("paper-fig4")).holds
True

:func:`check_report` is what ``bilateral check`` prints: the conditions, optionally the checks
along a simulated trace, what the analysis does not cover, and one verdict.
"""

from .conditions import (
    Analysis,
    Bounds,
    Condition,
    StabilityGains,
    analyse_scenario,
    check_scenario,
    evaluate,
)
from .sliding import SignalBounds, SlidingReport, signal_envelope, sliding_along_trace, \
    sliding_condition
from .storage import BoundCheck, StorageTrace, decrease_check, measure_bound, storage_along, \
    storage_columns
from .verdict import CheckReport, check_report

__all__ = [
    "Analysis",
    "BoundCheck",
    "Bounds",
    "CheckReport",
    "Condition",
    "SignalBounds",
    "SlidingReport",
    "StabilityGains",
    "StorageTrace",
    "analyse_scenario",
    "check_report",
    "check_scenario",
    "decrease_check",
    "evaluate",
    "measure_bound",
    "signal_envelope",
    "sliding_along_trace",
    "sliding_condition",
    "storage_along",
    "storage_columns",
]
