"""Pieces shared by the controller pairs: parameter groups and their validated values, the
received-position differentiator's state, and compiled helpers.

Parameter groups that several pairs' layouts (each module's ``PARAMS``, a
:class:`~.layout.Layout`) contain, with the values :meth:`~.layout.Layout.pack` takes:

- :data:`IMPEDANCE_GROUPS` (``M_d``, ``B_d``, ``K_d``, ``M_d_inv``), from
  :func:`impedance_values`;
- :data:`MODEL_GROUPS` (``theta``, ``lengths``: the nominal model), from :func:`model_values`.

Compiled helpers (no Python objects, fixed-size scratch only):

- :func:`mv` -- row ``i`` of a packed 3x3 matrix times a 3-vector (:mod:`.vectors`);
- :func:`model_wrench_into` -- the nominal model's task-space inverse dynamics
  ``Mhat_x(q) a + Chat_x(q, qd) v = Y_x(q, qd, v, a) theta`` [N, N, N m];
- :func:`compensated_wrench_into` -- a task wrench ``u`` turned into the arm command under one of
  :data:`COMPENSATIONS`;
- :func:`received_derivatives_into` -- backward-difference velocity and acceleration of a
  position received over the channel (the slave-to-master packet carries only ``x_s`` and
  ``f_e``, so a master that needs ``xd_s`` or ``xdd_s`` differentiates ``x_s``), in the master
  state's slots :data:`RECEIVED`;
- :func:`model_of` -- the nominal model packed in a parameter vector;
- :func:`differences_into` -- a position and a velocity error.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit

from ..errors import ParameterError
from ..modes import Mode
from ..robots.planar3r_kernels import N_THETA
from ..robots.task_space_kernels import task_regressor_into
from ..validation import as_array, as_matrix3
from .layout import MASTER_STATE_LAYOUT, N_MASTER_STATE, with_layouts
from .vectors import mv

__all__ = [
    "COMPENSATIONS", "COMPENSATION_MODE", "IMPEDANCE_GROUPS", "MODEL_GROUPS", "RECEIVED", "compensated_wrench_into",
    "compensation_code", "differences_into", "impedance_values", "master_state_with_model",
    "model_of", "model_values", "model_wrench_into", "mv", "nonnegative_diagonal",
    "received_derivatives_into",
]

Compensation = Literal["none", "coriolis", "inverse-dynamics"]
"""The scenario's choices of :data:`COMPENSATIONS`."""

COMPENSATIONS = ("none", "coriolis", "inverse-dynamics")
"""How a PD-type baseline turns its task wrench ``u`` into the arm command ``f``:

``"none"``
    ``f = u`` (no model).
``"coriolis"``
    ``f = u + Chat_x(q, qd) xd``: the nominal model's velocity terms cancelled; the arm keeps its
    own, configuration-dependent inertia.
``"inverse-dynamics"``
    ``f = Mhat_x(q) M_n^-1 u + Chat_x(q, qd) xd``: with an exact model the arm responds to ``u``
    as the constant inertia ``M_n`` (``M_n xdd = u`` plus the external forces through the true
    ``M_x^-1``).
"""

IMPEDANCE_GROUPS = (
    ("M_d", 9, "target inertia M_d, 3x3 row-major [kg] (rotational axis [kg m^2])"),
    ("B_d", 9, "target damping B_d, 3x3 row-major [N s/m] (rotational axis [N m s/rad])"),
    ("K_d", 9, "target stiffness K_d, 3x3 row-major [N/m] (rotational axis [N m/rad])"),
    ("M_d_inv", 9, "M_d^-1, 3x3 row-major [1/kg]"),
)
"""A target impedance ``M_d xdd + B_d xd + K_d x``, as parameter groups."""

MODEL_GROUPS = (
    ("theta", N_THETA, "the nominal model's base parameters theta [kg m^2]"),
    ("lengths", 3, "the nominal model's link lengths [m]"),
)
"""The nominal model of an arm (for :func:`model_wrench_into`), as parameter groups."""

RECEIVED = MASTER_STATE_LAYOUT.sub("own", "received-position differentiator", (
    ("x", 3, "previous received x_s [m, m, rad]"),
    ("v", 3, "previous velocity estimate of x_s [m/s, m/s, rad/s]"),
    ("started", 1, "0 before the first tick, 1 after [-]"),
))
"""The master-state slots of :func:`received_derivatives_into` (in the state's ``own`` group)."""

