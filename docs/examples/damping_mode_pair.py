"""A controller pair with a mode: a spring between the task poses, damped one of two ways.

    master:  f_m = K (x_s - x_m) - B xd_m
    slave:   f_s = K (x_m - x_s) + B (xd_m - xd_s)    damping = "relative"
             f_s = K (x_m - x_s) - B xd_s             damping = "absolute"

with ``K = diag(k)`` [N/m, N/m, N m/rad], ``B = diag(b)`` [N s/m, N s/m, N m s/rad] and
``x_s``, ``x_m``, ``xd_m`` as received. ``"relative"`` damps the tracking error's rate (the
slave follows the master's motion), ``"absolute"`` damps the slave's own velocity (it lags a
moving master by ``B xd_m / K``). The damping is a *mode* (docs/modes.md): the slave step reads
the module-level int ``DAMPING``, the scenario's choice is compiled in, and each choice is its
own cached specialisation of the loop. Run it with ``bilateral --plugin
docs/examples/damping_mode_pair.py run SCENARIO`` for a scenario whose ``[controllers]`` says
``kind = "damped-spring"``, or sweep the mode:
``bilateral --plugin ... batch SCENARIO --sweep controllers.damped_spring.damping=relative,absolute``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit
from pydantic import field_validator

from bilateral.controllers import (
    BuiltControllers, ControllerPair, ControllerTable, register_controller_pair)
from bilateral.controllers.layout import (
    MASTER_IN_X, MASTER_IN_XD, MASTER_IN_XS, MASTER_OUT_AM, MASTER_OUT_FM, N_MASTER_STATE,
    N_SLAVE_STATE, SLAVE_IN_X, SLAVE_IN_XD, SLAVE_IN_XDM, SLAVE_IN_XM, SLAVE_OUT_FS,
    SLAVE_OUT_S, Layout)
from bilateral.modes import UNSET, Mode
from bilateral.specs import Spec, VectorOrScalar, vec3_or_scalar

PARAMS = Layout("damped-spring parameters", (
    ("k", 3, "stiffness per task axis [N/m, N/m, N m/rad]"),
    ("b", 3, "damping per task axis [N s/m, N s/m, N m s/rad]"),
))
K, B = PARAMS.offset["k"], PARAMS.offset["b"]      # compile-time constants in the steps

DAMPING_MODE = Mode("DAMPING", "damping", ("relative", "absolute"),
                    "what the slave damps: the error's rate or its own velocity")
DAMPING = UNSET          # bound per scenario; the template refuses to run


class DampedSpringSpec(Spec):
    """``[controllers.damped_spring]``: ``k``, ``b`` per task axis (> 0) and ``damping``."""

    k: VectorOrScalar = 100.0
    b: VectorOrScalar = 20.0
    damping: Literal["relative", "absolute"] = "relative"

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
    if DAMPING == UNSET:
        raise ValueError("slave_step is a template: bind its mode (bilateral.modes.bind_modes)")
    for i in range(3):
        e = inputs[SLAVE_IN_XM + i] - inputs[SLAVE_IN_X + i]
        if DAMPING == 0:
            v = inputs[SLAVE_IN_XDM + i] - inputs[SLAVE_IN_XD + i]
        else:
            v = -inputs[SLAVE_IN_XD + i]
        out[SLAVE_OUT_FS + i] = params[K + i] * e + params[B + i] * v
        out[SLAVE_OUT_S + i] = 0.0  # no sliding variable


def build(scenario, master, slave, interaction) -> BuiltControllers:
    spec = scenario.controllers.damped_spring
    params = PARAMS.pack(k=np.broadcast_to(np.asarray(spec.k, float), 3),
                         b=np.broadcast_to(np.asarray(spec.b, float), 3))
    return BuiltControllers(params, np.zeros(N_MASTER_STATE), params, np.zeros(N_SLAVE_STATE),
                            slave_modes={"DAMPING": DAMPING_MODE.code(spec.damping)})


register_controller_pair(ControllerPair(
    name="damped-spring", summary="a spring between the task poses, damped as the mode says",
    reads={"damped_spring": None}, build=build, master_step=master_step,
    slave_step=slave_step,
    tables=(ControllerTable("damped_spring", DampedSpringSpec, "damped-spring gains, mode"),),
    docs="docs/modes.md", module=__name__, slave_modes=(DAMPING_MODE,)))
