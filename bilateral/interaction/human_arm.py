"""A human arm as the operator (``operator.kind = "human-arm"``): an impedance that tracks an
intended motion, after Hogan.

The hand holds the master's handle; its muscles act as a spring and damper about an intended
(virtual) trajectory ``x_d(t)``, with the feed-forward that moves the hand's own mass along it
(N. Hogan, "Impedance control: an approach to manipulation", ASME J. Dyn. Syst. Meas. Control
107, 1985; "Controlling impedance at the man/machine interface", ICRA 1989):

    f_h = M_h xdd_d(t) + B_h (xd_d(t) - xd_m) + K_h (x_d(t) - x_m)

per task axis. ``drive(t)`` is the part that depends on time alone,
``u(t) = M_h xdd_d + B_h xd_d + K_h x_d``, and ``force`` subtracts ``B_h xd_m + K_h x_m``. The
hand's inertial load on the handle, ``-M_h xdd_m``, needs the master's acceleration, which an
operator's kernel does not receive: it is left out (the master's inertia does not include the
hand's). The intended motion is either

- minimum-jerk reaches (T. Flash, N. Hogan, "The coordination of arm movements", J. Neurosci.
  5(7), 1985) from home through ``targets`` in turn, each lasting ``reach_time`` and followed by
  ``dwell``: ``x_d = x_0 + (x_1 - x_0)(10 s^3 - 15 s^4 + 6 s^5)``, ``s = (t - t_0) / T``;
- or a recorded path, ``path = "file.csv"`` (columns ``t, x, y`` and optionally ``phi``, task
  coordinates from home [s, m, m, rad]), interpolated linearly, its velocity and acceleration
  by central differences at the samples, interpolated the same way; held after its last row.

Parameters are packed as :data:`PARAMS` followed by the motion's table. Which motion it is, is
the operator's mode ``MOTION`` (:data:`MOTION_MODE`: ``reaches``, ``path``), compiled into its
drive (:mod:`bilateral.modes`), never packed: each motion is its own specialisation of the loop.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numba import njit
from pydantic import field_validator

from ..layouts import offsets
from ..modes import UNSET, Mode
from ..specs import VectorOrScalar, nonnegative3, vec3_or_scalar
from .csv_table import read_table
from .registry import Operator, OperatorSpec, register_operator

PARAMS = (
    ("stiffness", 3, "K_h per axis [N/m, N/m, N m/rad]"),
    ("damping", 3, "B_h per axis [N s/m, N s/m, N m s/rad]"),
    ("mass", 3, "M_h per axis [kg, kg, kg m^2]"),
    ("count", 1, "reaches: targets; path: samples"),
    ("reach_time", 1, "duration of one reach [s]"),
    ("dwell", 1, "hold after each reach [s]"),
)
_P, N_PARAMS = offsets(PARAMS)
P_K, P_B, P_M = _P["stiffness"], _P["damping"], _P["mass"]
P_COUNT, P_T, P_DWELL = _P["count"], _P["reach_time"], _P["dwell"]

MOTION_MODE = Mode("MOTION", "operator.path", ("reaches", "path"),
                   "the intended motion: minimum-jerk reaches through the targets (no path), "
                   "or the recorded path")
MOTION = UNSET
"""The drive's mode (a template's value; :meth:`Operator.kernels` binds it)."""


class HumanArmSpec(OperatorSpec):
    """``[operator]`` with ``kind = "human-arm"`` (module doc). ``stiffness`` K_h, ``damping``
    B_h, ``mass`` M_h: one value or one per task axis, >= 0; ``targets``: list of ``[x, y]`` or
    ``[x, y, phi]`` task poses from home [m, m, rad]; ``reach_time`` [s] > 0; ``dwell`` [s] >=
    0; ``path``: a CSV file of the intended motion (replaces ``targets``; relative to the
    working folder)."""

    kind: Literal["human-arm"] = "human-arm"
    stiffness: VectorOrScalar = [300.0, 300.0, 3.0]
    damping: VectorOrScalar = [15.0, 15.0, 0.15]
    mass: VectorOrScalar = [1.5, 1.5, 0.0]
    targets: list[list[float]] = [[0.05, 0.0], [0.0, 0.0]]
    reach_time: float = 1.0
    dwell: float = 0.5
    path: str = ""

    _vec = field_validator("damping", "mass")(
        classmethod(lambda cls, v: nonnegative3(vec3_or_scalar(v))))

    @field_validator("stiffness")
    @classmethod
    def _stiff(cls, v):
        vec3_or_scalar(v)
        if np.any(np.asarray(v, float) <= 0):
            raise ValueError(f"expected values > 0 (the arm holds the handle), got {v}")
        return v

    @field_validator("targets")
    @classmethod
    def _targets(cls, v):
        if not 1 <= len(v) <= 1000:
            raise ValueError(f"expected 1 to 1000 targets, got {len(v)}")
        for i, t in enumerate(v):
            if len(t) not in (2, 3) or not all(math.isfinite(c) for c in t):
                raise ValueError(f"expected each target as [x, y] or [x, y, phi] of finite "
                                 f"numbers, got {t} at {i}")
        return v

    @field_validator("reach_time")
    @classmethod
    def _reach(cls, v):
        if not math.isfinite(v) or v <= 0:
            raise ValueError(f"expected a finite duration > 0 [s], got {v}")
        return v

    @field_validator("dwell")
    @classmethod
    def _dwell(cls, v):
        if not math.isfinite(v) or v < 0:
            raise ValueError(f"expected a finite duration >= 0 [s], got {v}")
        return v


def read_path(path: str) -> np.ndarray:
    """The rows ``(t, x, y, phi)`` of a recorded path, shape (n, 4), checked
    (:func:`~.csv_table.read_table`: errors name ``operator.path``, the file and the line)."""
    return read_table(path, "operator.path", (("t", "x", "y"), ("t", "x", "y", "phi")))


def _derivatives(t, x):
    """Central differences (one-sided at the ends) of samples ``x`` at times ``t``."""
    return np.gradient(x, t, axis=0)


def build_human_arm(scenario) -> np.ndarray:
    """The operator's packed parameters (module doc)."""
    o = scenario.operator
    head = np.zeros(N_PARAMS)
    head[P_K:P_K + 3] = np.broadcast_to(np.asarray(o.stiffness, float), 3)
    head[P_B:P_B + 3] = np.broadcast_to(np.asarray(o.damping, float), 3)
    head[P_M:P_M + 3] = np.broadcast_to(np.asarray(o.mass, float), 3)
    head[P_T], head[P_DWELL] = o.reach_time, o.dwell
    if o.path:
        rows = read_path(o.path)
        t, x = rows[:, 0], rows[:, 1:4]
        v = _derivatives(t, x)
        a = _derivatives(t, v)
        head[P_COUNT] = len(t)
        return np.concatenate([head, t, x.ravel(), v.ravel(), a.ravel()])
    targets = np.zeros((len(o.targets), 3))
    for i, tg in enumerate(o.targets):
        targets[i, :len(tg)] = tg
    head[P_COUNT] = len(targets)
    return np.concatenate([head, targets.ravel()])


