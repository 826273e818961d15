"""Compile a copy of a function with some of its global names bound to other objects.

numba resolves a function's globals when it compiles it, so a copy of the loop whose global
``master_step`` names one controller's step compiles into a loop for that controller alone: no
dispatch, no cost for the parts a scenario does not use, and one cached specialisation per
combination of parts.
"""

from __future__ import annotations

import types


def respecialise(func, name: str, **rebind):
    """A copy of the Python function ``func`` named ``name``, whose global names in ``rebind``
    refer to other objects.

    ``func`` may be a numba dispatcher (its ``py_func`` is copied). The copy caches under its
    own name, beside the file that defines ``func``: ``name`` must therefore identify the
    combination of parts (and, for parts defined outside the package, their source).
    """
    func = getattr(func, "py_func", func)
    scope = dict(func.__globals__)
    scope.update(rebind)
    out = types.FunctionType(func.__code__, scope, name, func.__defaults__, func.__closure__)
    out.__qualname__ = name
    out.__module__ = func.__module__
    out.__doc__ = func.__doc__
    return out
