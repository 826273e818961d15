"""Build a scenario's controller pair from the registry."""

from __future__ import annotations

from .registry import BuiltControllers, check_built, controller_pair


def build_controllers(scenario, master, slave, interaction) -> BuiltControllers:
    """Packed parameters and initial states of the pair named by ``scenario.controllers.kind``
    (``master``, ``slave``: :class:`~bilateral.plants.Arms`)."""
    pair = controller_pair(scenario.controllers.kind)
    return check_built(pair, pair.build(scenario, master, slave, interaction))
