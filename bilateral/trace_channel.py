"""The trace's width and column names for a scenario's channel.

A channel that logs columns of its own (``columns`` of its registry record, written by its
``end_tick`` kernel, :mod:`bilateral.channels.registry`) gets them after the trace's own
columns (:mod:`bilateral.trace_layout`); every other channel's trace has exactly the trace's
own columns, so its rows keep their layout and their bits.
"""

from __future__ import annotations

from .channels import CHANNELS
from .trace_layout import N_COLUMNS, column_names


def log_width(scenario) -> int:
    """Columns of the scenario's logged trace: ``N_COLUMNS`` plus its channel's."""
    return N_COLUMNS + CHANNELS.get(scenario.channel.kind).n_columns


def trace_columns(scenario) -> list[str]:
    """Names of the scenario's trace columns: the trace's own, then its channel's."""
    return column_names() + CHANNELS.get(scenario.channel.kind).column_names()
