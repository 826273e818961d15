"""A controller pair in one file: a spring-damper between the two task poses, no model.

    master:  f_m = K (x_s - x_m) - B xd_m            (x_s as received; f_h acts directly)
    slave:   f_s = K (x_m - x_s) + B (xd_m - xd_s)   (x_m, xd_m as received)

with ``K = diag(k)`` [N/m, N/m, N m/rad] and ``B = diag(b)`` [N s/m, N s/m, N m s/rad]. The
simplest bilateral coupling there is: no force sensing, no model of either arm. Compare it with
the paper's pair on the paper's scenario with ``bilateral --plugin
docs/examples/spring_damper_pair.py compare paper-fig4 --controllers proposed,spring-damper``
(``compare`` keeps only the tables each pair reads), run a scenario whose ``[controllers]``
says ``kind = "spring-damper"``, or, in Python, import this file.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import field_validator

from bilateral.controllers import (
    BuiltControllers, ControllerPair, ControllerTable, register_controller_pair)
from bilateral.controllers.layout import (
    MASTER_IN_X, MASTER_IN_XD, MASTER_IN_XS, MASTER_OUT_AM, MASTER_OUT_FM, N_MASTER_STATE,
    N_SLAVE_STATE, SLAVE_IN_X, SLAVE_IN_XD, SLAVE_IN_XDM, SLAVE_IN_XM, SLAVE_OUT_FS,
    SLAVE_OUT_S, Layout)
from bilateral.specs import Spec, VectorOrScalar, vec3_or_scalar

PARAMS = Layout("spring-damper parameters", (
    ("k", 3, "stiffness per task axis [N/m, N/m, N m/rad]"),
    ("b", 3, "damping per task axis [N s/m, N s/m, N m s/rad]"),
))
K, B = PARAMS.offset["k"], PARAMS.offset["b"]      # compile-time constants in the steps


class SpringDamperSpec(Spec):
    """``[controllers.spring_damper]``: ``k`` stiffness, ``b`` damping, per task axis, > 0."""

    k: VectorOrScalar = 100.0
    b: VectorOrScalar = 20.0

    @field_validator("k", "b")
    @classmethod
    def _positive(cls, v):
        vec3_or_scalar(v)
        if np.any(np.asarray(v, dtype=float) <= 0):
            raise ValueError(f"expected values > 0, got {v}")
        return v


@njit(cache=True)
def master_step(t, state, inputs, params, dt, out, meas):
    for i in range(3):
        e = inputs[MASTER_IN_XS + i] - inputs[MASTER_IN_X + i]
        out[MASTER_OUT_FM + i] = params[K + i] * e - params[B + i] * inputs[MASTER_IN_XD + i]
        out[MASTER_OUT_AM + i] = 0.0  # no acceleration is sent


@njit(cache=True)
def slave_step(t, state, inputs, params, dt, out, meas):
    for i in range(3):
        e = inputs[SLAVE_IN_XM + i] - inputs[SLAVE_IN_X + i]
        ed = inputs[SLAVE_IN_XDM + i] - inputs[SLAVE_IN_XD + i]
        out[SLAVE_OUT_FS + i] = params[K + i] * e + params[B + i] * ed
        out[SLAVE_OUT_S + i] = 0.0  # no sliding variable


def build(scenario, master, slave, interaction) -> BuiltControllers:
    spec = scenario.controllers.spring_damper
    params = PARAMS.pack(k=np.broadcast_to(np.asarray(spec.k, float), 3),
                         b=np.broadcast_to(np.asarray(spec.b, float), 3))
    return BuiltControllers(params, np.zeros(N_MASTER_STATE), params, np.zeros(N_SLAVE_STATE))


register_controller_pair(ControllerPair(
    name="spring-damper", summary="a spring-damper between the two task poses, no model",
    reads={"spring_damper": None}, build=build, master_step=master_step,
    slave_step=slave_step,
    tables=(ControllerTable("spring_damper", SpringDamperSpec, "spring-damper gains"),),
    docs="docs/extending.md", module=__name__))
