"""Error messages of scenario validation: one line naming the field, the value and what was
expected, with the nearest valid key for an unknown one."""

from __future__ import annotations

import difflib
import json

from pydantic import BaseModel

from .controllers import ControllersSpec, controllers_model


def model_for(loc, root: type[BaseModel]) -> type[BaseModel] | None:
    """The model that holds the field at ``loc`` (a pydantic error location) under ``root``."""
    model: type[BaseModel] | None = root
    for part in loc:
        if model is None or not isinstance(part, str):
            return None
        field = model.model_fields.get(part) or next(
            (f for f in model.model_fields.values() if f.alias == part), None)
        if field is None:
            return None
        ann = field.annotation
        model = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None
        if model is ControllersSpec:  # the table generated from the registry
            model = controllers_model()
    return model


def format_error(err: dict, root: type[BaseModel]) -> str:
    """One line for a pydantic error: the dotted field path, what was wrong, the value."""
    loc = [p for p in err["loc"] if not (isinstance(p, str) and p.startswith(("function-",
                                                                               "literal[")))]
    path = ".".join(str(p) for p in loc) or "scenario"
    kind = err["type"]
    value = err.get("input")
    if kind == "extra_forbidden":
        parent = model_for(loc[:-1], root)
        valid = []
        if parent is not None:
            valid = [f.alias or n for n, f in parent.model_fields.items()]
        close = difflib.get_close_matches(str(loc[-1]), valid, n=1, cutoff=0.5)
        hint = f" (did you mean {'.'.join(map(str, loc[:-1] + [close[0]]))!r}?)" if close else ""
        return f"{path}: unknown key{hint}; expected one of {', '.join(valid)}"
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
        head = msg.split(": ", 1)[0]
        if loc and head.startswith(f"{path}."):  # the check named the whole path itself
            return msg
        model = model_for(loc, root) if loc else root
        if model is not None and " " not in head and head.split(".")[0] in model.model_fields:
            # a model-level check that names its own field, relative to the model
            return f"{path}.{msg}" if loc else msg
        return f"{path}: {msg}"
    shown = json.dumps(value) if isinstance(value, (int, float, str, list, bool)) else repr(value)
    if len(shown) > 60:
        shown = shown[:57] + "..."
    return f"{path}: {msg[0].lower() + msg[1:]}, got {shown}"
