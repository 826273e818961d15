"""The controller-pair registry: every pair is one record, registered with one call.

A controller pair is a master controller and a slave controller that run together
(``[controllers] kind``). Its record says everything the rest of the toolkit needs:

- ``name``: the value of ``controllers.kind``;
- ``summary``: one line for ``bilateral list --parts``;
- ``tables``: the scenario tables it introduces (``[controllers.<table>]``), each a
  :class:`ControllerTable` with its pydantic spec (a :class:`bilateral.specs.Spec`);
- ``reads``: every table it reads, mapped to the keys it reads (``None``: all of them); a
  table may be another pair's (``model-based`` reads the impedance targets of the proposed
  pair's ``master`` and ``slave`` tables);
- ``build(scenario, master, slave, interaction) -> BuiltControllers``: packed parameters and
  initial states from a validated scenario (``master``, ``slave``: the
  :class:`~bilateral.plants.Arms` of each side);
- ``master_step``, ``slave_step``: compiled step functions
  ``(t, state, inputs, params, dt, out, meas)``: time [s], the controller's state (updated in
  place), its input vector and packed parameters, the control period [s], the output vector
  (written), and the arm's measured sines and cosines
  (:func:`~bilateral.robots.planar3r_kernels.arm_trig` of its joint angles), which a step may
  use instead of computing them again. Layouts of ``inputs``, ``out`` and ``state``:
  :mod:`bilateral.controllers.layout`;
- ``master_modes``, ``slave_modes``: the :class:`~bilateral.modes.Mode` of each step (its
  named choices, compiled in: :mod:`bilateral.modes`); the builder returns their codes.

The scenario schema (``kind``'s choices, the tables and their validation) is generated from
this registry (:mod:`bilateral.scenario`), and the compiled loop is specialised per pair
(:mod:`bilateral.loop.assembly`). ``docs/extending.md`` walks through adding a pair.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from dataclasses import replace as with_fields

import numpy as np

from ..errors import ParameterError, ParameterTypeError
from ..modes import Mode, ModeValues, bind_modes, check_modes
from ..registry import Registry, check_kernel
from ..specs import Spec
from .layout import N_MASTER_STATE, N_SLAVE_STATE

STEP_PARAMETERS = ("t", "state", "inputs", "params", "dt", "out", "meas")
"""The parameters of every controller step, in order (names may differ)."""


@dataclass(frozen=True)
class ControllerTable:
    """A scenario table ``[controllers.<name>]`` and its spec."""

    name: str
    spec: type
    summary: str = ""


@dataclass(frozen=True)
class BuiltControllers:
    """Packed parameters and initial states of a controller pair, ready for the loop.

    Attributes
    ----------
    master_params, slave_params : ndarray, shape (n,)
        Packed parameters each step reads (layout private to the pair).
    master_state0 : ndarray, shape (N_MASTER_STATE,)
    slave_state0 : ndarray, shape (N_SLAVE_STATE,)
        Controller states at ``t = 0``.
    master, slave : object
        The parameter objects the arrays were packed from (for analysis and reports).
    master_modes, slave_modes : mapping of str to int
        The code of each mode the pair declares for that side (:mod:`bilateral.modes`), by
        the mode's global name; canonical :data:`~bilateral.modes.ModeValues` after
        :func:`check_built`.
    """

    master_params: np.ndarray
    master_state0: np.ndarray
    slave_params: np.ndarray
    slave_state0: np.ndarray
    master: object = None
    slave: object = None
    master_modes: Mapping[str, int] | ModeValues = ()
    slave_modes: Mapping[str, int] | ModeValues = ()

    @property
    def modes(self) -> tuple[ModeValues, ModeValues]:
        """``(master modes, slave modes)`` (as given; canonical after :func:`check_built`)."""
        return (self.master_modes, self.slave_modes)


@dataclass(frozen=True)
class ControllerPair:
    """One registered controller pair (see the module doc for each field)."""

    name: str
    summary: str
    reads: Mapping[str, tuple[str, ...] | None]
    build: Callable
    master_step: object
    slave_step: object
    tables: tuple[ControllerTable, ...] = ()
    docs: str = ""
    module: str = field(default="", compare=False)
    master_modes: tuple[Mode, ...] = ()
    slave_modes: tuple[Mode, ...] = ()

    def steps(self, modes: tuple[ModeValues, ModeValues] = ((), ())) -> tuple:
        """``(master_step, slave_step)`` compiled with ``modes`` bound
        (:attr:`BuiltControllers.modes` after :func:`check_built`; see
        :func:`bilateral.modes.bind_modes`)."""
        return bind_modes(self.master_step, modes[0]), bind_modes(self.slave_step, modes[1])


CONTROLLER_TABLES: Registry[ControllerTable] = Registry("controller table", "controllers")
"""Every ``[controllers.<table>]`` a registered pair introduced."""

CONTROLLER_PAIRS: Registry[ControllerPair] = Registry("controller pair", "controllers.kind")
"""Every registered controller pair, by ``controllers.kind``."""


def register_controller_pair(pair: ControllerPair, *, replace: bool = False) -> ControllerPair:
    """Register a controller pair (and the tables it introduces); returns it.

    Raises
    ------
    ParameterError
        The name is taken, a step has the wrong parameters, a table it reads is not
        registered, or a key it reads is not a field of that table.
    ParameterTypeError
        A step is not compiled, a table's spec is not a :class:`~bilateral.specs.Spec`.
    """
    if not isinstance(pair, ControllerPair):
        raise ParameterTypeError(f"register_controller_pair: expected a ControllerPair, got "
                                 f"{type(pair).__name__}")
    check_kernel("controller pair", pair.name, "master_step", pair.master_step, STEP_PARAMETERS)
    check_kernel("controller pair", pair.name, "slave_step", pair.slave_step, STEP_PARAMETERS)
    for which, step, modes in (("master_step", pair.master_step, pair.master_modes),
                               ("slave_step", pair.slave_step, pair.slave_modes)):
        for mode in modes:
            if not isinstance(mode, Mode):
                raise ParameterTypeError(f"controller pair {pair.name!r}: {which}'s modes must "
                                         f"be bilateral.modes.Mode, got {type(mode).__name__}")
            if mode.name not in step.py_func.__code__.co_names:
                raise ParameterError(f"controller pair {pair.name!r}: {which} reads no global "
                                     f"{mode.name!r}; expected each declared mode to be read")
    if not callable(pair.build):
        raise ParameterTypeError(f"controller pair {pair.name!r}: build must be callable")
    own = {}
    for table in pair.tables:
        if not (isinstance(table.spec, type) and issubclass(table.spec, Spec)):
            raise ParameterTypeError(f"controller table {table.name!r}: spec must be a "
                                     "subclass of bilateral.specs.Spec")
        if table.name in ("kind",):
            raise ParameterError(f"controller table {table.name!r}: expected another name "
                                 "('kind' is the pair's selector)")
        known = CONTROLLER_TABLES.get(table.name) if table.name in CONTROLLER_TABLES else None
        if known is not None and known.spec is not table.spec and not replace:
            raise ParameterError(f"controller table {table.name!r}: is registered already "
                                 "with another spec; expected a new table name")
        own[table.name] = table
    for name, keys in pair.reads.items():
        table = own.get(name) or (CONTROLLER_TABLES.get(name) if name in CONTROLLER_TABLES
                                  else None)
        if table is None:
            raise ParameterError(f"controller pair {pair.name!r}: reads [controllers.{name}], "
                                 f"which no pair registers; expected one of "
                                 f"{', '.join((*CONTROLLER_TABLES.names(), *own)) or 'none'}")
        if keys is not None:
            bad = [k for k in keys if k not in table.spec.model_fields]
            if bad:
                raise ParameterError(f"controller pair {pair.name!r}: reads {bad[0]!r} of "
                                     f"[controllers.{name}], which has no such key")
    if pair.name in CONTROLLER_PAIRS and not replace:
        raise ParameterError(f"controller pair {pair.name!r}: is registered already; expected "
                             "a new name (or replace=True)")
    registered = CONTROLLER_PAIRS.register(pair, replace=replace)  # the name is checked here
    for table in own.values():  # only then its tables: a refused pair leaves none behind
        if table.name not in CONTROLLER_TABLES or replace:
            CONTROLLER_TABLES.register(table, replace=True)
    return registered


def controller_pair(name: str) -> ControllerPair:
    """The registered pair ``name`` (``ParameterError`` naming the known ones otherwise)."""
    return CONTROLLER_PAIRS.get(name)


def check_built(pair: ControllerPair, built: BuiltControllers) -> BuiltControllers:
    """``built``, its modes made canonical, if its arrays have the shapes the loop needs and
    its modes are the pair's; a clear error naming the pair otherwise (a builder's mistake,
    not the user's)."""
    for name, arr, shape in (("master_state0", built.master_state0, (N_MASTER_STATE,)),
                             ("slave_state0", built.slave_state0, (N_SLAVE_STATE,))):
        if np.shape(arr) != shape:
            raise ParameterError(f"controller pair {pair.name!r}: build returned {name} of "
                                 f"shape {np.shape(arr)}; expected {shape}")
    for name in ("master_params", "slave_params"):
        arr = getattr(built, name)
        if np.ndim(arr) != 1 or not np.all(np.isfinite(arr)):
            raise ParameterError(f"controller pair {pair.name!r}: build returned {name} that "
                                 "is not a finite 1-D array")
    return with_fields(
        built,
        master_modes=check_modes(f"controller pair {pair.name!r} master", pair.master_modes,
                                 built.master_modes),
        slave_modes=check_modes(f"controller pair {pair.name!r} slave", pair.slave_modes,
                                built.slave_modes))
