"""Pieces shared by the baseline controller pairs (model-based, position-position,
position-force, four-channel).

Compiled helpers (no Python objects, fixed-size scratch only):

- :func:`mv` -- row ``i`` of a packed 3x3 matrix times a 3-vector;
- :func:`model_wrench_into` -- the nominal model's task-space inverse dynamics
  ``Mhat_x(q) a + Chat_x(q, qd) v = Y_x(q, qd, v, a) theta`` [N, N, N m];
- :func:`compensated_wrench_into` -- a task wrench ``u`` turned into the arm command under one of
  :data:`COMPENSATIONS`;
- :func:`received_derivatives_into` -- backward-difference velocity and acceleration of a
  position received over the channel (the slave-to-master packet carries only ``x_s`` and
  ``f_e``, so a master that needs ``xd_s`` or ``xdd_s`` differentiates ``x_s``).

Python helpers pack validated parameters into the flat float64 arrays the compiled steps read.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit

from ..errors import ParameterError
from ..robots.planar3r_kernels import N_THETA
from ..robots.task_space_kernels import task_regressor_into
from ..validation import as_array, as_choice, as_matrix3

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

# the master-state slots of the received-position differentiator (see layout.N_MASTER_STATE)
RX_OFFSET = 9
"""``state[9:12]`` previous received ``x_s``, ``[12:15]`` previous velocity estimate,
``[15]`` 0 before the first tick, 1 after."""


# ------------------------------------------------------------------ packing (Python)

def pack_matrix(p: np.ndarray, off: int, name: str, value, *, spd: bool = True) -> np.ndarray:
    """Write a validated 3x3 matrix (scalar, diagonal of 3 or 3x3) row-major at ``p[off:off+9]``."""
    mat = as_matrix3(name, value, spd=spd)
    p[off:off + 9] = mat.ravel()
    return mat


def pack_nonnegative_diagonal(p: np.ndarray, off: int, name: str, value) -> np.ndarray:
    """Write ``diag(value)`` (scalar or 3 values, each >= 0) row-major at ``p[off:off+9]``."""
    arr = np.asarray(value, dtype=object)
    vec = as_array(name, value, ()) * np.ones(3) if arr.ndim == 0 else as_array(name, value, (3,))
    if np.any(vec < 0):
        raise ParameterError(f"{name}: expected values >= 0, got {vec.tolist()}")
    mat = np.diag(vec)
    p[off:off + 9] = mat.ravel()
    return mat


def compensation_code(value) -> int:
    """Index of ``value`` in :data:`COMPENSATIONS` (``ParameterError`` listing them otherwise)."""
    return COMPENSATIONS.index(as_choice("compensation", value, COMPENSATIONS))


def pack_model(p: np.ndarray, off_theta: int, off_kin: int, theta, lengths) -> None:
    """Write the nominal model (base parameters [kg m^2], link lengths [m])."""
    p[off_theta:off_theta + N_THETA] = as_array("theta", theta, (N_THETA,))
    p[off_kin:off_kin + 3] = as_array("lengths", lengths, (3,))


def master_state_with_model(theta, x0=None, xs0=None, xds0=None) -> np.ndarray:
    """Master state at ``t = 0`` for a baseline: ``[0:6]`` the fixed nominal ``theta`` (logged as
    ``theta_*``), ``[6:9]`` ``x_m`` (logged as ``xr_*``), the differentiator slots at rest."""
    from .layout import N_MASTER_STATE

    s = np.zeros(N_MASTER_STATE)
    s[0:N_THETA] = as_array("theta", theta, (N_THETA,))
    if x0 is not None:
        s[6:9] = as_array("x0", x0, (3,))
    if xs0 is not None:
        s[RX_OFFSET:RX_OFFSET + 3] = as_array("xs0", xs0, (3,))
    if xds0 is not None:
        s[RX_OFFSET + 3:RX_OFFSET + 6] = as_array("xds0", xds0, (3,))
    return s


# ------------------------------------------------------------------ compiled

@njit(cache=True)
def mv(p, off, x, i):
    """Row ``i`` of the row-major 3x3 matrix ``p[off:off+9]`` times ``x``."""
    return p[off + 3 * i] * x[0] + p[off + 3 * i + 1] * x[1] + p[off + 3 * i + 2] * x[2]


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
    first tick the stored initial velocity is returned and ``acc = 0``. Updates
    ``state[RX_OFFSET:RX_OFFSET + 7]``.
    """
    o = RX_OFFSET
    first = state[o + 6] == 0.0
    for i in range(3):
        if first:
            vel[i] = state[o + 3 + i]
            acc[i] = 0.0
        else:
            vel[i] = (x[i] - state[o + i]) / dt
            acc[i] = (vel[i] - state[o + 3 + i]) / dt
        state[o + i] = x[i]
        state[o + 3 + i] = vel[i]
    state[o + 6] = 1.0
