"""Dotted keys (``simulation.dt``) into nested scenario data."""

from __future__ import annotations

from ..errors import ScenarioError


def set_dotted(data: dict, key: str, value) -> None:
    """Set ``data[a][b]... = value`` for the dotted ``key`` ``"a.b..."``, creating tables."""
    parts = key.split(".")
    if not all(parts):
        raise ScenarioError(f"--set {key}: expected a dotted key such as simulation.dt")
    node = data
    for part in parts[:-1]:
        child = node.get(part)
        if child is None:
            child = node[part] = {}
        if not isinstance(child, dict):
            raise ScenarioError(f"--set {key}: {part!r} is a value, not a table")
        node = child
    node[parts[-1]] = value
