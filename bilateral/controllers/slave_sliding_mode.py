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
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from pydantic import field_validator, model_validator
from typing import Literal

from ..specs import Matrix, Spec, VectorOrScalar, spd, vec3_or_scalar

from ..errors import BilateralWarning, ParameterError
from ..robots.planar3r_kernels import N_THETA, arm_trig
from ..robots.task_space_kernels import task_regressor_trig
from ..validation import as_array, as_choice, as_matrix3

SWITCHINGS = ("sign", "saturation")

_MD, _BD, _KD, _MDI = 0, 9, 18, 27
_KG = 36
_SW, _PHI = 39, 40
_THETA = 41
_KIN = 47
N_PARAMS = 50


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

    def __post_init__(self):
        p = np.zeros(N_PARAMS)
        md = as_matrix3("M_d", self.M_d, spd=True)
        p[_MD:_MD + 9] = md.ravel()
        p[_BD:_BD + 9] = as_matrix3("B_d", self.B_d, spd=True).ravel()
        p[_KD:_KD + 9] = as_matrix3("K_d", self.K_d, spd=True).ravel()
        p[_MDI:_MDI + 9] = np.linalg.inv(md).ravel()
        kg = np.asarray(self.k_g, dtype=object)
        kg = (as_array("k_g", self.k_g, ()) * np.ones(3) if kg.ndim == 0
              else as_array("k_g", self.k_g, (3,)))
        if np.any(kg <= 0):
            raise ParameterError(f"k_g: expected values > 0, got {kg.tolist()}")
        p[_KG:_KG + 3] = kg
        p[_SW] = SWITCHINGS.index(as_choice("switching", self.switching, SWITCHINGS))
        phi = float(as_array("phi", self.phi, ()))
        if phi <= 0:
            raise ParameterError(f"phi: expected a value > 0, got {phi}")
        p[_PHI] = phi
        p[_THETA:_THETA + 6] = as_array("theta", self.theta, (N_THETA,))
        p[_KIN:_KIN + 3] = as_array("lengths", self.lengths, (3,))
        object.__setattr__(self, "packed", p)

    def initial_state(self) -> np.ndarray:
        """Controller state at ``t = 0``: the integral of eq. (7) starts at zero."""
        from .layout import N_SLAVE_STATE

        return np.zeros(N_SLAVE_STATE)


@njit(cache=True, inline="always")
def _mv(p, off, x, i):
    return p[off + 3 * i] * x[0] + p[off + 3 * i + 1] * x[1] + p[off + 3 * i + 2] * x[2]


@njit(cache=True)
def switch_function(s, switching, phi):
    """``sign(s)`` (switching 0) or ``sat(s / phi)`` (switching 1)."""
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


@njit(cache=True, error_model="numpy")
def _switch(s, switching, phi):
    """:func:`switch_function` that cannot raise (``phi > 0`` is validated at build time), so
    that :func:`sliding_mode_step` needs no reference counting of its arrays."""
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
def sliding_mode_step(t, state, inputs, p, dt, out):
    """One control tick of the slave: writes ``f_s``, ``S`` into ``out``, updates ``state``.

    ``state``: ``[0:3]`` the integral of eq. (7) [m/s]. Allocation-free.
    """
    sliding_mode_step_trig(t, state, inputs, p, dt, out,
                           arm_trig(inputs[6], inputs[7], inputs[8]))


@njit(cache=True)
def sliding_mode_step_trig(t, state, inputs, p, dt, out, trig):
    """:func:`sliding_mode_step` given ``trig = arm_trig(q_s)`` (the simulator has it from its
    measurement); bit-identical."""
    e = (inputs[0] - inputs[15], inputs[1] - inputs[16], inputs[2] - inputs[17])
    ed = (inputs[3] - inputs[18], inputs[4] - inputs[19], inputs[5] - inputs[20])
    fe = (inputs[12], inputs[13], inputs[14])
    tmp = (_mv(p, _BD, ed, 0) + _mv(p, _KD, e, 0) + fe[0],
           _mv(p, _BD, ed, 1) + _mv(p, _KD, e, 1) + fe[1],
           _mv(p, _BD, ed, 2) + _mv(p, _KD, e, 2) + fe[2])
    w = (_mv(p, _MDI, tmp, 0), _mv(p, _MDI, tmp, 1), _mv(p, _MDI, tmp, 2))
    sw_mode = int(p[_SW])
    phi = p[_PHI]
    s0 = ed[0] + state[0]
    s1 = ed[1] + state[1]
    s2 = ed[2] + state[2]
    u0 = inputs[21] - w[0] - p[_KG] * _switch(s0, sw_mode, phi)
    u1 = inputs[22] - w[1] - p[_KG + 1] * _switch(s1, sw_mode, phi)
    u2 = inputs[23] - w[2] - p[_KG + 2] * _switch(s2, sw_mode, phi)
    Y = task_regressor_trig(trig, inputs[9], inputs[10], inputs[11], inputs[3], inputs[4],
                            inputs[5], u0, u1, u2, (p[_KIN], p[_KIN + 1], p[_KIN + 2]))
    th = (p[_THETA], p[_THETA + 1], p[_THETA + 2], p[_THETA + 3], p[_THETA + 4], p[_THETA + 5])
    out[0] = (Y[0] * th[0] + Y[1] * th[1] + Y[2] * th[2] + Y[3] * th[3] + Y[4] * th[4]
              + Y[5] * th[5]) + fe[0]
    out[1] = (Y[6] * th[0] + Y[7] * th[1] + Y[8] * th[2] + Y[9] * th[3] + Y[10] * th[4]
              + Y[11] * th[5]) + fe[1]
    out[2] = (Y[12] * th[0] + Y[13] * th[1] + Y[14] * th[2] + Y[15] * th[3] + Y[16] * th[4]
              + Y[17] * th[5]) + fe[2]
    out[3] = s0
    out[4] = s1
    out[5] = s2
    state[0] += dt * w[0]
    state[1] += dt * w[1]
    state[2] += dt * w[2]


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

    @field_validator("phi")
    @classmethod
    def _phi(cls, v):
        if not math.isfinite(v) or v <= 0:
            raise ValueError(f"expected a finite value > 0, got {v}")
        return v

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
