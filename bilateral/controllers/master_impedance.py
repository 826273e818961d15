"""The master's (adaptive) impedance controller, the paper's eq. (4).

Target impedance (eq. 2)::

    M_dm xdd_m + B_dm xd_m + K_dm (x_m - x_s) = f_h - f_e

Commanded acceleration (eq. 3) and control (eq. 4)::

    a_m = M_dm^-1 (f_h - f_e - B_dm xd_m - K_dm (x_m - x_s))
    f_m = Mhat_m a_m + Chat_m xd_m - f_h = Y_x(q, qd, xd_m, a_m) theta_hat - f_h

``adaptation`` selects how ``theta_hat`` moves:

``"off"``
    ``theta_hat`` stays at its initial value (the nominal model).
``"paper"``
    The printed law ``theta_tilde_dot = -Gamma^-1 Y^T r_m`` with ``theta_tilde = theta_hat -
    theta`` and ``r_m = xd_m + lambda x_m`` (see the paper notes for why its proof needs
    ``M_dm M_m^-1 = I``).
``"reference"``
    A reference-model (Slotine-Li) law whose proof holds as derived: the target impedance is
    integrated as a reference ``x_r`` driven by the measured forces,
    ``M_dm xdd_r + B_dm xd_r + K_dm (x_r - x_s) = f_h - f_e``, and tracked with
    ``v = xd_r - Lambda_r (x_m - x_r)``, ``s = xd_m - v``,
    ``f_m = Y_x(q, qd, v, vdot) theta_hat - K_D s - f_h``,
    ``theta_hat_dot = -Gamma^-1 Y_x^T s``. With ``V = s^T M_m s / 2 + theta_tilde^T Gamma
    theta_tilde / 2``, ``Vdot = -s^T K_D s``: ``s -> 0`` and ``x_m -> x_r``.

Optionally ``theta_hat`` is projected onto the box ``[theta_min, theta_max]`` after each update.
The laws are integrated by forward Euler at the control rate.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit
from pydantic import field_validator
from typing import Literal, Union

from ..specs import Matrix, Spec, finite, spd

from ..errors import ParameterError
from ..robots.planar3r_kernels import N_THETA, arm_trig
from ..robots.task_space_kernels import task_regressor_trig
from ..validation import as_array, as_choice, as_matrix3

ADAPTATIONS = ("off", "paper", "reference")

# packed layout
_MD, _BD, _KD, _MDI = 0, 9, 18, 27
_MODE, _PROJ = 36, 37
_GI = 38
_LAM, _LR, _KDD = 74, 83, 92
_TMIN, _TMAX = 101, 107
_KIN = 113
N_PARAMS = 116


def _gamma_matrix(value) -> np.ndarray:
    arr = np.asarray(value, dtype=object)
    if arr.ndim == 0:
        g = float(as_array("gamma", value, ())) * np.eye(N_THETA)
    elif arr.ndim == 1:
        g = np.diag(as_array("gamma", value, (N_THETA,)))
    else:
        g = as_array("gamma", value, (N_THETA, N_THETA))
    if not np.allclose(g, g.T) or np.linalg.eigvalsh(0.5 * (g + g.T)).min() <= 0:
        raise ParameterError("gamma: expected a symmetric positive definite 6x6 matrix "
                             f"(scalar, diagonal of 6 or 6x6), got eigenvalues "
                             f"{np.round(np.linalg.eigvals(g).real, 6).tolist()}")
    return 0.5 * (g + g.T)


@dataclass(frozen=True)
class MasterImpedance:
    """Parameters of the master's impedance controller.

    Parameters
    ----------
    M_d, B_d, K_d : float, array-like (3,) or (3, 3)
        Target inertia [kg], damping [N s/m], stiffness [N/m] (rotational axis in the
        matching rotational units); symmetric positive definite.
    adaptation : {"off", "paper", "reference"}
        Adaptation law (see the module doc).
    gamma : float, array-like (6,) or (6, 6)
        ``Gamma`` of ``theta_tilde^T Gamma theta_tilde`` [1/(kg^2 m^4) scale]; the update
        uses ``Gamma^-1``. Symmetric positive definite.
    theta0 : array-like, shape (6,)
        Initial estimate of the base parameters [kg m^2] (normally the nominal model's).
    lam : float, array-like (3,) or (3, 3)
        ``lambda`` of ``r_m = xd_m + lambda x_m`` [1/s] (the paper's, shared with the operator).
    lambda_r : float, array-like (3,) or (3, 3)
        ``Lambda_r`` of the reference law [1/s].
    k_d : float, array-like (3,) or (3, 3)
        ``K_D`` of the reference law [N s/m].
    projection : bool
        Keep ``theta_hat`` in ``[theta_min, theta_max]``.
    theta_min, theta_max : array-like, shape (6,)
        Projection box [kg m^2]; default ``0.1 theta0`` and ``10 theta0``.
    lengths : array-like, shape (3,)
        Link lengths used for the Jacobian [m].
    """

    M_d: object
    B_d: object
    K_d: object
    theta0: object
    lengths: object
    adaptation: str = "paper"
    gamma: object = 1.0
    lam: object = 1.0
    lambda_r: object = 10.0
    k_d: object = 10.0
    projection: bool = True
    theta_min: object = None
    theta_max: object = None
    packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        p = np.zeros(N_PARAMS)
        md = as_matrix3("M_d", self.M_d, spd=True)
        p[_MD:_MD + 9] = md.ravel()
        p[_BD:_BD + 9] = as_matrix3("B_d", self.B_d, spd=True).ravel()
        p[_KD:_KD + 9] = as_matrix3("K_d", self.K_d, spd=True).ravel()
        p[_MDI:_MDI + 9] = np.linalg.inv(md).ravel()
        p[_MODE] = ADAPTATIONS.index(as_choice("adaptation", self.adaptation, ADAPTATIONS))
        p[_PROJ] = 1.0 if bool(self.projection) else 0.0
        p[_GI:_GI + 36] = np.linalg.inv(_gamma_matrix(self.gamma)).ravel()
        p[_LAM:_LAM + 9] = as_matrix3("lambda", self.lam, spd=True).ravel()
        p[_LR:_LR + 9] = as_matrix3("lambda_r", self.lambda_r, spd=True).ravel()
        p[_KDD:_KDD + 9] = as_matrix3("k_d", self.k_d, spd=True).ravel()
        theta0 = as_array("theta0", self.theta0, (N_THETA,))
        lo = 0.1 * theta0 if self.theta_min is None else as_array("theta_min", self.theta_min,
                                                                  (N_THETA,))
        hi = 10.0 * theta0 if self.theta_max is None else as_array("theta_max", self.theta_max,
                                                                   (N_THETA,))
        if np.any(lo > hi):
            raise ParameterError(f"theta_min: expected theta_min <= theta_max, got "
                                 f"{lo.tolist()} and {hi.tolist()}")
        p[_TMIN:_TMIN + 6] = lo
        p[_TMAX:_TMAX + 6] = hi
        p[_KIN:_KIN + 3] = as_array("lengths", self.lengths, (3,))
        object.__setattr__(self, "packed", p)

    def initial_state(self, x0) -> np.ndarray:
        """Controller state at ``t = 0``: ``theta_hat = theta0``, ``x_r = x0``, ``xd_r = 0``."""
        from .layout import N_MASTER_STATE

        s = np.zeros(N_MASTER_STATE)
        s[0:6] = as_array("theta0", self.theta0, (N_THETA,))
        s[6:9] = x0
        return s


@njit(cache=True, inline="always")
def _mv(p, off, x, i):
    return p[off + 3 * i] * x[0] + p[off + 3 * i + 1] * x[1] + p[off + 3 * i + 2] * x[2]


@njit(cache=True, inline="always")
def impedance_acceleration(p, xd, x_rel, force):
    """``M_d^-1 (force - B_d xd - K_d x_rel)`` with the packed master parameters, as a tuple.

    ``xd``, ``x_rel``, ``force`` are arrays or 3-tuples; allocates nothing.
    """
    t0 = force[0] - _mv(p, _BD, xd, 0) - _mv(p, _KD, x_rel, 0)
    t1 = force[1] - _mv(p, _BD, xd, 1) - _mv(p, _KD, x_rel, 1)
    t2 = force[2] - _mv(p, _BD, xd, 2) - _mv(p, _KD, x_rel, 2)
    tmp = (t0, t1, t2)
    return _mv(p, _MDI, tmp, 0), _mv(p, _MDI, tmp, 1), _mv(p, _MDI, tmp, 2)


@njit(cache=True)
def impedance_acceleration_into(p, xd, x_rel, force, out):
    """``out = M_d^-1 (force - B_d xd - K_d x_rel)`` with the packed master parameters."""
    a0, a1, a2 = impedance_acceleration(p, xd, x_rel, force)
    out[0] = a0
    out[1] = a1
    out[2] = a2


@njit(cache=True, inline="always")
def _vec3(a, off):
    return a[off], a[off + 1], a[off + 2]


@njit(cache=True, inline="always")
def _y_dot(Y, t):
    """``Y @ t`` for an 18-tuple ``Y`` (shape (3, 6), row-major) and a 6-vector ``t``."""
    return (Y[0] * t[0] + Y[1] * t[1] + Y[2] * t[2] + Y[3] * t[3] + Y[4] * t[4] + Y[5] * t[5],
            Y[6] * t[0] + Y[7] * t[1] + Y[8] * t[2] + Y[9] * t[3] + Y[10] * t[4]
            + Y[11] * t[5],
            Y[12] * t[0] + Y[13] * t[1] + Y[14] * t[2] + Y[15] * t[3] + Y[16] * t[4]
            + Y[17] * t[5])


@njit(cache=True, inline="always")
def _dot6(p, off, g):
    """``p[off:off + 6] @ g`` for a 6-tuple ``g``."""
    return (p[off] * g[0] + p[off + 1] * g[1] + p[off + 2] * g[2] + p[off + 3] * g[3]
            + p[off + 4] * g[4] + p[off + 5] * g[5])


@njit(cache=True)
def master_impedance_step(t, state, inputs, p, dt, out):
    """One control tick of the master: writes ``f_m``, ``a_m`` into ``out``, updates ``state``.

    ``state``: ``[0:6] theta_hat``, ``[6:9] x_r`` [m], ``[9:12] xd_r`` [m/s].
    Allocation-free: every intermediate is a float or a tuple.
    """
    master_impedance_step_trig(t, state, inputs, p, dt, out,
                               arm_trig(inputs[6], inputs[7], inputs[8]))


@njit(cache=True)
def master_impedance_step_trig(t, state, inputs, p, dt, out, trig):
    """:func:`master_impedance_step` given ``trig = arm_trig(q_m)`` (the simulator has it from
    its measurement); bit-identical."""
    x = _vec3(inputs, 0)
    xd = _vec3(inputs, 3)
    qd = _vec3(inputs, 9)
    fh = _vec3(inputs, 12)
    xs = _vec3(inputs, 15)
    fe = _vec3(inputs, 18)
    kin = _vec3(p, _KIN)
    mode = int(p[_MODE])
    theta = (state[0], state[1], state[2], state[3], state[4], state[5])
    xr = _vec3(state, 6)
    xdr = _vec3(state, 9)
    force = (fh[0] - fe[0], fh[1] - fe[1], fh[2] - fe[2])
    if mode == 2:
        rel = (xr[0] - xs[0], xr[1] - xs[1], xr[2] - xs[2])
        xddr = impedance_acceleration(p, xdr, rel, force)
        e = (x[0] - xr[0], x[1] - xr[1], x[2] - xr[2])
        ed = (xd[0] - xdr[0], xd[1] - xdr[1], xd[2] - xdr[2])
        v = (xdr[0] - _mv(p, _LR, e, 0), xdr[1] - _mv(p, _LR, e, 1),
             xdr[2] - _mv(p, _LR, e, 2))
        a = (xddr[0] - _mv(p, _LR, ed, 0), xddr[1] - _mv(p, _LR, ed, 1),
             xddr[2] - _mv(p, _LR, ed, 2))
        Y = task_regressor_trig(trig, qd[0], qd[1], qd[2], v[0], v[1], v[2], a[0], a[1], a[2],
                                kin)
        drive = (xd[0] - v[0], xd[1] - v[1], xd[2] - v[2])
        yt = _y_dot(Y, theta)
        f = (yt[0] - _mv(p, _KDD, drive, 0) - fh[0], yt[1] - _mv(p, _KDD, drive, 1) - fh[1],
             yt[2] - _mv(p, _KDD, drive, 2) - fh[2])
        # reference model: semi-implicit Euler
        nxdr = (xdr[0] + dt * xddr[0], xdr[1] + dt * xddr[1], xdr[2] + dt * xddr[2])
        nxr = (xr[0] + dt * nxdr[0], xr[1] + dt * nxdr[1], xr[2] + dt * nxdr[2])
    else:
        rel = (x[0] - xs[0], x[1] - xs[1], x[2] - xs[2])
        a = impedance_acceleration(p, xd, rel, force)
        Y = task_regressor_trig(trig, qd[0], qd[1], qd[2], xd[0], xd[1], xd[2], a[0], a[1],
                                a[2], kin)
        yt = _y_dot(Y, theta)
        f = (yt[0] - fh[0], yt[1] - fh[1], yt[2] - fh[2])
        drive = (xd[0] + _mv(p, _LAM, x, 0), xd[1] + _mv(p, _LAM, x, 1),
                 xd[2] + _mv(p, _LAM, x, 2))
        nxr = x
        nxdr = xd
    for i in range(3):
        out[i] = f[i]
        out[3 + i] = a[i]
        state[6 + i] = nxr[i]
        state[9 + i] = nxdr[i]
    if mode != 0:
        # theta_hat += -dt Gamma^-1 Y^T drive, then the optional projection onto the box
        g = (Y[0] * drive[0] + Y[6] * drive[1] + Y[12] * drive[2],
             Y[1] * drive[0] + Y[7] * drive[1] + Y[13] * drive[2],
             Y[2] * drive[0] + Y[8] * drive[1] + Y[14] * drive[2],
             Y[3] * drive[0] + Y[9] * drive[1] + Y[15] * drive[2],
             Y[4] * drive[0] + Y[10] * drive[1] + Y[16] * drive[2],
             Y[5] * drive[0] + Y[11] * drive[1] + Y[17] * drive[2])
        proj = p[_PROJ] != 0.0
        for k in range(N_THETA):
            th = theta[k] - dt * _dot6(p, _GI + N_THETA * k, g)
            if proj:
                lo = p[_TMIN + k]
                hi = p[_TMAX + k]
                if th < lo:
                    th = lo
                elif th > hi:
                    th = hi
            state[k] = th


# ------------------------------------------------------------------ scenario table

class MasterSpec(Spec):
    """The master's impedance controller (``bilateral.controllers.master_impedance``)."""

    M_d: Matrix = 1.0
    B_d: Matrix = 10.0
    K_d: Matrix = 4.0
    adaptation: Literal["off", "paper", "reference"] = "paper"
    gamma: Union[float, list[float], list[list[float]]] = 1.0
    theta0: list[float] | None = None
    projection: bool = True
    theta_min: list[float] | None = None
    theta_max: list[float] | None = None
    lambda_r: Matrix = 10.0
    k_d: Matrix = 10.0

    _m = field_validator("M_d", "B_d", "K_d", "lambda_r", "k_d")(
        classmethod(lambda cls, v: spd(v)))
    _f = field_validator("gamma", "theta0", "theta_min", "theta_max")(
        classmethod(lambda cls, v: v if v is None else finite(v)))

    @field_validator("gamma", "theta0", "theta_min", "theta_max")
    @classmethod
    def _shapes(cls, v, info):
        # checked here, not only when the controller is built, so that the message names the
        # full key (controllers.master.gamma)
        try:
            if info.field_name == "gamma":
                _gamma_matrix(v)
            elif v is not None:
                as_array(info.field_name, v, (N_THETA,))
        except ParameterError as exc:
            raise ValueError(str(exc).split(": ", 1)[1]) from None
        return v
