"""Controller pairs for arms of any task dimension: one record per ``controllers.kind``.

A chain arm (:mod:`bilateral.robots.chain_arms`) runs in the dimension-generic loop
(:mod:`bilateral.loop.nd`), whose controllers read vectors laid out by
:mod:`.layout` for the scenario's dimensions. A pair that supports such arms registers an
:class:`NdControllerPair` under the name of its planar record (``"proposed"``,
``"position-position"``), with:

- ``build(scenario, master, slave) -> NdBuilt``: packed parameters, initial states and the
  parameter offsets of each side (``master``, ``slave``: :class:`ChainArms`);
- ``master_step``, ``slave_step``: plain Python functions ``(t, state, inputs, params, dt,
  out, meas)`` that read the layout's offsets and their own parameter offsets as globals
  (``D``, ``N``, ``B``, ``IN_X``, ..., ``P_M_D``, ...); the assembly compiles a copy per set of
  dimensions with them bound. ``meas`` is the side's :class:`~.arm.NdArm` after the tick's
  measurement;
- ``master_modes``, ``slave_modes``: the :class:`~bilateral.modes.Mode` each step (or a
  helper it calls) reads as a global, as a planar pair declares them; the builder gives their
  codes (``NdBuilt.master_modes``), and the assembly binds them with the dimensions, so each
  combination of modes is its own compiled loop (``docs/modes.md``).

A scenario with chain arms and a ``controllers.kind`` without such a record is refused in one
line that lists the pairs available.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from dataclasses import replace as with_fields

import numpy as np

from ...errors import ParameterError, ParameterTypeError
from ...modes import Mode, ModeValues, check_modes
from ...registry import Registry


@dataclass(frozen=True)
class NdBuilt:
    """Packed parameters, initial states and parameter offsets of a pair on chain arms."""

    master_params: np.ndarray
    master_state0: np.ndarray
    slave_params: np.ndarray
    slave_state0: np.ndarray
    master_constants: dict = field(default_factory=dict)
    slave_constants: dict = field(default_factory=dict)
    master_modes: Mapping[str, int] | ModeValues = ()
    slave_modes: Mapping[str, int] | ModeValues = ()
    """The code of each mode the pair declares for that side, by the mode's global name
    (canonical :data:`~bilateral.modes.ModeValues` after :func:`check_nd_built`)."""


@dataclass(frozen=True)
class NdControllerPair:
    """One controller pair for any task dimension (see the module doc)."""

    name: str
    summary: str
    build: Callable
    master_step: Callable
    slave_step: Callable
    docs: str = ""
    module: str = ""
    helpers: dict = field(default_factory=dict)
    """Templates the steps call by name (compiled with the same globals bound, and with the
    helpers listed before them: a helper may call those)."""
    master_modes: tuple[Mode, ...] = ()
    slave_modes: tuple[Mode, ...] = ()


ND_PAIRS: Registry[NdControllerPair] = Registry("controller pair for chain arms",
                                                "controllers.kind")
"""The pairs that run on chain arms, by ``controllers.kind``."""


def _reads(func, name: str) -> bool:
    return name in getattr(func, "py_func", func).__code__.co_names


def register_nd_pair(pair: NdControllerPair, *, replace: bool = False) -> NdControllerPair:
    """Register a pair for any task dimension; returns it.

    Raises
    ------
    ParameterTypeError
        A declared mode is not a :class:`~bilateral.modes.Mode`.
    ParameterError
        Neither a step nor one of its helpers reads the global of a mode it declares, or the
        name is taken.
    """
    for which, step, modes in (("master_step", pair.master_step, pair.master_modes),
                               ("slave_step", pair.slave_step, pair.slave_modes)):
        for mode in modes:
            if not isinstance(mode, Mode):
                raise ParameterTypeError(f"chain controller pair {pair.name!r}: {which}'s "
                                         f"modes must be bilateral.modes.Mode, got "
                                         f"{type(mode).__name__}")
            if not any(_reads(f, mode.name) for f in (step, *pair.helpers.values())):
                raise ParameterError(f"chain controller pair {pair.name!r}: {which} reads no "
                                     f"global {mode.name!r}; expected each declared mode to "
                                     "be read")
    return ND_PAIRS.register(pair, replace=replace)


def check_nd_built(pair: NdControllerPair, built: NdBuilt) -> NdBuilt:
    """``built`` with its modes checked against the pair's and made canonical
    (:func:`bilateral.modes.check_modes`; a builder's mistake, named, not the user's)."""
    return with_fields(
        built,
        master_modes=check_modes(f"chain controller pair {pair.name!r} master",
                                 pair.master_modes, built.master_modes),
        slave_modes=check_modes(f"chain controller pair {pair.name!r} slave",
                                pair.slave_modes, built.slave_modes))


def layout_constants(layout, prefix: str) -> dict[str, int]:
    """``{prefix + GROUP: offset}`` of a parameter layout (the globals a step reads)."""
    return {f"{prefix}{name.upper()}": off for name, off in layout.offset.items()}
