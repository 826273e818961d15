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

from ..errors import ParameterError
from ..robots.planar3r_kernels import N_THETA
from ..robots.task_space_kernels import task_regressor_into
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


@njit(cache=True)
def _mv(p, off, x, i):
    return p[off + 3 * i] * x[0] + p[off + 3 * i + 1] * x[1] + p[off + 3 * i + 2] * x[2]


@njit(cache=True)
def impedance_acceleration_into(p, xd, x_rel, force, out):
    """``out = M_d^-1 (force - B_d xd - K_d x_rel)`` with the packed master parameters."""
    tmp = np.empty(3)
    for i in range(3):
        tmp[i] = force[i] - _mv(p, _BD, xd, i) - _mv(p, _KD, x_rel, i)
    for i in range(3):
        out[i] = _mv(p, _MDI, tmp, i)


@njit(cache=True)
def master_impedance_step(t, state, inputs, p, dt, out):
    """One control tick of the master: writes ``f_m``, ``a_m`` into ``out``, updates ``state``.

    ``state``: ``[0:6] theta_hat``, ``[6:9] x_r`` [m], ``[9:12] xd_r`` [m/s].
    """
    x = inputs[0:3]
    xd = inputs[3:6]
    q = inputs[6:9]
    qd = inputs[9:12]
    fh = inputs[12:15]
    xs = inputs[15:18]
    fe = inputs[18:21]
    kin = p[_KIN:_KIN + 3]
    mode = int(p[_MODE])
    J = np.empty((3, 3))
    Ji = np.empty((3, 3))
    Jd = np.empty((3, 3))
    qd_r = np.empty(3)
    qdd_r = np.empty(3)
    tmp = np.empty(3)
    yq = np.empty((3, N_THETA))
    Y = np.empty((3, N_THETA))
    force = np.empty(3)
    rel = np.empty(3)
    a = np.empty(3)
    drive = np.empty(3)  # the signal that drives adaptation
    for i in range(3):
        force[i] = fh[i] - fe[i]
    if mode == 2:
        xr = state[6:9]
        xdr = state[9:12]
        for i in range(3):
            rel[i] = xr[i] - xs[i]
        xddr = np.empty(3)
        impedance_acceleration_into(p, xdr, rel, force, xddr)
        v = np.empty(3)
        e = np.empty(3)
        ed = np.empty(3)
        for i in range(3):
            e[i] = x[i] - xr[i]
            ed[i] = xd[i] - xdr[i]
        for i in range(3):
            v[i] = xdr[i] - _mv(p, _LR, e, i)
            a[i] = xddr[i] - _mv(p, _LR, ed, i)
        task_regressor_into(q, qd, v, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp, yq, Y)
        for i in range(3):
            drive[i] = xd[i] - v[i]
        for i in range(3):
            acc = 0.0
            for k in range(N_THETA):
                acc += Y[i, k] * state[k]
            out[i] = acc - _mv(p, _KDD, drive, i) - fh[i]
            out[3 + i] = a[i]
        # reference model: semi-implicit Euler
        for i in range(3):
            state[9 + i] = xdr[i] + dt * xddr[i]
        for i in range(3):
            state[6 + i] = xr[i] + dt * state[9 + i]
    else:
        for i in range(3):
            rel[i] = x[i] - xs[i]
        impedance_acceleration_into(p, xd, rel, force, a)
        task_regressor_into(q, qd, xd, a, kin, J, Ji, Jd, qd_r, qdd_r, tmp, yq, Y)
        for i in range(3):
            acc = 0.0
            for k in range(N_THETA):
                acc += Y[i, k] * state[k]
            out[i] = acc - fh[i]
            out[3 + i] = a[i]
        for i in range(3):
            drive[i] = xd[i] + _mv(p, _LAM, x, i)
        for i in range(3):
            state[6 + i] = x[i]
            state[9 + i] = xd[i]
    if mode == 0:
        return
    # theta_hat += -dt Gamma^-1 Y^T drive
    g = np.empty(N_THETA)
    for k in range(N_THETA):
        g[k] = Y[0, k] * drive[0] + Y[1, k] * drive[1] + Y[2, k] * drive[2]
    for k in range(N_THETA):
        acc = 0.0
        for j in range(N_THETA):
            acc += p[_GI + N_THETA * k + j] * g[j]
        state[k] -= dt * acc
    if p[_PROJ] != 0.0:
        for k in range(N_THETA):
            lo = p[_TMIN + k]
            hi = p[_TMAX + k]
            if state[k] < lo:
                state[k] = lo
            elif state[k] > hi:
                state[k] = hi
