"""Operators and environments in the dimension-generic loop, on task vectors of any length.

The loop calls ``nd_operator_force(t, x, xd, params, out)`` and ``nd_environment_force(t, x,
xd, params, out)`` (arrays of the task's length ``d``). On a task of 3 dimensions every
registered operator and environment works: their 3-vector kernels are wrapped
(:func:`adapted_operator_force`, :func:`adapted_environment_force`). On a task of another
dimension the paper's operator and environment have kernels of their own
(:func:`paper_operator_force_nd`, :func:`paper_environment_force_nd`); any other kind is
refused in one line (:func:`nd_force_parts`).
"""

from __future__ import annotations

import math

import numpy as np

from ...robots.chain.jit import kernel
from ...controllers.nd.values import task_matrix, task_vector
from ...errors import ParameterError
from ...interaction import ENVIRONMENTS, OPERATORS
from ...interaction.registry import built_modes, built_params

# ------------------------------------------------------------------ the paper's, any d
# operator: [alpha_m, lambda (d x d), amplitude (d), frequency (d), phase (d), bias (d)]
# environment: [alpha_s, lambda (d x d)]


@kernel
def paper_operator_force_nd(t, x, xd, p, out):
    """``f_h = alpha_0(t) - alpha_m (xd + lambda x)`` [N, N m] for ``d``-vectors."""
    d = x.shape[0]
    am = p[0]
    lam = 1
    amp = lam + d * d
    for i in range(d):
        r = xd[i]
        for j in range(d):
            r += p[lam + i * d + j] * x[j]
        a0 = p[amp + i] * math.sin(p[amp + d + i] * t + p[amp + 2 * d + i]) + p[amp + 3 * d + i]
        out[i] = a0 - am * r


@kernel
def paper_environment_force_nd(t, x, xd, p, out):
    """``f_e = alpha_s (xd + lambda x)`` [N, N m] for ``d``-vectors."""
    d = x.shape[0]
    for i in range(d):
        r = xd[i]
        for j in range(d):
            r += p[1 + i * d + j] * x[j]
        out[i] = p[0] * r


def paper_operator_params(scenario, d: int) -> np.ndarray:
    """The packed parameters of :func:`paper_operator_force_nd` from ``[interaction]``."""
    spec = scenario.interaction
    a0 = spec.alpha_0
    vec = [task_vector(f"interaction.alpha_0.{k}", getattr(a0, k), d)
           for k in ("amplitude", "frequency", "phase", "bias")]
    return np.concatenate([[spec.alpha_m], task_matrix("interaction.lambda", spec.lam, d).ravel(),
                           *vec])


def paper_environment_params(scenario, d: int) -> np.ndarray:
    """The packed parameters of :func:`paper_environment_force_nd`."""
    spec = scenario.interaction
    return np.concatenate([[spec.alpha_s],
                           task_matrix("interaction.lambda", spec.lam, d).ravel()])


# ------------------------------------------------------------------ 3-vector parts, d = 3
# templates: operator_drive, operator_force and environment_force are bound per part

def adapted_operator_force(t, x, xd, p, out):
    """A registered operator's 3-vector kernels on arrays of 3."""
    f = operator_force(operator_drive(t, p), (x[0], x[1], x[2]), (xd[0], xd[1], xd[2]), p)
    out[0], out[1], out[2] = f[0], f[1], f[2]


def adapted_environment_force(t, x, xd, p, out):
    """A registered environment's 3-vector kernel on arrays of 3."""
    f = environment_force(t, (x[0], x[1], x[2]), (xd[0], xd[1], xd[2]), p)
    out[0], out[1], out[2] = f[0], f[1], f[2]


operator_drive = operator_force = environment_force = None  # bound per part


def nd_force_parts(scenario, d: int) -> dict:
    """How the loop evaluates the scenario's operator and environment on a task of ``d``
    dimensions: ``{"operator": (record, kernel or None, params, modes), "environment": ...}``;
    a kernel of ``None`` means the record's 3-vector kernels, wrapped, with its ``modes``
    (:func:`~bilateral.interaction.registry.built_modes`) bound.

    Raises
    ------
    ParameterError
        An operator or environment other than the paper's on a task of ``d != 3``
        dimensions (their kernels take 3-vectors).
    """
    out = {}
    for key, registry, native, params in (
            ("operator", OPERATORS, paper_operator_force_nd, paper_operator_params),
            ("environment", ENVIRONMENTS, paper_environment_force_nd,
             paper_environment_params)):
        record = registry.get(getattr(scenario, key).kind)
        if d == 3:
            out[key] = (record, None, built_params(record, scenario),
                        built_modes(record, scenario))
        elif record.name == "paper":
            out[key] = (record, native, params(scenario, d), ())
        else:
            raise ParameterError(
                f"{key}.kind: {record.name!r} acts on 3-vectors and the arms' task has {d} "
                f"dimensions; expected 'paper' (the {key} kernels for any dimension) or a task "
                "of 3 dimensions")
    return out
