"""An operator in one file: a hand that holds the master on a spring to a moving target.

    target_i(t) = amplitude_i sin(frequency t)
    f_h = K (target(t) - x_m) - B xd_m

with ``K = stiffness`` [N/m], ``B = damping`` [N s/m] on every task axis: a passive operator
that leads the master along a sinusoid. ``drive`` is the target (the part that depends on time
alone, evaluated once per stage time), ``force`` the spring-damper. Load it with
``bilateral --plugin docs/examples/spring_operator.py run ... --set operator.kind=spring``.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numba import njit
from pydantic import field_validator

from bilateral.interaction import Operator, OperatorSpec, register_operator
from bilateral.specs import VectorOrScalar, positive_finite, vec3_or_scalar

STIFFNESS, DAMPING, FREQUENCY, AMPLITUDE = 0, 1, 2, 3      # params (amplitude: 3 values)


class SpringOperatorSpec(OperatorSpec):
    """``[operator]`` with ``kind = "spring"``: ``stiffness`` [N/m] > 0, ``damping``
    [N s/m] > 0, target ``amplitude`` [m] (one or one per axis), ``frequency`` [rad/s] > 0."""

    kind: Literal["spring"] = "spring"
    stiffness: float = 50.0
    damping: float = 5.0
    amplitude: VectorOrScalar = [0.05, 0.05, 0.0]
    frequency: float = 1.0

    _positive = field_validator("stiffness", "damping", "frequency")(
        classmethod(lambda cls, v: positive_finite(v)))
    _vector = field_validator("amplitude")(classmethod(lambda cls, v: vec3_or_scalar(v)))


@njit(cache=True)
def drive(t, p):
    s = math.sin(p[FREQUENCY] * t)
    return p[AMPLITUDE] * s, p[AMPLITUDE + 1] * s, p[AMPLITUDE + 2] * s


@njit(cache=True)
def force(target, x, xd, p):
    k, b = p[STIFFNESS], p[DAMPING]
    return (k * (target[0] - x[0]) - b * xd[0], k * (target[1] - x[1]) - b * xd[1],
            k * (target[2] - x[2]) - b * xd[2])


def build(scenario) -> np.ndarray:
    o = scenario.operator
    amplitude = np.broadcast_to(np.asarray(o.amplitude, dtype=float), 3)
    return np.array([o.stiffness, o.damping, o.frequency, *amplitude])


register_operator(Operator(
    name="spring", summary="a spring-damper hand leading the master to a sinusoidal target",
    spec=SpringOperatorSpec, build=build, drive=drive, force=force, docs="docs/extending.md",
    module=__name__))
