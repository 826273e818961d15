"""Writing a resolved scenario as TOML text (``tomllib`` reads TOML but does not write it)."""

from __future__ import annotations

import json


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def dumps_toml(data: dict, prefix: str = "") -> str:
    """Minimal TOML writer for nested dicts of scalars and lists (``None`` values are skipped)."""
    lines, tables = [], []
    for key, value in data.items():
        if value is None:
            continue
        if isinstance(value, dict):
            tables.append((key, value))
        else:
            lines.append(f"{key} = {_toml_value(value)}")
    out = "\n".join(lines)
    for key, value in tables:
        name = f"{prefix}.{key}" if prefix else key
        body = dumps_toml(value, name)
        out += f"\n\n[{name}]\n{body}" if body and not body.startswith("\n\n[") else (
            f"\n\n[{name}]{body}")
    return out.strip("\n") + ("\n" if not prefix else "")
