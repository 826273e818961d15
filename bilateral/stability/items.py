"""One printed check of ``bilateral check``, counted in the verdict or informational.

Every line of ``bilateral check`` that compares a number with a requirement is a
:class:`CheckItem`: the Section IV conditions (:func:`condition_items`) and, with a simulation,
the checks along the trace (:mod:`bilateral.stability.simulated`). An item either counts in the
verdict (``counted``) or says why it does not (``reason``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def plain(x):
    """``x`` as JSON-ready Python: arrays to lists, numpy scalars to floats, non-finite to None.

    Non-finite numbers become ``None`` (JSON ``null``), as in ``metrics.json``.
    """
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [plain(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    return x


@dataclass(frozen=True)
class CheckItem:
    """One check and whether it counts.

    Attributes
    ----------
    key : str
        Short name (``"B1"``, ``"sliding_trace"``, ...).
    section : str
        ``"conditions"`` (Section IV, a priori) or ``"simulation"`` (along a simulated trace).
    group : str
        The group of a condition (:data:`~bilateral.stability.conditions.GROUPS`), or
        ``"simulation"``.
    text : str
        What is checked, as a formula or in words.
    value, bound : float or None
        The two sides of ``value <relation> bound`` (None: no number, e.g. a run's status).
    relation : str
        ``">="``, ``"<="``, ``">"``, ``"="`` or ``""`` (no comparison).
    margin : float or None
        How far inside (negative: violated), in the units of ``value``.
    holds : bool or None
        The verdict; None when it could not be evaluated (``reason`` says why).
    counted : bool
        Whether the verdict counts: a counted item that fails fails the check.
    reason : str
        Why an item does not count (empty for a counted one).
    note : str
        How the check was read or computed.
    """

    key: str
    section: str
    group: str
    text: str
    value: float | None
    relation: str
    bound: float | None
    margin: float | None
    holds: bool | None
    counted: bool
    reason: str = ""
    note: str = ""

    @property
    def fails(self) -> bool:
        """A counted item whose verdict is ``False``."""
        return self.counted and self.holds is False

    def to_dict(self) -> dict:
        """The item as JSON-ready Python (``docs/stability.md``, "``--json``")."""
        return plain({"key": self.key, "section": self.section, "group": self.group,
                      "text": self.text, "value": self.value, "relation": self.relation,
                      "bound": self.bound, "margin": self.margin, "holds": self.holds,
                      "counted": self.counted, "reason": self.reason, "note": self.note})


def not_applicable_reason(group: str, case: str) -> str:
    """Why a condition of the other case of Section IV does not count."""
    if group == "passive":
        return (f"Section IV.A is the passive operator's case (alpha_0 = 0); this analysis is "
                f"the {case} case")
    return (f"Section IV.B is the non-passive operator's case (alpha_0 != 0); this analysis is "
            f"the {case} case")


def condition_items(analysis) -> tuple:
    """Every condition of an :class:`~bilateral.stability.conditions.Analysis` as an item.

    A condition counts when it applies (:attr:`~.conditions.Condition.applies`); the other
    case's rows are informational.
    """
    out = []
    for c in analysis.conditions:
        out.append(CheckItem(
            key=c.key, section="conditions", group=c.group, text=c.text, value=c.lhs,
            relation="=" if c.key == "commute" else c.relation, bound=c.rhs, margin=c.margin,
            holds=c.holds, counted=c.applies,
            reason="" if c.applies else not_applicable_reason(c.group, analysis.case),
            note=c.note))
    return tuple(out)