_RX_X, _RX_V, _RX_STARTED = RECEIVED.offset["x"], RECEIVED.offset["v"], RECEIVED.offset["started"]


# ------------------------------------------------------------------ values (Python)

def impedance_values(M_d, B_d, K_d) -> dict[str, np.ndarray]:
    """The :data:`IMPEDANCE_GROUPS` of validated targets (each scalar, diagonal of 3 or 3x3,
    symmetric positive definite), ``M_d^-1`` included."""
    md = as_matrix3("M_d", M_d, spd=True)
    return {"M_d": md, "B_d": as_matrix3("B_d", B_d, spd=True),
            "K_d": as_matrix3("K_d", K_d, spd=True), "M_d_inv": np.linalg.inv(md)}


def model_values(theta, lengths) -> dict[str, np.ndarray]:
    """The :data:`MODEL_GROUPS` of a nominal model (base parameters [kg m^2], link lengths
    [m])."""
    return {"theta": as_array("theta", theta, (N_THETA,)),
            "lengths": as_array("lengths", lengths, (3,))}


def nonnegative_diagonal(name: str, value) -> np.ndarray:
    """``diag(value)`` (scalar or 3 values, each >= 0), shape (3, 3)."""
    arr = np.asarray(value, dtype=object)
    vec = as_array(name, value, ()) * np.ones(3) if arr.ndim == 0 else as_array(name, value, (3,))
    if np.any(vec < 0):
        raise ParameterError(f"{name}: expected values >= 0, got {vec.tolist()}")
    return np.diag(vec)


COMPENSATION_MODE = Mode("COMPENSATION", "compensation", COMPENSATIONS,
                         "how the task wrench u becomes the arm command (COMPENSATIONS)")
"""The compensation of a PD-type baseline, a mode of its steps (:mod:`bilateral.modes`): each
step's module sets ``COMPENSATION = UNSET`` and reads ``COMPENSATION``."""


def compensation_code(value) -> int:
    """Index of ``value`` in :data:`COMPENSATIONS` (``ParameterError`` listing them otherwise)."""
    return COMPENSATION_MODE.code(value)


def master_state_with_model(theta, x0=None, xs0=None, xds0=None) -> np.ndarray:
    """Master state at ``t = 0`` for a baseline: ``theta`` the fixed nominal parameters
    [kg m^2] (logged as ``theta_*``), ``xr`` ``x0`` [m] (logged as ``xr_*``), the
    differentiator's slots (:data:`RECEIVED`) at ``xs0`` [m], ``xds0`` [m/s]."""
    s = np.zeros(N_MASTER_STATE)
    s[MASTER_STATE_LAYOUT.slice("theta")] = as_array("theta", theta, (N_THETA,))
    if x0 is not None:
        s[MASTER_STATE_LAYOUT.slice("xr")] = as_array("x0", x0, (3,))
    if xs0 is not None:
        s[RECEIVED.slice("x")] = as_array("xs0", xs0, (3,))
    if xds0 is not None:
        s[RECEIVED.slice("v")] = as_array("xds0", xds0, (3,))
    return s


# ------------------------------------------------------------------ compiled

@njit(cache=True)
def model_wrench_into(q, qd, v, a, theta, kin, out):
    """``out = Mhat_x(q) a + Chat_x(q, qd) v = Y_x(q, qd, v, a) theta`` [N, N, N m].

    Parameters
    ----------
    q, qd : ndarray, shape (3,)
        Joint angles [rad] and velocities [rad/s] of the arm.
    v : ndarray, shape (3,)
        Task velocity multiplying ``Chat_x`` [m/s, m/s, rad/s] (normally the measured ``xd``).
    a : ndarray, shape (3,)
        Task acceleration multiplying ``Mhat_x`` [m/s^2, m/s^2, rad/s^2].
    theta : ndarray, shape (6,)
        Base parameters of the model [kg m^2].
    kin : ndarray, shape (3,)
        Link lengths [m].
    out : ndarray, shape (3,)
        Written with the wrench.
    """
    J = np.empty((3, 3))
    Ji = np.empty((3, 3))
    Jd = np.empty((3, 3))
    qd_r = np.empty(3)
    qdd_r = np.empty(3)
    tmp = np.empty(3)
    yq = np.empty((3, N_THETA))
    Y = np.empty((3, N_THETA))
    task_regressor_into(q, qd, v, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp, yq, Y)
    for i in range(3):
        acc = 0.0
        for k in range(N_THETA):
            acc += Y[i, k] * theta[k]
        out[i] = acc


