"""Which controller kinds there are, and which scenario tables each one reads.

The only module of :mod:`bilateral.compare` that asks about controllers; the answers come from
the controller-pair registry (:mod:`bilateral.controllers.registry`), so a registered plug-in
pair is compared like a built-in one.
"""

from __future__ import annotations

from ..controllers.registry import CONTROLLER_PAIRS, CONTROLLER_TABLES
from ..scenario import ControllersSpec

SLAVE_TARGET_KINDS = ("proposed", "model-based")
"""Kinds whose slave realises the paper's target impedance, eq. (6), with ``M_d, B_d, K_d`` of
``[controllers.slave]``; :func:`bilateral.compare.comparison_metrics` measures their distance
from it."""


def controller_kinds() -> tuple[str, ...]:
    """Every ``[controllers] kind``, in the order a comparison lists them."""
    return CONTROLLER_PAIRS.names()


def controller_tables() -> tuple[str, ...]:
    """The tables of ``[controllers]`` that hold a controller's parameters (all but ``kind``)."""
    return CONTROLLER_TABLES.names()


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
