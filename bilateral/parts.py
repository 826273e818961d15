"""Every kind of part and its registry, for listings and the contract tests.

:data:`REGISTRIES` maps each kind of part to its :class:`~bilateral.registry.Registry`;
:func:`parts_text` is what ``bilateral list --parts`` prints.
"""

from __future__ import annotations

from .channels import CHANNELS
from .controllers import CONTROLLER_PAIRS, CONTROLLER_TABLES
from .controllers.nd import ND_PAIRS
from .interaction import ENVIRONMENTS, OPERATORS
from .plants import ROBOTS

REGISTRIES = {
    "controller pairs": CONTROLLER_PAIRS,
    "channels": CHANNELS,
    "operators": OPERATORS,
    "environments": ENVIRONMENTS,
    "robots": ROBOTS,
}
"""Kind of part -> registry."""

SELECTORS = {
    "controller pairs": "controllers.kind",
    "channels": "channel.kind",
    "operators": "operator.kind",
    "environments": "environment.kind",
    "robots": "master.robot / slave.robot",
}
"""Kind of part -> the scenario key that selects one."""


def _keys(spec) -> str:
    return ", ".join(f.alias or n for n, f in spec.model_fields.items() if n != "kind")


def _pair_lines(pair) -> list[str]:
    lines = []
    for table, keys in pair.reads.items():
        spec = CONTROLLER_TABLES.get(table).spec
        shown = _keys(spec) if keys is None else ", ".join(keys)
        lines.append(f"[controllers.{table}]: {shown}")
    modes = [f"{side} {m.key} ({'|'.join(m.choices)})"
             for side, declared in (("master", getattr(pair, "master_modes", ())),
                                    ("slave", getattr(pair, "slave_modes", ())))
             for m in declared]
    if modes:
        lines.append(f"modes (compiled in, docs/modes.md): {', '.join(modes)}")
    return lines


def _mode_lines(part) -> list[str]:
    """An operator's or environment's modes (none for a robot)."""
    modes = [f"{m.key} ({'|'.join(m.choices)})" for m in getattr(part, "modes", ())]
    return [f"modes (compiled in, docs/modes.md): {', '.join(modes)}"] if modes else []


def parts_text() -> str:
    """Every registered part: its name, one line, the scenario keys that configure it, where
    it is documented and, for a plug-in, the module that registered it."""
    lines = []
    for kind, registry in REGISTRIES.items():
        table = "master], [slave" if kind == "robots" else SELECTORS[kind].split(".")[0]
        lines.append(f"{kind.capitalize()} ({SELECTORS[kind]}):")
        for part in registry:
            lines.append(f"  {part.name:18s} {part.summary}")
            details = (_pair_lines(part) if kind == "controller pairs"
                       else [f"[{table}]: {_keys(part.spec) or '(no keys of its own)'}",
                             *_mode_lines(part)])
            if kind == "controller pairs" and part.name in ND_PAIRS:
                details.append("chain arms: any task dimension (docs/chain-loop.md)")
            if kind == "robots":
                details.append("loop: the paper's closed form (fast)" if part.closed_form
                               else "loop: dimension-generic (bilateral.loop.nd)")
            if part.docs:
                details.append(f"docs: {part.docs}")
            if part.module and not part.module.startswith("bilateral."):
                details.append(f"from: {part.module}")
            lines.extend(f"  {'':18s}   {d}" for d in details)
        lines.append("")
    return "\n".join(lines)
