"""Declared layouts: a tuple of ``(name, width, meaning)`` groups, and the offsets it implies.

Every packed vector of the toolkit (controller inputs and outputs, parameter arrays, trace
columns) is declared this way once; the module-level offsets the compiled kernels read are
generated from the declaration (numba reads module-level ints as compile-time constants, so a
named offset costs nothing).
"""

from __future__ import annotations


def offsets(groups) -> tuple[dict[str, int], int]:
    """``({name: offset}, total width)`` of a layout (a name declared twice keeps its last
    offset: :class:`bilateral.controllers.layout.Layout` rejects that).

    >>> offsets((("x", 3, "pose"), ("f", 3, "force")))
    ({'x': 0, 'f': 3}, 6)
    """
    out, col = {}, 0
    for name, width, _ in groups:
        out[name] = col
        col += width
    return out, col
