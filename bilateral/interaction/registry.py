"""Operator and environment registries: the forces on the master and from the slave's world.

An **operator** acts on the master with ``f_h`` [N, N, N m]. Its record gives two compiled
kernels (the loop evaluates ``drive`` once per distinct RK4 stage time and ``force`` at every
stage):

``drive(t, params) -> tuple``
    the part of the operator that depends on time alone (the paper's ``alpha_0(t)``);
``force(drive, x, xd, params) -> (f0, f1, f2)``
    ``f_h`` for that drive at the master's task pose ``x`` (from home) and velocity ``xd``
    (3-tuples).

An **environment** is pushed by the slave with ``f_e`` [N, N, N m] (it pushes back with
``-f_e``):

``force(t, x, xd, params) -> (f0, f1, f2)``
    ``f_e`` at time ``t`` [s] and the slave's task pose ``x`` and velocity ``xd``.

``params`` is the float64 array the record's ``build(scenario)`` returns. Each record also has
``name`` (the value of ``operator.kind`` / ``environment.kind``), ``summary``, ``spec`` (its
table, a subclass of :class:`OperatorSpec` / :class:`EnvironmentSpec` whose ``kind`` defaults
to its name) and ``docs``. The loop is compiled once per combination of parts.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..registry import Registry, check_kernel
from ..specs import Spec


class OperatorSpec(Spec):
    """Base of every operator's ``[operator]`` table."""

    kind: str = "paper"


class EnvironmentSpec(Spec):
    """Base of every environment's ``[environment]`` table."""

    kind: str = "paper"


@dataclass(frozen=True)
class Operator:
    """One registered operator model (see the module doc)."""

    name: str
    summary: str
    spec: type
    build: Callable
    drive: object
    force: object
    docs: str = ""
    module: str = ""


@dataclass(frozen=True)
class Environment:
    """One registered environment model (see the module doc)."""

    name: str
    summary: str
    spec: type
    build: Callable
    force: object
    docs: str = ""
    module: str = ""


OPERATORS: Registry[Operator] = Registry("operator", "operator.kind")
ENVIRONMENTS: Registry[Environment] = Registry("environment", "environment.kind")


def _check_spec(kind: str, name: str, spec, base) -> None:
    if not (isinstance(spec, type) and issubclass(spec, base)):
        raise ParameterTypeError(f"{kind} {name!r}: spec must be a subclass of {base.__name__}")
    if spec.model_fields["kind"].default != name:
        raise ParameterError(f"{kind} {name!r}: its spec's kind must default to {name!r}")


def register_operator(op: Operator, *, replace: bool = False) -> Operator:
    """Register an operator model; returns it (errors as :func:`register_environment`)."""
    if not isinstance(op, Operator):
        raise ParameterTypeError(f"register_operator: expected an Operator, got "
                                 f"{type(op).__name__}")
    check_kernel("operator", op.name, "drive", op.drive, ("t", "params"))
    check_kernel("operator", op.name, "force", op.force, ("drive", "x", "xd", "params"))
    _check_spec("operator", op.name, op.spec, OperatorSpec)
    return OPERATORS.register(op, replace=replace)


def register_environment(env: Environment, *, replace: bool = False) -> Environment:
    """Register an environment model; returns it.

    Raises
    ------
    ParameterError, ParameterTypeError
        A kernel not compiled or with the wrong number of parameters, a spec of the wrong
        base class or whose ``kind`` default is not the name, a taken name.
    """
    if not isinstance(env, Environment):
        raise ParameterTypeError(f"register_environment: expected an Environment, got "
                                 f"{type(env).__name__}")
    check_kernel("environment", env.name, "force", env.force, ("t", "x", "xd", "params"))
    _check_spec("environment", env.name, env.spec, EnvironmentSpec)
    return ENVIRONMENTS.register(env, replace=replace)


def built_params(part, scenario) -> np.ndarray:
    """``part.build(scenario)`` (an operator or environment record) as a float64 array, checked:
    finite and one-dimensional (a builder's mistake is named, never run)."""
    kind = "operator" if isinstance(part, Operator) else "environment"
    value = part.build(scenario)
    try:
        arr = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        arr = None
    if arr is None or value is None or arr.ndim != 1 or not np.all(np.isfinite(arr)):
        raise ParameterError(f"{kind} {part.name!r}: build returned {type(value).__name__} "
                             f"{value!r:.60}; expected a finite 1-D array of floats")
    return arr
