"""Which controller kinds there are, and which scenario tables each one reads.

The only module of :mod:`bilateral.compare` that asks :mod:`bilateral.scenario` about
controllers: when the kinds come from somewhere else (a registry), this file is the one to edit.
"""

from __future__ import annotations

from ..scenario import CONTROLLER_KINDS, ControllersSpec

SLAVE_TARGET_KINDS = ("proposed", "model-based")
"""Kinds whose slave realises the paper's target impedance, eq. (6), with ``M_d, B_d, K_d`` of
``[controllers.slave]``; :func:`bilateral.compare.comparison_metrics` measures their distance
from it."""


def controller_kinds() -> tuple[str, ...]:
    """Every ``[controllers] kind``, in the order a comparison lists them."""
    return tuple(CONTROLLER_KINDS)


def controller_tables() -> tuple[str, ...]:
    """The tables of ``[controllers]`` that hold a controller's parameters (all but ``kind``)."""
    return tuple(k for k in ControllersSpec.model_fields if k != "kind")


def tables_read_by(kind: str) -> dict:
    """The tables ``kind`` reads, each mapped to the tuple of keys it reads (``None``: all).

    Raises
    ------
    ScenarioError
        An unknown kind; the message lists the valid ones.
    """
    return ControllersSpec.reads(kind)


def table_owner(table: str) -> str:
    """The first kind (in :func:`controller_kinds` order) that reads every key of ``table``."""
    return next(k for k in controller_kinds() if tables_read_by(k).get(table, 0) is None)