@njit(cache=True)
def compensated_wrench_into(mode, q, qd, xd, u, p, off_mni, theta, kin, out):
    """The arm command for the task wrench ``u`` under compensation ``mode``.

    ``mode`` indexes :data:`COMPENSATIONS`: 0 ``f = u``; 1 ``f = u + Chat_x xd``;
    2 ``f = Mhat_x M_n^-1 u + Chat_x xd`` with ``M_n^-1`` packed at ``p[off_mni:off_mni+9]``.
    Units: ``u``, ``out`` [N, N, N m]; ``xd`` [m/s, m/s, rad/s].
    """
    a = np.zeros(3)
    if mode == 0:
        for i in range(3):
            out[i] = u[i]
        return
    if mode == 2:
        for i in range(3):
            a[i] = mv(p, off_mni, u, i)
    model_wrench_into(q, qd, xd, a, theta, kin, out)
    if mode == 1:
        for i in range(3):
            out[i] += u[i]


@njit(cache=True)
def received_derivatives_into(state, x, dt, vel, acc):
    """Backward-difference velocity and acceleration of the received position ``x``.

    ``vel = (x_k - x_{k-1}) / dt`` [m/s] (the velocity half a tick ago) and
    ``acc = (vel_k - vel_{k-1}) / dt`` [m/s^2] (the acceleration about one tick ago). On the
    first tick the stored initial velocity is returned and ``acc = 0``. Updates the master
    state's :data:`RECEIVED` slots.
    """
    first = state[_RX_STARTED] == 0.0
    for i in range(3):
        if first:
            vel[i] = state[_RX_V + i]
            acc[i] = 0.0
        else:
            vel[i] = (x[i] - state[_RX_X + i]) / dt
            acc[i] = (vel[i] - state[_RX_V + i]) / dt
        state[_RX_X + i] = x[i]
        state[_RX_V + i] = vel[i]
    state[_RX_STARTED] = 1.0


@njit(cache=True, inline="always")
def model_of(p, off_theta, off_kin):
    """``(theta, lengths)``, views of a nominal model packed in ``p`` as :data:`MODEL_GROUPS`
    at offsets ``off_theta``, ``off_kin`` (the arguments of :func:`model_wrench_into`)."""
    return p[off_theta:off_theta + N_THETA], p[off_kin:off_kin + 3]


@njit(cache=True, inline="always")
def servo_command_into(mode, target, x, target_d, xd, q, qd, p, offsets, u, f):
    """A PD servo of an arm at ``x``, ``xd`` [m, m/s] on ``target``, ``target_d``: the task
    wrench ``u = K_p (target - x) + K_d (target_d - xd) - B xd`` [N, N, N m] into ``u`` and the
    arm command for it under compensation ``mode`` (:func:`compensated_wrench_into`) into
    ``f``. ``offsets = (kp, kd, b, M_n_inv, theta, lengths)`` are the packed matrices' and the
    nominal model's offsets in ``p``; ``b < 0``: no damping term (``u`` without ``- B xd``).
    The position-position pair (both sides) and the position-force slave share it."""
    off_kp, off_kd, off_b, off_mni, off_theta, off_kin = offsets
    e = np.empty(3)
    ed = np.empty(3)
    differences_into(target, x, target_d, xd, e, ed)
    for i in range(3):
        if off_b >= 0:
            u[i] = mv(p, off_kp, e, i) + mv(p, off_kd, ed, i) - mv(p, off_b, xd, i)
        else:
            u[i] = mv(p, off_kp, e, i) + mv(p, off_kd, ed, i)
    theta, kin = model_of(p, off_theta, off_kin)
    compensated_wrench_into(mode, q, qd, xd, u, p, off_mni, theta, kin, f)


@njit(cache=True, inline="always")
def differences_into(a, b, ad, bd, e, ed):
    """``e = a - b`` and ``ed = ad - bd`` (3-vectors): a position and a velocity error."""
    for i in range(3):
        e[i] = a[i] - b[i]
        ed[i] = ad[i] - bd[i]


__doc__ = with_layouts(__doc__, RECEIVED)
