"""An operator with a mode: a hand that pushes the master with a sine or a square wave.

    f_h = F sin(frequency t) - B xd_m                   profile = "sine"
    f_h = F sign(sin(frequency t)) - B xd_m             profile = "square"

with ``F = amplitude`` [N] per task axis and ``B = damping`` [N s/m]. The profile is a mode
(docs/modes.md): ``drive`` reads the module-level int ``PROFILE``, the record lists
``PROFILE_MODE`` and ``modes_of`` returns its code, so each profile is its own compiled loop.
Load it with ``bilateral --plugin docs/examples/profile_operator.py run ... --set
operator.kind=profile --set operator.profile=square``.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numba import njit
from pydantic import field_validator

from bilateral.interaction import Operator, OperatorSpec, register_operator
from bilateral.modes import UNSET, Mode
from bilateral.specs import VectorOrScalar, positive_finite, vec3_or_scalar

DAMPING, FREQUENCY, AMPLITUDE = 0, 1, 2                     # params (amplitude: 3 values)
PROFILE_MODE = Mode("PROFILE", "operator.profile", ("sine", "square"), "the push's wave")
PROFILE = UNSET                                             # bound per scenario


class ProfileOperatorSpec(OperatorSpec):
    """``[operator]`` with ``kind = "profile"``: ``profile`` (``"sine"`` or ``"square"``),
    push ``amplitude`` [N] (one or one per axis), ``frequency`` [rad/s] > 0, ``damping``
    [N s/m] > 0."""

    kind: Literal["profile"] = "profile"
    profile: Literal["sine", "square"] = "sine"
    amplitude: VectorOrScalar = [2.0, 0.0, 0.0]
    frequency: float = 2.0
    damping: float = 5.0

    _positive = field_validator("damping", "frequency")(
        classmethod(lambda cls, v: positive_finite(v)))
    _vector = field_validator("amplitude")(classmethod(lambda cls, v: vec3_or_scalar(v)))


@njit(cache=True)
def drive(t, p):
    if PROFILE == UNSET:
        raise ValueError("drive is a template: bind its mode PROFILE")
    s = math.sin(p[FREQUENCY] * t)
    if PROFILE == 1:                                        # square
        s = 1.0 if s > 0.0 else -1.0 if s < 0.0 else 0.0
    return p[AMPLITUDE] * s, p[AMPLITUDE + 1] * s, p[AMPLITUDE + 2] * s


@njit(cache=True)
def force(push, x, xd, p):
    b = p[DAMPING]
    return push[0] - b * xd[0], push[1] - b * xd[1], push[2] - b * xd[2]


def build(scenario) -> np.ndarray:
    o = scenario.operator
    amplitude = np.broadcast_to(np.asarray(o.amplitude, dtype=float), 3)
    return np.array([o.damping, o.frequency, *amplitude])


def modes_of(scenario) -> dict[str, int]:
    return {PROFILE_MODE.name: PROFILE_MODE.code(scenario.operator.profile)}


register_operator(Operator(
    name="profile", summary="a damped hand pushing the master with a sine or a square wave",
    spec=ProfileOperatorSpec, build=build, drive=drive, force=force, docs="docs/extending.md",
    module=__name__, modes=(PROFILE_MODE,), modes_of=modes_of))
