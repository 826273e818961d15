"""Planes in the slave's task space and the compiled force of several at once.

A surface is a line of the task plane (a wall seen from above): a point ``p0`` on it [m] (task
coordinates from home) and its unit normal ``n`` pointing out of the surface, into free space.
The slave's contact point is its task position ``(x_0, x_1)`` (the tip of the third link), so

    delta = n . (p0 - x),      delta_dot = -n . xd

and the surface pushes the slave along ``n`` with the law's normal force ``f >= 0``
(:mod:`.laws`); the slave's force on the environment is ``f_e = -sum_i f_i n_i`` (no torque:
the contact is at the tip point, frictionless). Out of contact with every surface ``f_e = 0``.

Parameters are packed as ``[count, surface 0, surface 1, ...]`` with each surface laid out as
:data:`SURFACE_FIELDS`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..layouts import offsets
from .laws import normal_force

SURFACE_FIELDS = (
    ("point", 2, "a point of the surface, task coordinates from home [m]"),
    ("normal", 2, "unit normal out of the surface, into free space"),
    ("law", 1, "law code (bilateral.interaction.contact.laws.LAW_CODES)"),
    ("stiffness", 1, "k [N/m, N/m^n for Hunt-Crossley]"),
    ("damping", 1, "b [N s/m], lam [N s/m^(n+1)] or alpha [s/m]"),
    ("shape", 1, "Hunt-Crossley exponent n [-] or tissue stiffening beta [1/m]; 0 otherwise"),
)
_S, SURFACE_WIDTH = offsets(SURFACE_FIELDS)
S_POINT, S_NORMAL, S_LAW = _S["point"], _S["normal"], _S["law"]
S_STIFFNESS, S_DAMPING, S_SHAPE = _S["stiffness"], _S["damping"], _S["shape"]
MAX_SURFACES = 16
"""Most surfaces one environment may hold (each is evaluated at every RK4 stage)."""


@njit(cache=True, inline="always")
def surfaces_force(t, x, xd, p):
    """``f_e`` [N, N, N m] of the slave on the surfaces packed in ``p`` at task pose ``x`` [m]
    and velocity ``xd`` [m/s] (3-tuples); zero out of contact, never pulling."""
    fx = 0.0
    fy = 0.0
    for i in range(int(p[0])):
        o = 1 + i * SURFACE_WIDTH
        nx, ny = p[o + S_NORMAL], p[o + S_NORMAL + 1]
        delta = nx * (p[o + S_POINT] - x[0]) + ny * (p[o + S_POINT + 1] - x[1])
        if delta > 0.0:
            f = normal_force(int(p[o + S_LAW]), delta, -(nx * xd[0] + ny * xd[1]),
                             p[o + S_STIFFNESS], p[o + S_DAMPING], p[o + S_SHAPE])
            fx -= f * nx
            fy -= f * ny
    return fx, fy, 0.0


def unpack(p: np.ndarray) -> list[dict]:
    """The surfaces of a packed parameter array as dicts (``point``, ``normal`` as arrays,
    ``law`` as int, ``stiffness``, ``damping``, ``shape`` as floats)."""
    out = []
    for i in range(int(p[0])):
        s = p[1 + i * SURFACE_WIDTH:1 + (i + 1) * SURFACE_WIDTH]
        out.append({"point": s[S_POINT:S_POINT + 2].copy(), "normal": s[S_NORMAL:S_NORMAL + 2].copy(),
                    "law": int(s[S_LAW]), "stiffness": float(s[S_STIFFNESS]),
                    "damping": float(s[S_DAMPING]), "shape": float(s[S_SHAPE])})
    return out


def penetrations(p: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Penetration ``delta`` [m] of task positions ``x``, shape (n, >= 2), into each surface of
    ``p``: shape (n, count); negative out of contact."""
    x = np.asarray(x, dtype=float)
    cols = [s["normal"][0] * (s["point"][0] - x[:, 0]) + s["normal"][1] * (s["point"][1] - x[:, 1])
            for s in unpack(p)]
    return np.column_stack(cols) if cols else np.zeros((len(x), 0))