def human_arm_modes(scenario) -> dict[str, int]:
    """The operator's mode: ``MOTION`` 1 (path) when ``operator.path`` is given, else 0."""
    return {MOTION_MODE.name: MOTION_MODE.choices.index("path" if scenario.operator.path
                                                        else "reaches")}


@njit(cache=True, inline="always")
def _min_jerk(a, b, s, T):
    """Position, velocity and acceleration of a minimum-jerk reach from ``a`` to ``b`` at phase
    ``s`` in [0, 1] of a reach lasting ``T``."""
    d = b - a
    s2 = s * s
    return (a + d * s2 * s * (10.0 - 15.0 * s + 6.0 * s2),
            d * 30.0 * s2 * (1.0 - 2.0 * s + s2) / T,
            d * 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2) / (T * T))


@njit(cache=True)
def reach_motion(t, p):
    """``(x_d, xd_d, xdd_d)`` of the minimum-jerk reaches at time ``t`` [s], each a 3-tuple
    [m, m, rad] (and their rates)."""
    n = int(p[P_COUNT])
    o = N_PARAMS
    T, D = p[P_T], p[P_DWELL]
    k = int(t // (T + D)) if t > 0.0 else 0
    if k >= n:
        last = o + 3 * (n - 1)
        return ((p[last], p[last + 1], p[last + 2]), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    s = min(1.0, max(0.0, (t - k * (T + D)) / T))
    b = o + 3 * k
    a0 = p[b - 3] if k > 0 else 0.0
    a1 = p[b - 2] if k > 0 else 0.0
    a2 = p[b - 1] if k > 0 else 0.0
    x0, v0, c0 = _min_jerk(a0, p[b], s, T)
    x1, v1, c1 = _min_jerk(a1, p[b + 1], s, T)
    x2, v2, c2 = _min_jerk(a2, p[b + 2], s, T)
    return (x0, x1, x2), (v0, v1, v2), (c0, c1, c2)


@njit(cache=True)
def recorded_motion(t, p):
    """``(x_d, xd_d, xdd_d)`` of the recorded path at time ``t`` [s], each a 3-tuple."""
    n = int(p[P_COUNT])
    o = N_PARAMS
    ts = p[o:o + n]
    xs, vs, acs = o + n, o + 4 * n, o + 7 * n
    if t <= ts[0] or t >= ts[n - 1]:
        i = 0 if t <= ts[0] else n - 1
        return ((p[xs + 3 * i], p[xs + 3 * i + 1], p[xs + 3 * i + 2]),
                (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    i = np.searchsorted(ts, t, side="right") - 1
    w = (t - ts[i]) / (ts[i + 1] - ts[i])
    j, k = 3 * i, 3 * (i + 1)
    return ((p[xs + j] + w * (p[xs + k] - p[xs + j]),
             p[xs + j + 1] + w * (p[xs + k + 1] - p[xs + j + 1]),
             p[xs + j + 2] + w * (p[xs + k + 2] - p[xs + j + 2])),
            (p[vs + j] + w * (p[vs + k] - p[vs + j]),
             p[vs + j + 1] + w * (p[vs + k + 1] - p[vs + j + 1]),
             p[vs + j + 2] + w * (p[vs + k + 2] - p[vs + j + 2])),
            (p[acs + j] + w * (p[acs + k] - p[acs + j]),
             p[acs + j + 1] + w * (p[acs + k + 1] - p[acs + j + 1]),
             p[acs + j + 2] + w * (p[acs + k + 2] - p[acs + j + 2])))


def intended(t: float, p: np.ndarray, motion: int) -> tuple:
    """``(x_d, xd_d, xdd_d)`` at time ``t`` [s] of the packed parameters ``p`` whose motion has
    the code ``motion`` (:data:`MOTION_MODE`; :func:`human_arm_modes`), each a 3-tuple."""
    return (recorded_motion if motion == 1 else reach_motion)(t, p)


@njit(cache=True, inline="always")
def human_arm_drive(t, p):
    """``u(t) = M_h xdd_d + B_h xd_d + K_h x_d`` [N, N, N m] of the motion ``MOTION``."""
    if MOTION == UNSET:
        raise ValueError("human_arm_drive is a template: bind its mode MOTION "
                         "(bilateral.interaction.Operator.kernels)")
    if MOTION == 0:
        x, v, a = reach_motion(t, p)
    else:
        x, v, a = recorded_motion(t, p)
    return (p[P_M] * a[0] + p[P_B] * v[0] + p[P_K] * x[0],
            p[P_M + 1] * a[1] + p[P_B + 1] * v[1] + p[P_K + 1] * x[1],
            p[P_M + 2] * a[2] + p[P_B + 2] * v[2] + p[P_K + 2] * x[2])


@njit(cache=True, inline="always")
def human_arm_force(u, x, xd, p):
    """``f_h = u - B_h xd_m - K_h x_m`` [N, N, N m]."""
    return (u[0] - p[P_B] * xd[0] - p[P_K] * x[0],
            u[1] - p[P_B + 1] * xd[1] - p[P_K + 1] * x[1],
            u[2] - p[P_B + 2] * xd[2] - p[P_K + 2] * x[2])


HUMAN_ARM = register_operator(Operator(
    name="human-arm", summary="a human arm's impedance (mass, damping, stiffness) tracking "
                              "minimum-jerk reaches or a recorded path",
    spec=HumanArmSpec, build=build_human_arm, drive=human_arm_drive, force=human_arm_force,
    docs="docs/operators.md", module=__name__, modes=(MOTION_MODE,), modes_of=human_arm_modes))
