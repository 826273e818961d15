"""The paper's operator and environment as registered parts (``operator.kind = "paper"``,
``environment.kind = "paper"``), Section II.B:

    f_h = alpha_0(t) - alpha_m (xd_m + lambda x_m),    alpha_0,i(t) = A_i sin(w_i t + p_i) + b_i
    f_e = alpha_s (xd_s + lambda x_s)

Their numbers come from ``[interaction]`` (``lambda``, ``alpha_m``, ``alpha_s``, ``alpha_0``):
the paper defines both with one ``lambda``, which its master controller shares
(``r_m = xd_m + lambda x_m``), so the one matrix stays in one table. Each part packs its own
parameter array; the layouts are declared once (:data:`OPERATOR_PARAMS`,
:data:`ENVIRONMENT_PARAMS`). The arithmetic is that of :mod:`.models` (same operations in the
same order, so the same bits).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numba import njit

from ..layouts import offsets
from .models import (
    IDX_ALPHA_M, IDX_ALPHA_S, IDX_AMPLITUDE, IDX_BIAS, IDX_FREQUENCY, IDX_LAMBDA, IDX_PHASE,
    interaction_of,
)
from .registry import (
    Environment, EnvironmentSpec, Operator, OperatorSpec, register_environment,
    register_operator,
)

OPERATOR_PARAMS = (
    ("alpha_m", 1, "passive gain [N s/m]"),
    ("lambda", 9, "lambda, 3x3 row-major [1/s]"),
    ("amplitude", 3, "amplitude of alpha_0 [N, N, N m]"),
    ("frequency", 3, "frequency of alpha_0 [rad/s]"),
    ("phase", 3, "phase of alpha_0 [rad]"),
    ("bias", 3, "bias of alpha_0 [N, N, N m]"),
)
ENVIRONMENT_PARAMS = (
    ("alpha_s", 1, "environment gain [N s/m] (> 0 passive, < 0 non-passive)"),
    ("lambda", 9, "lambda, 3x3 row-major [1/s]"),
)
_OP, N_OPERATOR_PARAMS = offsets(OPERATOR_PARAMS)
_ENV, N_ENVIRONMENT_PARAMS = offsets(ENVIRONMENT_PARAMS)
OP_ALPHA_M, OP_LAMBDA = _OP["alpha_m"], _OP["lambda"]
OP_AMPLITUDE, OP_FREQUENCY, OP_PHASE, OP_BIAS = (_OP["amplitude"], _OP["frequency"],
                                                 _OP["phase"], _OP["bias"])
ENV_ALPHA_S, ENV_LAMBDA = _ENV["alpha_s"], _ENV["lambda"]


class PaperOperatorSpec(OperatorSpec):
    """``[operator]`` with ``kind = "paper"`` (its numbers are in ``[interaction]``)."""

    kind: Literal["paper"] = "paper"


class PaperEnvironmentSpec(EnvironmentSpec):
    """``[environment]`` with ``kind = "paper"`` (its numbers are in ``[interaction]``)."""

    kind: Literal["paper"] = "paper"


def build_paper_operator(scenario) -> np.ndarray:
    """The operator's parameters (:data:`OPERATOR_PARAMS`) from ``[interaction]``."""
    inter = interaction_of(scenario)
    p = inter.packed  # the values validated and packed once by Interaction
    out = np.empty(N_OPERATOR_PARAMS)
    out[OP_ALPHA_M] = p[IDX_ALPHA_M]
    out[OP_LAMBDA:OP_LAMBDA + 9] = p[IDX_LAMBDA:IDX_LAMBDA + 9]
    out[OP_AMPLITUDE:OP_AMPLITUDE + 3] = p[IDX_AMPLITUDE:IDX_AMPLITUDE + 3]
    out[OP_FREQUENCY:OP_FREQUENCY + 3] = p[IDX_FREQUENCY:IDX_FREQUENCY + 3]
    out[OP_PHASE:OP_PHASE + 3] = p[IDX_PHASE:IDX_PHASE + 3]
    out[OP_BIAS:OP_BIAS + 3] = p[IDX_BIAS:IDX_BIAS + 3]
    return out


def build_paper_environment(scenario) -> np.ndarray:
    """The environment's parameters (:data:`ENVIRONMENT_PARAMS`) from ``[interaction]``."""
    inter = interaction_of(scenario)
    out = np.empty(N_ENVIRONMENT_PARAMS)
    out[ENV_ALPHA_S] = inter.packed[IDX_ALPHA_S]
    out[ENV_LAMBDA:ENV_LAMBDA + 9] = inter.packed[IDX_LAMBDA:IDX_LAMBDA + 9]
    return out


@njit(cache=True, inline="always")
def _r(x, xd, p, L):
    """``r = xd + lambda x`` (3-tuples), ``lambda`` row-major at ``p[L:L + 9]``."""
    return (xd[0] + p[L] * x[0] + p[L + 1] * x[1] + p[L + 2] * x[2],
            xd[1] + p[L + 3] * x[0] + p[L + 4] * x[1] + p[L + 5] * x[2],
            xd[2] + p[L + 6] * x[0] + p[L + 7] * x[1] + p[L + 8] * x[2])


@njit(cache=True, inline="always")
def paper_drive(t, p):
    """``alpha_0(t)`` [N, N, N m] as a 3-tuple."""
    return (p[OP_AMPLITUDE] * math.sin(p[OP_FREQUENCY] * t + p[OP_PHASE]) + p[OP_BIAS],
            p[OP_AMPLITUDE + 1] * math.sin(p[OP_FREQUENCY + 1] * t + p[OP_PHASE + 1])
            + p[OP_BIAS + 1],
            p[OP_AMPLITUDE + 2] * math.sin(p[OP_FREQUENCY + 2] * t + p[OP_PHASE + 2])
            + p[OP_BIAS + 2])


@njit(cache=True, inline="always")
def paper_operator_force(a0, x, xd, p):
    """``f_h = alpha_0 - alpha_m (xd + lambda x)`` [N, N, N m] for the drive ``a0``."""
    r0, r1, r2 = _r(x, xd, p, OP_LAMBDA)
    am = p[OP_ALPHA_M]
    return a0[0] - am * r0, a0[1] - am * r1, a0[2] - am * r2


@njit(cache=True, inline="always")
def paper_environment_force(t, x, xd, p):
    """``f_e = alpha_s (xd + lambda x)`` [N, N, N m]."""
    r0, r1, r2 = _r(x, xd, p, ENV_LAMBDA)
    a = p[ENV_ALPHA_S]
    return r0 * a, r1 * a, r2 * a


PAPER_OPERATOR = register_operator(Operator(
    name="paper", summary="the paper's non-passive operator: alpha_0(t) - alpha_m (xd + "
                          "lambda x), numbers in [interaction]",
    spec=PaperOperatorSpec, build=build_paper_operator, drive=paper_drive,
    force=paper_operator_force, docs="docs/scenarios.md", module=__name__))

PAPER_ENVIRONMENT = register_environment(Environment(
    name="paper", summary="the paper's linear environment: alpha_s (xd + lambda x), numbers "
                          "in [interaction]",
    spec=PaperEnvironmentSpec, build=build_paper_environment, force=paper_environment_force,
    docs="docs/scenarios.md", module=__name__))
