"""Loading parts defined outside the package (controller pairs and, later, other kinds).

A plug-in is a Python module that registers its parts when it is imported (for example
``register_controller_pair(...)`` at its end). :func:`load_plugin` imports one from a file
path or a dotted module name; :func:`load_plugins` loads every plug-in a user named: the
``BILATERAL_PLUGINS`` environment variable (entries separated by ``os.pathsep``), the
``bilateral.plugins`` entry-point group of installed packages, and the CLI's ``--plugin``.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import sys
import warnings
from importlib.metadata import entry_points
from pathlib import Path

from .errors import BilateralWarning, ParameterError

ENV_VAR = "BILATERAL_PLUGINS"
ENTRY_POINT_GROUP = "bilateral.plugins"
_LOADED: dict[str, object] = {}


def load_plugin(name_or_path: str):
    """Import the plug-in ``name_or_path`` (a ``.py`` file or a module name) once; returns the
    module.

    Raises
    ------
    ParameterError
        The file does not exist, the module cannot be found, or importing it failed (the
        message names the plug-in and the error).
    """
    key = str(name_or_path).strip()
    if not key:
        raise ParameterError("--plugin: expected a .py file or an importable module name, got "
                             "an empty string")
    path = Path(key)
    is_file = key.endswith(".py") or os.sep in key or "/" in key
    if is_file and path.is_file():
        key = str(path.resolve())  # one plug-in, however its path is spelled
    if key in _LOADED:
        return _LOADED[key]
    before = _registry_versions()
    try:
        if is_file:
            if not path.is_file():
                raise ParameterError(f"--plugin: file {key!r} does not exist; expected a .py "
                                     "file or an importable module name")
            resolved = path.resolve()
            digest = hashlib.sha1(str(resolved).encode()).hexdigest()[:8]
            modname = f"bilateral_plugin_{resolved.stem}_{digest}"
            spec = importlib.util.spec_from_file_location(modname, resolved)
            module = importlib.util.module_from_spec(spec)
            sys.modules[modname] = module  # numba's cache and pickling find it by name
            try:
                spec.loader.exec_module(module)
            except BaseException:
                sys.modules.pop(modname, None)
                raise
        else:
            module = importlib.import_module(key)
    except ParameterError as exc:
        if str(exc).startswith("--plugin:"):
            raise
        raise ParameterError(f"--plugin: importing {key!r} failed: {exc}") from None
    except ModuleNotFoundError as exc:
        if exc.name and (exc.name == key or key.startswith(exc.name + ".")):
            raise ParameterError(f"--plugin: no module named {key!r}; expected a .py file or "
                                 "an importable module name") from None
        raise ParameterError(f"--plugin: importing {key!r} failed: {exc}") from None
    except Exception as exc:  # the plug-in's own error, named with the plug-in
        raise ParameterError(f"--plugin: importing {key!r} failed: "
                             f"{type(exc).__name__}: {exc}") from None
    _LOADED[key] = module
    if _registry_versions() == before:
        warnings.warn(f"--plugin: {key!r} registered no part (a plug-in calls register_... "
                      "when it is imported)", BilateralWarning, stacklevel=2)
    return module


def _registry_versions() -> tuple:
    from .parts import REGISTRIES

    return tuple(r.version for r in REGISTRIES.values())


def named_plugins(extra=()) -> list[str]:
    """Plug-ins named by ``BILATERAL_PLUGINS`` and then ``extra``, in that order."""
    names = [p for p in os.environ.get(ENV_VAR, "").split(os.pathsep) if p.strip()]
    return names + list(extra)  # an empty --plugin is an error, not nothing


def load_plugins(extra=()) -> list:
    """Load the entry-point plug-ins of installed packages, then :func:`named_plugins`."""
    modules = []
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        try:
            modules.append(ep.load())
        except Exception as exc:
            raise ParameterError(f"plug-in {ep.name!r} ({ep.value}, entry point "
                                 f"{ENTRY_POINT_GROUP}): importing failed: "
                                 f"{type(exc).__name__}: {exc}") from None
    modules.extend(load_plugin(p) for p in named_plugins(extra))
    return modules
