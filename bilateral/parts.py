"""Every kind of part and its registry, for listings and the contract tests.

:data:`REGISTRIES` maps each kind of part to its :class:`~bilateral.registry.Registry`;
:func:`parts_text` is what ``bilateral list --parts`` prints.
"""

from __future__ import annotations

from .controllers import CONTROLLER_PAIRS, CONTROLLER_TABLES

REGISTRIES = {
    "controller pairs": CONTROLLER_PAIRS,
}
"""Kind of part -> registry (``controllers.kind`` names a controller pair)."""


def _keys(spec) -> str:
    return ", ".join(f.alias or n for n, f in spec.model_fields.items())


def parts_text() -> str:
    """Every registered part: its name, one line, the scenario keys that select and configure
    it, and where it is documented."""
    lines = []
    lines.append("Controller pairs (controllers.kind):")
    for pair in CONTROLLER_PAIRS:
        lines.append(f"  {pair.name:18s} {pair.summary}")
        for table, keys in pair.reads.items():
            spec = CONTROLLER_TABLES.get(table).spec
            shown = _keys(spec) if keys is None else ", ".join(keys)
            lines.append(f"  {'':18s}   [controllers.{table}]: {shown}")
        if pair.docs:
            lines.append(f"  {'':18s}   docs: {pair.docs}")
        if pair.module and not pair.module.startswith("bilateral."):
            lines.append(f"  {'':18s}   from: {pair.module}")
    return "\n".join(lines) + "\n"
