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

A part's choices that change what its kernels do (the human-arm operator's reaches or recorded
path) are *modes* (:mod:`bilateral.modes`), never packed as floats:
the record lists them (``modes``, each a :class:`~bilateral.modes.Mode` whose global one of
its kernels reads) and ``modes_of(scenario)`` returns their codes; the loop is compiled with
them bound (:meth:`Operator.kernels`, :meth:`Environment.kernels`, :func:`built_modes`), one
specialisation per choice. See ``docs/modes.md``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..modes import Mode, ModeValues, bind_modes, check_modes
from ..registry import Registry, check_kernel
from ..specs import Spec


class OperatorSpec(Spec):
    """Base of every operator's ``[operator]`` table."""

    kind: str = "paper"


class EnvironmentSpec(Spec):
    """Base of every environment's ``[environment]`` table."""

    kind: str = "paper"


def _bind(kernel, values: ModeValues):
    """``kernel`` with those of the modes ``values`` it reads bound (the others are its
    sibling kernel's)."""
    names = getattr(kernel, "py_func", kernel).__code__.co_names
    return bind_modes(kernel, tuple((n, c) for n, c in values if n in names))


@dataclass(frozen=True)
class Operator:
    """One registered operator model (see the module doc).

    ``modes``: the :class:`~bilateral.modes.Mode` of each choice its kernels read as a
    global; ``modes_of(scenario)``: their codes for a scenario (a mapping of the mode's global
    name to its code), required when it declares modes.
    """

    name: str
    summary: str
    spec: type
    build: Callable
    drive: object
    force: object
    docs: str = ""
    module: str = ""
    modes: tuple[Mode, ...] = ()
    modes_of: Callable | None = None

    def kernels(self, modes: ModeValues = ()) -> tuple:
        """``(drive, force)`` compiled with ``modes`` bound (:func:`built_modes`)."""
        return _bind(self.drive, modes), _bind(self.force, modes)


@dataclass(frozen=True)
class Environment:
    """One registered environment model (see the module doc; ``modes`` and ``modes_of`` as
    for :class:`Operator`)."""

    name: str
    summary: str
    spec: type
    build: Callable
    force: object
    docs: str = ""
    module: str = ""
    modes: tuple[Mode, ...] = ()
    modes_of: Callable | None = None

    def kernels(self, modes: ModeValues = ()) -> tuple:
        """``(force,)`` compiled with ``modes`` bound (:func:`built_modes`)."""
        return (_bind(self.force, modes),)


OPERATORS: Registry[Operator] = Registry("operator", "operator.kind")
ENVIRONMENTS: Registry[Environment] = Registry("environment", "environment.kind")


def _check_spec(kind: str, name: str, spec, base) -> None:
    if not (isinstance(spec, type) and issubclass(spec, base)):
        raise ParameterTypeError(f"{kind} {name!r}: spec must be a subclass of {base.__name__}")
    if spec.model_fields["kind"].default != name:
        raise ParameterError(f"{kind} {name!r}: its spec's kind must default to {name!r}")


def _check_modes(kind: str, part) -> None:
    """Each declared mode a :class:`~bilateral.modes.Mode` read by one of the part's kernels,
    and ``modes_of`` given when there are modes."""
    kernels = (part.drive, part.force) if kind == "operator" else (part.force,)
    read = set().union(*(k.py_func.__code__.co_names for k in kernels))
    for mode in part.modes:
        if not isinstance(mode, Mode):
            raise ParameterTypeError(f"{kind} {part.name!r}: modes must be bilateral.modes.Mode, "
                                     f"got {type(mode).__name__}")
        if mode.name not in read:
            raise ParameterError(f"{kind} {part.name!r}: no kernel reads the global "
                                 f"{mode.name!r}; expected each declared mode to be read")
    if part.modes and not callable(part.modes_of):
        raise ParameterTypeError(f"{kind} {part.name!r}: declares modes, so modes_of must be "
                                 f"a function of the scenario returning their codes, got "
                                 f"{type(part.modes_of).__name__}")


def register_operator(op: Operator, *, replace: bool = False) -> Operator:
    """Register an operator model; returns it (errors as :func:`register_environment`)."""
    if not isinstance(op, Operator):
        raise ParameterTypeError(f"register_operator: expected an Operator, got "
                                 f"{type(op).__name__}")
    check_kernel("operator", op.name, "drive", op.drive, ("t", "params"))
    check_kernel("operator", op.name, "force", op.force, ("drive", "x", "xd", "params"))
    _check_spec("operator", op.name, op.spec, OperatorSpec)
    _check_modes("operator", op)
    return OPERATORS.register(op, replace=replace)


def register_environment(env: Environment, *, replace: bool = False) -> Environment:
    """Register an environment model; returns it.

    Raises
    ------
    ParameterError, ParameterTypeError
        A kernel not compiled or with the wrong number of parameters, a spec of the wrong
        base class or whose ``kind`` default is not the name, a taken name, a declared mode
        that is not a :class:`~bilateral.modes.Mode` or that no kernel reads, modes without
        ``modes_of``.
    """
    if not isinstance(env, Environment):
        raise ParameterTypeError(f"register_environment: expected an Environment, got "
                                 f"{type(env).__name__}")
    check_kernel("environment", env.name, "force", env.force, ("t", "x", "xd", "params"))
    _check_spec("environment", env.name, env.spec, EnvironmentSpec)
    _check_modes("environment", env)
    return ENVIRONMENTS.register(env, replace=replace)


def built_modes(part, scenario) -> ModeValues:
    """The codes of an operator's or environment's modes for a validated scenario
    (``part.modes_of(scenario)``), checked and canonical (:func:`~bilateral.modes.check_modes`;
    empty for a part without modes).

    Raises
    ------
    ParameterError, ParameterTypeError
        A declared mode without a code, a code of no declared mode or out of range, or a
        choice ``modes_of`` refuses (its message names the scenario key).
    """
    kind = "operator" if isinstance(part, Operator) else "environment"
    if not part.modes:
        return ()
    return check_modes(f"{kind} {part.name!r}", part.modes, part.modes_of(scenario))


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
