"""``[controllers]``: which controller pair runs, and its tables, generated from the registry.

:func:`controllers_model` builds a pydantic model from :data:`CONTROLLER_PAIRS` and
:data:`CONTROLLER_TABLES` (``kind``'s choices, one field per table), rebuilt whenever a pair is
registered; :class:`ControllersSpec` is its base, so every generated model is a
``ControllersSpec``.
"""

from __future__ import annotations

from typing import Literal

from pydantic import create_model, model_serializer, model_validator

from ..controllers import CONTROLLER_PAIRS, CONTROLLER_TABLES
from ..errors import ParameterError, ScenarioError
from ..specs import Spec


def _takes(kind: str) -> str:
    parts = []
    for table, keys in CONTROLLER_PAIRS.get(kind).reads.items():
        parts.append(f"[controllers.{table}]" if keys is None
                     else f"{', '.join(keys)} of [controllers.{table}]")
    return " and ".join(parts) or "no table"


class ControllersSpec(Spec):
    """Which controller pair runs, and its parameters.

    ``kind`` is a registered controller pair (``bilateral list --parts``). Each pair reads its
    own tables: ``"proposed"`` ``[controllers.master]`` and ``[controllers.slave]``;
    ``"model-based"`` only the impedance targets ``M_d``, ``B_d``, ``K_d`` of those two tables
    (the same targets as the proposed pair, by construction); the other built-in pairs
    ``[controllers.position_position]``, ``[controllers.position_force]``,
    ``[controllers.four_channel]``. A parameter given for a table the selected kind does not
    read is an error, and the resolved scenario (``Scenario.resolved``, ``scenario.toml``) holds
    only what the selected kind reads.
    """

    kind: str = "proposed"

    @staticmethod
    def reads(kind: str) -> dict:
        """The tables ``kind`` reads, each mapped to the tuple of keys it reads (``None``: all).

        >>> ControllersSpec.reads("model-based")["master"]
        ('M_d', 'B_d', 'K_d')
        """
        try:
            return dict(CONTROLLER_PAIRS.get(kind).reads)
        except ParameterError as exc:
            raise ScenarioError(str(exc)) from None

    @model_validator(mode="after")
    def _only_selected(self):
        uses = CONTROLLER_PAIRS.get(self.kind).reads
        for table in CONTROLLER_TABLES.names():
            if table not in self.model_fields_set:
                continue
            given = getattr(self, table).model_fields_set
            allowed = uses.get(table, frozenset())
            if allowed is None:
                continue
            bad = sorted(given - set(allowed))
            if bad:
                owners = [p.name for p in CONTROLLER_PAIRS
                          if table in p.reads and (p.reads[table] is None
                                                   or bad[0] in p.reads[table])]
                raise ValueError(
                    f"{table}.{bad[0]} is given, but kind = {self.kind!r} does not use it; "
                    f"{self.kind!r} takes {_takes(self.kind)}; remove it or set kind = "
                    f"{' or '.join(repr(o) for o in owners)} (`bilateral compare` runs other "
                    "kinds on a scenario written for one)")
        return self

    def __reduce__(self):
        # the generated class is rebuilt per registry state, so it is pickled by its content
        return (_restore, (self.model_dump(mode="python", by_alias=True),))

    @model_serializer(mode="wrap")
    def _dump_selected(self, handler):
        data = handler(self)
        uses = CONTROLLER_PAIRS.get(self.kind).reads
        for table in CONTROLLER_TABLES.names():
            if table not in uses:
                data.pop(table, None)
            elif uses[table] is not None and isinstance(data.get(table), dict):
                data[table] = {k: v for k, v in data[table].items() if k in uses[table]}
        return data


def _restore(data: dict) -> ControllersSpec:
    return controllers_model().model_validate(data)


_MODEL: list = [None, None]  # (registry versions, model)


def controllers_model() -> type[ControllersSpec]:
    """The ``[controllers]`` model for the pairs registered now (built once per registry
    state)."""
    versions = (CONTROLLER_PAIRS.version, CONTROLLER_TABLES.version)
    if _MODEL[0] != versions:
        names = CONTROLLER_PAIRS.names()
        fields = {"kind": (Literal[names], names[0] if "proposed" not in names else "proposed")}
        for table in CONTROLLER_TABLES:
            fields[table.name] = (table.spec, table.spec())
        _MODEL[1] = create_model("ControllersSpec", __base__=ControllersSpec,
                                 __doc__=ControllersSpec.__doc__, **fields)
        _MODEL[0] = versions
    return _MODEL[1]


def controller_kinds() -> tuple[str, ...]:
    """Names ``[controllers] kind`` accepts now, in registration order."""
    return CONTROLLER_PAIRS.names()
