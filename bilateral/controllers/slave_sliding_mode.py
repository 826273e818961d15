"""The slave's sliding-mode impedance controller, the paper's eqs. (6)-(8).

Target impedance of the tracking error ``e_s = x_s - x_m`` (eq. 6)::

    M_ds edd_s + B_ds ed_s + K_ds e_s = -f_e

Sliding variable (eq. 7), integrated by forward Euler at the control rate::

    S = ed_s + integral M_ds^-1 (B_ds ed_s + K_ds e_s + f_e) dt

On ``S = 0`` the slave obeys eq. (6). The control follows from ``Sdot = -K_g sign(S)`` on the
nominal model (the paper notes derive it and say how it departs from the print)::

    u   = a_m - M_ds^-1 (B_ds ed_s + K_ds e_s + f_e) - K_g sw(S)
    f_s = Mhat_s u + Chat_s xd_s + f_e = Y_x(q_s, qd_s, xd_s, u) theta_nom + f_e

with ``a_m`` the master's commanded acceleration received over the channel, and
``sw = sign`` (as printed) or ``sw(S) = sat(S / phi)`` (boundary layer of width ``phi``).

The packed parameters are laid out by :data:`PARAMS`, the controller's part of the slave state
by :data:`STATE`; both are listed below, generated from their declarations.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from pydantic import field_validator, model_validator
from typing import Literal

from ..specs import Matrix, Spec, VectorOrScalar, positive_finite, spd, vec3_or_scalar

from ..errors import BilateralWarning, ParameterError
from ..modes import UNSET, Mode, bind_modes, mode_values
from ..validation import as_array
from .common import IMPEDANCE_GROUPS, MODEL_GROUPS, impedance_values, model_values
from .layout import N_SLAVE_STATE, SLAVE_STATE_LAYOUT, Layout, with_layouts
from .vectors import (
    add3, euler3, mv3, put3, regressor3, regressor_dot, slave_input_values, sub3, vec3,
    vec6, write_slave,
)

SWITCHINGS = ("sign", "saturation")

SWITCHING_MODE = Mode("SWITCHING", "switching", SWITCHINGS,
                      "the switching function: sign(S) as printed, or sat(S / phi)")
"""The slave's switching function, a mode of :func:`sliding_mode_step_trig`."""

SWITCHING = UNSET  # the step's mode (bilateral.modes): unset in the template, bound per scenario

PARAMS = Layout("sliding-mode impedance parameters", (
    *IMPEDANCE_GROUPS,
    ("k_g", 3, "switching gains, the diagonal of K_g [m/s^2]"),
    ("phi", 1, "boundary-layer width [m/s] (read by the saturation only)"),
    *MODEL_GROUPS,
))
"""The slave's packed parameters (:attr:`SlidingModeImpedance.packed`)."""

STATE = SLAVE_STATE_LAYOUT.sub("own", "sliding-mode state (its own part)", (
    ("integral", 3, "the integral of eq. (7) [m/s, m/s, rad/s]"),
))
"""The sliding-mode controller's slots of the slave state."""

_P = PARAMS.offset
_MD, _BD, _KD, _MDI = _P["M_d"], _P["B_d"], _P["K_d"], _P["M_d_inv"]
_KG, _PHI = _P["k_g"], _P["phi"]
_THETA, _KIN = _P["theta"], _P["lengths"]
N_PARAMS = PARAMS.size
_INTEGRAL = STATE.offset["integral"]


@dataclass(frozen=True)
class SlidingModeImpedance:
    """Parameters of the slave's sliding-mode impedance controller.

    Parameters
    ----------
    M_d, B_d, K_d : float, array-like (3,) or (3, 3)
        Target inertia [kg], damping [N s/m], stiffness [N/m] of the tracking error;
        symmetric positive definite.
    k_g : float or array-like, shape (3,)
        Switching gain ``K_g = diag(k_g)`` [m/s^2], > 0.
    switching : {"sign", "saturation"}
        ``sign(S)`` as printed, or ``sat(S / phi)``.
    phi : float
        Boundary-layer width [m/s], > 0 (used by ``"saturation"``).
    theta : array-like, shape (6,)
        The slave's nominal base parameters [kg m^2] (the controller's model).
    lengths : array-like, shape (3,)
        Link lengths [m].

    Attributes
    ----------
    packed : ndarray
        The parameters, laid out by :data:`PARAMS`.
    modes : dict of str to int
        The code of :data:`SWITCHING_MODE`.
    """

    M_d: object
    B_d: object
    K_d: object
    theta: object
    lengths: object
    k_g: object = 1.0
    switching: str = "sign"
    phi: float = 0.05
    packed: np.ndarray = field(init=False, repr=False, compare=False)
    modes: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        values = impedance_values(self.M_d, self.B_d, self.K_d)
        kg = np.asarray(self.k_g, dtype=object)
        kg = (as_array("k_g", self.k_g, ()) * np.ones(3) if kg.ndim == 0
              else as_array("k_g", self.k_g, (3,)))
        if np.any(kg <= 0):
            raise ParameterError(f"k_g: expected values > 0, got {kg.tolist()}")
        modes = {SWITCHING_MODE.name: SWITCHING_MODE.code(self.switching)}
        phi = float(as_array("phi", self.phi, ()))
        if phi <= 0:
            raise ParameterError(f"phi: expected a value > 0, got {phi}")
        p = PARAMS.pack(**values, k_g=kg, phi=phi, **model_values(self.theta, self.lengths))
        object.__setattr__(self, "packed", p)
        object.__setattr__(self, "modes", modes)

    @property
    def step(self):
        """:func:`sliding_mode_step_trig` compiled for :attr:`modes`."""
        return bind_modes(sliding_mode_step_trig, mode_values(self.modes))

    def initial_state(self) -> np.ndarray:
        """Controller state at ``t = 0``: the integral of eq. (7) starts at zero."""
        return np.zeros(N_SLAVE_STATE)


