"""Which axes of a scenario's task are positions [m] and which orientations [rad].

The paper's planar arm logs ``x, y`` [m] and ``phi`` [rad]. A chain arm's task
(``docs/chain-loop.md``) is ``"position"`` (three positions), ``"planar"`` (``x, y`` and the
angle ``psi``), ``"pose"`` (three positions, then three orientation coordinates) or ``"x"``
(the tool's ``p_x`` alone, the 1-DOF axis). Every measure that speaks of "the position error"
or "the force error" (metrics, comparisons, tuning costs, overlays) takes its axes from
:func:`task_axes`, so it means the same on every arm.
"""

from __future__ import annotations

from .robots.registry import is_closed_form

_AXES = {"position": ((0, 1, 2), ()), "planar": ((0, 1), (2,)),
         "pose": ((0, 1, 2), (3, 4, 5)), "x": ((0,), ())}


def task_axes(scenario) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """``(positions, orientations)``: the indices of the task axes of ``scenario`` (the
    master's task) that are positions [m] and orientations [rad]. The paper's planar arm (and
    a scenario of ``None``, a trace without one) is ``((0, 1), (2,))``."""
    if scenario is None or is_closed_form(scenario):
        return _AXES["planar"]
    return _AXES[scenario.master.arms().nominal.task]


def position_axes(scenario) -> list[int]:
    """The position axes of :func:`task_axes` as a list (for fancy indexing of trace columns)."""
    return list(task_axes(scenario)[0])


__all__ = ["position_axes", "task_axes"]
