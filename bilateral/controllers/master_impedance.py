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

The packed parameters are laid out by :data:`PARAMS`, the controller's part of the master state
(besides ``theta`` = ``theta_hat`` and ``xr`` = ``x_r`` of :mod:`.layout`) by :data:`STATE`;
both are listed below, generated from their declarations. The law and the projection are modes
(:data:`ADAPTATION_MODE`, :data:`PROJECTION_MODE`), compiled into the step
(:mod:`bilateral.modes`), not parameters.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit
from pydantic import field_validator
from typing import Literal, Union

from ..specs import Matrix, Spec, finite, spd

from ..errors import ParameterError
from ..modes import UNSET, Mode, bind_modes, mode_values
from ..robots.planar3r_kernels import N_THETA
from ..validation import as_array, as_matrix3
from .common import IMPEDANCE_GROUPS, impedance_values
from .layout import (
    MASTER_STATE_LAYOUT, MASTER_STATE_THETA, MASTER_STATE_XR, N_MASTER_STATE, Layout,
    with_layouts,
)
from .vectors import (
    add3, dot6, euler3, master_input_values, mv3, put3, regressor3, regressor_dot,
    regressor_t_dot, sub3, vec3, vec6, write_master,
)

ADAPTATIONS = ("off", "paper", "reference")

ADAPTATION_MODE = Mode("ADAPTATION", "adaptation", ADAPTATIONS,
                       "the adaptation law of theta_hat (module doc)")
"""The master's adaptation law, a mode of :func:`master_impedance_step_trig`."""

PROJECTION_MODE = Mode("PROJECTION", "projection", ("off", "on"),
                       "whether theta_hat is kept in [theta_min, theta_max]")
"""Whether the update projects ``theta_hat`` onto its box, a mode of the step."""

ADAPTATION = UNSET
PROJECTION = UNSET
# the step's modes (bilateral.modes): unset in the template, bound per scenario

PARAMS = Layout("master impedance parameters", (
    *IMPEDANCE_GROUPS,
    ("gamma_inv", N_THETA * N_THETA, "Gamma^-1, 6x6 row-major (the inverse adaptation gain)"),
    ("lam", 9, "lambda of r_m = xd_m + lambda x_m, 3x3 row-major [1/s]"),
    ("lambda_r", 9, "Lambda_r of the reference law, 3x3 row-major [1/s]"),
    ("k_d", 9, "K_D of the reference law, 3x3 row-major [N s/m]"),
    ("theta_min", N_THETA, "lower bound of the projection box [kg m^2]"),
    ("theta_max", N_THETA, "upper bound of the projection box [kg m^2]"),
    ("lengths", 3, "link lengths of the Jacobian [m]"),
))
"""The master's packed parameters (:attr:`MasterImpedance.packed`)."""

STATE = MASTER_STATE_LAYOUT.sub("own", "master impedance state (its own part)", (
    ("xdr", 3, "reference velocity xd_r [m/s, m/s, rad/s] (reference law; xd_m otherwise)"),
))
"""The master impedance's own slots of the master state."""

_P = PARAMS.offset
_MD, _BD, _KD, _MDI = _P["M_d"], _P["B_d"], _P["K_d"], _P["M_d_inv"]
_GI = _P["gamma_inv"]
_LAM, _LR, _KDD = _P["lam"], _P["lambda_r"], _P["k_d"]
_TMIN, _TMAX, _KIN = _P["theta_min"], _P["theta_max"], _P["lengths"]
N_PARAMS = PARAMS.size
_XDR = STATE.offset["xdr"]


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

    Attributes
    ----------
    packed : ndarray
        The parameters, laid out by :data:`PARAMS`.
    modes : dict of str to int
        The codes of :data:`ADAPTATION_MODE` and :data:`PROJECTION_MODE`.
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
    modes: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        values = impedance_values(self.M_d, self.B_d, self.K_d)
        modes = {ADAPTATION_MODE.name: ADAPTATION_MODE.code(self.adaptation),
                 PROJECTION_MODE.name: int(bool(self.projection))}
        gamma_inv = np.linalg.inv(_gamma_matrix(self.gamma))
        lam = as_matrix3("lambda", self.lam, spd=True)
        lambda_r = as_matrix3("lambda_r", self.lambda_r, spd=True)
        k_d = as_matrix3("k_d", self.k_d, spd=True)
        theta0 = as_array("theta0", self.theta0, (N_THETA,))
        lo = 0.1 * theta0 if self.theta_min is None else as_array("theta_min", self.theta_min,
                                                                  (N_THETA,))
        hi = 10.0 * theta0 if self.theta_max is None else as_array("theta_max", self.theta_max,
                                                                   (N_THETA,))
        if np.any(lo > hi):
            raise ParameterError(f"theta_min: expected theta_min <= theta_max, got "
                                 f"{lo.tolist()} and {hi.tolist()}")
        p = PARAMS.pack(**values, gamma_inv=gamma_inv, lam=lam, lambda_r=lambda_r, k_d=k_d, theta_min=lo, theta_max=hi,
                        lengths=as_array("lengths", self.lengths, (3,)))
        object.__setattr__(self, "packed", p)
        object.__setattr__(self, "modes", modes)

    @property
    def step(self):
        """:func:`master_impedance_step_trig` compiled for :attr:`modes`."""
        return bind_modes(master_impedance_step_trig, mode_values(self.modes))

    def initial_state(self, x0) -> np.ndarray:
        """Controller state at ``t = 0``: ``theta_hat = theta0``, ``x_r = x0``, ``xd_r = 0``."""
        s = np.zeros(N_MASTER_STATE)
        s[MASTER_STATE_LAYOUT.slice("theta")] = as_array("theta0", self.theta0, (N_THETA,))
        s[MASTER_STATE_LAYOUT.slice("xr")] = x0
        return s


