"""Reading scenarios: built-in names and TOML files, ``key=value`` overrides, validation."""

from __future__ import annotations

import difflib
import tomllib
from importlib import resources
from pathlib import Path

from ..errors import ScenarioError
from .dotted import set_dotted
from .model import Scenario, validate_scenario


def builtin_names() -> list[str]:
    """Names of the scenarios shipped with the package."""
    files = resources.files("bilateral.scenarios")
    return sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".toml"))


def read_source(name_or_path) -> tuple[dict, str]:
    path = Path(str(name_or_path))
    text_arg = str(name_or_path)
    looks_like_path = (path.suffix == ".toml" or "/" in text_arg or "\\" in text_arg
                       or isinstance(name_or_path, Path))
    if looks_like_path or (text_arg not in builtin_names() and path.exists()):
        if path.is_dir():
            raise ScenarioError(f"scenario: {text_arg!r} is a folder; expected a TOML file or "
                                f"one of {', '.join(builtin_names())}")
        if not path.is_file():
            raise ScenarioError(f"scenario: file {text_arg!r} does not exist; expected a TOML "
                                f"file or one of {', '.join(builtin_names())}")
        try:
            # utf-8-sig: a byte order mark, as some editors write, is skipped (tomllib rejects it)
            text = path.read_text(encoding="utf-8-sig")
        except UnicodeDecodeError as exc:
            raise ScenarioError(f"scenario: {text_arg!r} is not UTF-8 text (byte {exc.start}); "
                                "expected a TOML file") from None
        default_name = path.stem
    else:
        names = builtin_names()
        if str(name_or_path) not in names:
            close = difflib.get_close_matches(str(name_or_path), names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ScenarioError(f"scenario: unknown name {str(name_or_path)!r}{hint}; expected a "
                                f"TOML file or one of {', '.join(names)}")
        text = (resources.files("bilateral.scenarios") / f"{name_or_path}.toml").read_text(
            encoding="utf-8")
        default_name = str(name_or_path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"scenario: TOML syntax error in {str(name_or_path)!r}: {exc}") from None
    data.setdefault("name", default_name)
    return data, default_name


def parse_override_value(text: str):
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_overrides(items) -> dict:
    """``["a.b=1", ...]`` (or a dict) as a dict of dotted keys to values."""
    if items is None:
        return {}
    if isinstance(items, dict):
        return dict(items)
    out = {}
    for item in items:
        if "=" not in item:
            raise ScenarioError(f"--set {item}: expected key=value, for example simulation.dt=1e-4")
        key, text = item.split("=", 1)
        out[key.strip()] = parse_override_value(text.strip())
    return out


def load_scenario(name_or_path, overrides=None) -> Scenario:
    """Load a built-in scenario by name or a TOML file, apply overrides, validate.

    Parameters
    ----------
    name_or_path : str or Path
        A built-in name (``bilateral.scenario.builtin_names()``) or a ``.toml`` file.
    overrides : dict or list of str, optional
        Dotted keys to values (``{"simulation.dt": 1e-4}``) or ``["simulation.dt=1e-4"]``.

    Raises
    ------
    ScenarioError
        Unknown name, missing file, TOML syntax error, unknown key, wrong type or value.
    """
    data, _ = read_source(name_or_path)
    for key, value in parse_overrides(overrides).items():
        set_dotted(data, key, value)
    return validate_scenario(data)