@njit(cache=True, error_model="numpy")
def _switch(s, switching, phi):
    """:func:`switch_function`, compiled so that it cannot raise (``phi > 0`` is validated at
    build time): :func:`sliding_mode_step_trig` then needs no reference counting of its
    arrays."""
    if switching == 0:
        if s > 0.0:
            return 1.0
        if s < 0.0:
            return -1.0
        return 0.0
    z = s / phi
    if z > 1.0:
        return 1.0
    if z < -1.0:
        return -1.0
    return z


@njit(cache=True)
def switch_function(s, switching, phi):
    """``sign(s)`` (switching 0) or ``sat(s / phi)`` (switching 1), for ``phi > 0`` [m/s]."""
    return _switch(s, switching, phi)


@njit(cache=True, inline="always")
def _sub_switching(a, kg, s, switching, phi):
    """``a - K_g sw(S)`` for ``K_g = diag(kg)``, as a 3-tuple [m/s^2]."""
    return (a[0] - kg[0] * _switch(s[0], switching, phi),
            a[1] - kg[1] * _switch(s[1], switching, phi),
            a[2] - kg[2] * _switch(s[2], switching, phi))


@njit(cache=True)
def sliding_mode_step_trig(t, state, inputs, p, dt, out, trig):
    """One control tick of the slave: writes ``f_s``, ``S`` into ``out``, updates ``state``
    (:data:`STATE`: the integral of eq. (7)), given ``trig = arm_trig(q_s)`` (the simulator has
    it from its measurement). Allocation-free.

    A template until its mode is bound (:attr:`SlidingModeImpedance.step`,
    :func:`bilateral.modes.bind_modes`)."""
    if SWITCHING == UNSET:
        raise ValueError("sliding_mode_step_trig is a template: bind its mode "
                         "(SlidingModeImpedance.step, bilateral.modes.bind_modes)")
    x, xd, _, qd, fe, xm, xdm, am = slave_input_values(inputs)
    e = sub3(x, xm)
    ed = sub3(xd, xdm)
    w = mv3(p, _MDI, add3(add3(mv3(p, _BD, ed), mv3(p, _KD, e)), fe))
    sw_mode = SWITCHING
    phi = p[_PHI]
    s = add3(ed, vec3(state, _INTEGRAL))
    u = _sub_switching(sub3(am, w), vec3(p, _KG), s, sw_mode, phi)
    Y = regressor3(trig, qd, xd, u, vec3(p, _KIN))
    write_slave(out, add3(regressor_dot(Y, vec6(p, _THETA)), fe), s)
    put3(state, _INTEGRAL, euler3(vec3(state, _INTEGRAL), dt, w))


# ------------------------------------------------------------------ scenario table

class SlaveSpec(Spec):
    """The slave's sliding-mode impedance controller (``...slave_sliding_mode``)."""

    M_d: Matrix = 1.0
    B_d: Matrix = 20.0
    K_d: Matrix = 20.0
    k_g: VectorOrScalar = 1.0
    switching: Literal["sign", "saturation"] = "sign"
    phi: float = 0.05

    _m = field_validator("M_d", "B_d", "K_d")(classmethod(lambda cls, v: spd(v)))

    @field_validator("k_g")
    @classmethod
    def _kg(cls, v):
        vec3_or_scalar(v)
        if np.any(np.asarray(v, dtype=float) <= 0):
            raise ValueError(f"expected values > 0, got {v}")
        return v

    _phi = field_validator("phi")(classmethod(lambda cls, v: positive_finite(v)))

    @model_validator(mode="after")
    def _phi_read(self):
        # legal but doubtful: sign switching reads no phi, so a phi other than the default
        # was probably meant for the boundary layer
        if self.switching == "sign" and self.phi != type(self).model_fields["phi"].default:
            warnings.warn(f"controllers.slave.phi = {self.phi:g} is given with switching = "
                          "\"sign\", which does not read it; set switching = \"saturation\" "
                          "for a boundary layer of width phi, or remove phi",
                          BilateralWarning, stacklevel=2)
        return self


__doc__ = with_layouts(__doc__, PARAMS, STATE)
