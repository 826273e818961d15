"""One registry per kind of part: a name -> record table with clear errors.

Each kind of part (controller pairs, channels, ...) keeps one :class:`Registry` of records; a
record is a frozen dataclass with at least ``name`` and ``summary``. Registering is the only
thing a new part has to do besides defining itself: the scenario schema, ``bilateral list
--parts`` and the compiled loop's specialisation are all derived from the registries.
"""

from __future__ import annotations

import difflib
import inspect
import itertools
from collections.abc import Iterator
from typing import Generic, TypeVar

from .errors import ParameterError, ParameterTypeError

R = TypeVar("R")

_VERSIONS = itertools.count(1)
"""Every change of any registry gets a new number (never one seen before, even after a
:meth:`Registry.restore`), so a schema derived from a registry's state is rebuilt exactly when
that state changes."""


class Registry(Generic[R]):
    """Records of one kind of part, by name, in registration order.

    Parameters
    ----------
    kind : str
        What the records are, in words (``"controller pair"``), for messages.
    field : str
        The scenario key that names a record (``"controllers.kind"``), for messages.
    """

    def __init__(self, kind: str, field: str):
        self.kind = kind
        self.field = field
        self._records: dict[str, R] = {}
        self.version = next(_VERSIONS)
        """Changes with every registration and restore (derived schemas are rebuilt when it
        changes); never takes a value twice."""

    def register(self, record: R, *, replace: bool = False) -> R:
        """Add ``record`` under ``record.name``; returns it (usable as a decorator's result).

        Raises
        ------
        ParameterError
            The name is taken (pass ``replace=True`` to redefine it) or not a valid name.
        """
        name = getattr(record, "name", None)
        if not isinstance(name, str):
            raise ParameterTypeError(f"{self.kind}: expected a record with a string name, got "
                                     f"{type(record).__name__}")
        if not name or name != name.strip() or any(c in name for c in " \t\n=,[]\"'"):
            raise ParameterError(f"{self.kind} name: expected a non-empty word without spaces, "
                                 f"commas, quotes or brackets, got {name!r}")
        if name in self._records and not replace:
            raise ParameterError(f"{self.kind} {name!r}: is registered already; expected a new "
                                 "name (or replace=True)")
        self._records[name] = record
        self.version = next(_VERSIONS)
        return record

    def get(self, name: str) -> R:
        """The record named ``name``.

        Raises
        ------
        ParameterError
            Unknown name; the message lists the known ones and the closest match.
        """
        try:
            return self._records[name]
        except (KeyError, TypeError):
            close = difflib.get_close_matches(str(name), list(self._records), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ParameterError(f"{self.field}: unknown {self.kind} {name!r}{hint}; expected "
                                 f"one of {', '.join(self._records)}") from None

    def names(self) -> tuple[str, ...]:
        """Registered names, in registration order."""
        return tuple(self._records)

    def snapshot(self) -> tuple:
        """The registry's state, for :meth:`restore` (tests that register parts of their own
        put the registry back as it was)."""
        return dict(self._records), self.version

    def restore(self, state: tuple) -> None:
        """Put back a state taken by :meth:`snapshot`."""
        records, _ = state
        self._records = dict(records)
        self.version = next(_VERSIONS)

    def __contains__(self, name) -> bool:
        return name in self._records

    def __iter__(self) -> Iterator[R]:
        return iter(tuple(self._records.values()))

    def __len__(self) -> int:
        return len(self._records)


def check_kernel(kind: str, name: str, which: str, func, parameters: tuple[str, ...]) -> None:
    """Raise unless ``func`` is a numba-compiled function of ``len(parameters)`` parameters
    (the message names the part, the kernel and the parameters expected)."""
    py = getattr(func, "py_func", None)
    if py is None:
        raise ParameterTypeError(f"{kind} {name!r}: {which} must be a numba-compiled function "
                                 f"(@njit), got {type(func).__name__}")
    given = list(inspect.signature(py).parameters)
    if len(given) != len(parameters):
        raise ParameterError(f"{kind} {name!r}: {which} takes ({', '.join(given)}); expected "
                             f"{len(parameters)} parameters ({', '.join(parameters)})")