@njit(cache=True, inline="always")
def impedance_acceleration(p, xd, x_rel, force):
    """``M_d^-1 (force - B_d xd - K_d x_rel)`` with the packed master parameters, as a tuple.

    ``xd``, ``x_rel``, ``force`` are arrays or 3-tuples; allocates nothing.
    """
    return mv3(p, _MDI, sub3(sub3(force, mv3(p, _BD, xd)), mv3(p, _KD, x_rel)))


@njit(cache=True)
def impedance_acceleration_into(p, xd, x_rel, force, out):
    """``out = M_d^-1 (force - B_d xd - K_d x_rel)`` with the packed master parameters."""
    put3(out, 0, impedance_acceleration(p, xd, x_rel, force))


@njit(cache=True)
def master_impedance_step_trig(t, state, inputs, p, dt, out, trig):
    """One control tick of the master: writes ``f_m``, ``a_m`` into ``out``, updates ``state``
    (``theta_hat``, ``x_r`` and :data:`STATE`), given ``trig = arm_trig(q_m)`` (the simulator
    has it from its measurement). Allocation-free: every intermediate is a float or a tuple.

    A template until its modes are bound (:attr:`MasterImpedance.step`,
    :func:`bilateral.modes.bind_modes`)."""
    if ADAPTATION == UNSET or PROJECTION == UNSET:
        raise ValueError("master_impedance_step_trig is a template: bind its modes "
                         "(MasterImpedance.step, bilateral.modes.bind_modes)")
    x, xd, _, qd, fh, xs, fe = master_input_values(inputs)
    kin = vec3(p, _KIN)
    mode = ADAPTATION
    theta = vec6(state, MASTER_STATE_THETA)
    xr = vec3(state, MASTER_STATE_XR)
    xdr = vec3(state, _XDR)
    force = sub3(fh, fe)
    if mode == 2:
        xddr = impedance_acceleration(p, xdr, sub3(xr, xs), force)
        v = sub3(xdr, mv3(p, _LR, sub3(x, xr)))
        a = sub3(xddr, mv3(p, _LR, sub3(xd, xdr)))
        Y = regressor3(trig, qd, v, a, kin)
        drive = sub3(xd, v)
        f = sub3(sub3(regressor_dot(Y, theta), mv3(p, _KDD, drive)), fh)
        # reference model: semi-implicit Euler
        nxdr = euler3(xdr, dt, xddr)
        nxr = euler3(xr, dt, nxdr)
    else:
        a = impedance_acceleration(p, xd, sub3(x, xs), force)
        Y = regressor3(trig, qd, xd, a, kin)
        f = sub3(regressor_dot(Y, theta), fh)
        drive = add3(xd, mv3(p, _LAM, x))
        nxr = x
        nxdr = xd
    write_master(out, state, f, a, nxr)
    put3(state, _XDR, nxdr)
    if mode != 0:
        # theta_hat += -dt Gamma^-1 Y^T drive, then the optional projection onto the box
        g = regressor_t_dot(Y, drive)
        proj = PROJECTION != 0
        for k in range(N_THETA):
            th = theta[k] - dt * dot6(p, _GI + N_THETA * k, g)
            if proj:
                lo = p[_TMIN + k]
                hi = p[_TMAX + k]
                if th < lo:
                    th = lo
                elif th > hi:
                    th = hi
            state[MASTER_STATE_THETA + k] = th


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


__doc__ = with_layouts(__doc__, PARAMS, STATE)
