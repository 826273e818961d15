"""Modes: a part's named choices, compiled into its step rather than packed as floats.

A *mode* is a choice among named options that changes what a step does (the master's
adaptation law, the slave's switching function, a baseline's model compensation); a
*parameter* changes a number the step computes with. Parameters travel in the float64
parameter array; modes never do. A step reads each of its modes as a module-level int, such as
``ADAPTATION``, and numba freezes module-level ints as compile-time constants: so
:func:`bind_modes` compiles a copy of the step with the scenario's modes bound
(:func:`bilateral._specialise.respecialise`, as the loop is specialised per combination of
parts). The branches of the other modes fold away, and each combination of modes is one
cached specialisation of the step, of the loop that calls it, and of a batch of such loops.

A step's module declares each mode once, as a :class:`Mode`, and sets its global to
:data:`UNSET`; the step begins with ``if ADAPTATION == UNSET: raise ...``, so that the
template refuses to run until its modes are bound, and in every bound copy the test is a
constant that the compiler removes. The pair's record lists its modes
(:class:`bilateral.controllers.registry.ControllerPair`) and its builder returns their codes;
see ``docs/modes.md``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from numba import njit

from ._specialise import respecialise
from .errors import ParameterError, ParameterTypeError
from .validation import as_choice

__all__ = ["Mode", "ModeValues", "UNSET", "bind_modes", "check_modes", "mode_tag",
           "mode_values"]

UNSET = -1
"""The value of a mode's global in a step's template: the step is not bound yet."""

ModeValues = tuple
"""Bound modes, canonical: ``((global name, code), ...)`` sorted by name (hashable)."""

_BOUND: dict = {}


@dataclass(frozen=True)
class Mode:
    """One mode of a step: the global it reads, the scenario key it comes from, its choices.

    Parameters
    ----------
    name : str
        The module-level int the step reads, an upper-case identifier (``"ADAPTATION"``).
    key : str
        The scenario key whose value selects the choice (``"adaptation"``), for messages.
    choices : tuple of str
        The options, in the order of their codes ``0, 1, ...``.
    doc : str
        One line on what the mode selects.
    """

    name: str
    key: str
    choices: tuple[str, ...]
    doc: str = ""

    def __post_init__(self):
        if not (self.name.isidentifier() and self.name.isupper()):
            raise ParameterError(f"mode name: expected an upper-case identifier, got "
                                 f"{self.name!r}")
        if not self.choices or len(set(self.choices)) != len(self.choices):
            raise ParameterError(f"mode {self.name}: choices {list(self.choices)!r}; expected "
                                 "one or more distinct names")

    def code(self, value: str) -> int:
        """The code of the choice ``value`` (its index in :attr:`choices`).

        Raises
        ------
        ParameterError, ParameterTypeError
            ``value`` is not one of :attr:`choices` (the message names :attr:`key`).
        """
        return self.choices.index(as_choice(self.key, value, self.choices))

    def choice(self, code: int) -> str:
        """The name of the choice of code ``code``."""
        return self.choices[code]


def mode_values(values: Mapping[str, int] | Iterable = ()) -> ModeValues:
    """``values`` (a mapping or pairs of global name and code) as canonical
    :data:`ModeValues`."""
    items = values.items() if isinstance(values, Mapping) else values
    return tuple(sorted((str(k), int(v)) for k, v in items))


def check_modes(owner: str, declared: tuple[Mode, ...], values) -> ModeValues:
    """The codes ``values`` of the modes ``declared`` by ``owner`` (a message's subject, such
    as ``"controller pair 'proposed' master"``), checked and made canonical.

    Raises
    ------
    ParameterError
        A declared mode has no code, a code names no declared mode, or a code is out of range.
    ParameterTypeError
        A code is not an int.
    """
    items = list(values.items() if isinstance(values, Mapping) else values)
    known = {m.name: m for m in declared}
    for name, code in items:
        mode = known.get(name)
        if mode is None:
            raise ParameterError(f"{owner}: mode {name!r} is not declared; expected one of "
                                 f"{', '.join(known) or 'none'}")
        if isinstance(code, bool) or not isinstance(code, int):
            raise ParameterTypeError(f"{owner}: mode {name} = {code!r}; expected an int code "
                                     f"(0 to {len(mode.choices) - 1})")
        if not 0 <= code < len(mode.choices):
            raise ParameterError(f"{owner}: mode {name} = {code}; expected a code from 0 to "
                                 f"{len(mode.choices) - 1} ({', '.join(mode.choices)})")
    missing = [m.name for m in declared if m.name not in dict(items)]
    if missing:
        raise ParameterError(f"{owner}: mode {missing[0]} has no code; expected a code for "
                             f"each of {', '.join(known)}")
    return mode_values(items)


def mode_tag(values: ModeValues) -> str:
    """An identifier naming bound modes (``"ADAPTATION1_PROJECTION1"``; empty for none)."""
    return "_".join(f"{name}{code}" for name, code in values)


def bind_modes(step, values: ModeValues):
    """``step`` compiled with its mode globals bound to ``values`` (:data:`ModeValues`).

    ``step`` itself when ``values`` is empty. Each combination is compiled once per process and
    cached on disk under ``<step name>__<mode tag>`` (:func:`mode_tag`).

    Raises
    ------
    ParameterTypeError
        ``step`` is not a numba-compiled function.
    ParameterError
        A name in ``values`` is not a global the step reads.
    """
    values = mode_values(values)
    if not values:
        return step
    py = getattr(step, "py_func", None)
    if py is None:
        raise ParameterTypeError(f"bind_modes: expected a numba-compiled step, got "
                                 f"{type(step).__name__}")
    key = (py, values)
    bound = _BOUND.get(key)
    if bound is None:
        unread = [name for name, _ in values if name not in py.__code__.co_names]
        if unread:
            raise ParameterError(f"bind_modes: {py.__name__} reads no global {unread[0]!r}; "
                                 "expected the modes it declares")
        options = dict(getattr(step, "targetoptions", {}))
        options.pop("nopython", None)
        options.pop("boundscheck", None)
        bound = njit(**{"cache": True, **options})(
            respecialise(py, f"{py.__name__}__{mode_tag(values)}", **dict(values)))
        _BOUND[key] = bound
    return bound
