"""An environment in one file: a stiff wall at ``p_x = position`` that pushes, never pulls.

The slave is in contact while its task coordinate ``x_0`` (``p_x`` from home) is beyond the
wall; then the environment resists with a Kelvin-Voigt (spring-damper) force along ``x``:

    f_e = (max(0, k (x_0 - position) + b xd_0), 0, 0)   if x_0 > position,   else 0

(``f_e`` is what the slave applies to the wall; the clamp at 0 keeps the wall from pulling
while it springs back.) Load it with ``bilateral --plugin docs/examples/wall_environment.py run
... --set environment.kind=wall --set environment.position=0.05``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit
from pydantic import field_validator

from bilateral.interaction import Environment, EnvironmentSpec, register_environment
from bilateral.specs import positive_finite

POSITION, STIFFNESS, DAMPING = 0, 1, 2      # params


class WallSpec(EnvironmentSpec):
    """``[environment]`` with ``kind = "wall"``: ``position`` [m] from home along x,
    ``stiffness`` [N/m] > 0, ``damping`` [N s/m] > 0."""

    kind: Literal["wall"] = "wall"
    position: float = 0.05
    stiffness: float = 2000.0
    damping: float = 20.0

    _positive = field_validator("stiffness", "damping")(
        classmethod(lambda cls, v: positive_finite(v)))


@njit(cache=True)
def force(t, x, xd, p):
    depth = x[0] - p[POSITION]
    if depth <= 0.0:
        return 0.0, 0.0, 0.0
    return max(0.0, p[STIFFNESS] * depth + p[DAMPING] * xd[0]), 0.0, 0.0


def build(scenario) -> np.ndarray:
    e = scenario.environment
    return np.array([e.position, e.stiffness, e.damping])


register_environment(Environment(
    name="wall", summary="a unilateral spring-damper wall across the x axis",
    spec=WallSpec, build=build, force=force, docs="docs/extending.md", module=__name__))
