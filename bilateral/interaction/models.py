"""The paper's operator and environment: ``f_h = alpha_0(t) - alpha_m r_m``, ``f_e = alpha_s r_s``.

``r = xd + lambda x`` with ``x`` measured from the arm's home pose. ``alpha_0(t)`` is the
operator's active (non-passive) force, a per-axis sinusoid
``alpha_0,i(t) = amplitude_i sin(frequency_i t + phase_i) + bias_i``; ``alpha_0 = 0`` is the
passive operator. ``alpha_s > 0`` is a passive environment (spring-damper), ``alpha_s < 0`` the
non-passive environment of the paper's Fig. 7.

Packed parameter layout (float64 array, used by the compiled loop)::

    [0] alpha_m [N s/m]   [1] alpha_s [N s/m]   [2:11] lambda (3x3, row-major) [1/s]
    [11:14] amplitude [N]  [14:17] frequency [rad/s]  [17:20] phase [rad]  [20:23] bias [N]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..validation import as_array, as_matrix3

IDX_ALPHA_M = 0
IDX_ALPHA_S = 1
IDX_LAMBDA = 2
IDX_AMPLITUDE = 11
IDX_FREQUENCY = 14
IDX_PHASE = 17
IDX_BIAS = 20
N_INTERACTION = 23


def _vec3(name, value):
    arr = np.asarray(value, dtype=object)
    return as_array(name, value, ()) * np.ones(3) if arr.ndim == 0 else as_array(name, value, (3,))


@dataclass(frozen=True)
class Interaction:
    """Operator and environment of the paper, with the shared matrix ``lambda``.

    Parameters
    ----------
    lam : float, array-like shape (3,) or (3, 3)
        ``lambda`` of ``r = xd + lambda x`` [1/s], symmetric positive definite.
    alpha_m : float
        Operator's passive gain [N s/m], >= 0.
    alpha_s : float
        Environment gain [N s/m]; > 0 passive, < 0 non-passive.
    amplitude, frequency, phase, bias : float or array-like, shape (3,)
        ``alpha_0(t) = amplitude sin(frequency t + phase) + bias`` per task axis
        [N or N m], [rad/s], [rad], [N or N m]. The paper: ``sin(t)``.
    """

    lam: object = 1.0
    alpha_m: float = 2.0
    alpha_s: float = 1.0
    amplitude: object = 1.0
    frequency: object = 1.0
    phase: object = 0.0
    bias: object = 0.0
    packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        from ..errors import ParameterError

        lam = as_matrix3("lambda", self.lam, spd=True)
        alpha_m = float(as_array("alpha_m", self.alpha_m, ()))
        if alpha_m < 0:
            raise ParameterError(f"alpha_m: expected a value >= 0, got {alpha_m}")
        alpha_s = float(as_array("alpha_s", self.alpha_s, ()))
        p = np.empty(N_INTERACTION)
        p[IDX_ALPHA_M] = alpha_m
        p[IDX_ALPHA_S] = alpha_s
        p[IDX_LAMBDA:IDX_LAMBDA + 9] = lam.ravel()
        p[IDX_AMPLITUDE:IDX_AMPLITUDE + 3] = _vec3("amplitude", self.amplitude)
        p[IDX_FREQUENCY:IDX_FREQUENCY + 3] = _vec3("frequency", self.frequency)
        p[IDX_PHASE:IDX_PHASE + 3] = _vec3("phase", self.phase)
        p[IDX_BIAS:IDX_BIAS + 3] = _vec3("bias", self.bias)
        object.__setattr__(self, "packed", p)

    @property
    def lam_matrix(self) -> np.ndarray:
        """``lambda`` as a 3x3 matrix [1/s]."""
        return self.packed[IDX_LAMBDA:IDX_LAMBDA + 9].reshape(3, 3).copy()

    @property
    def alpha_0_bound(self) -> float:
        """``sup_t ||alpha_0(t)||`` bound: ``||(|amplitude| + |bias|)||`` [N]."""
        p = self.packed
        return float(np.linalg.norm(np.abs(p[IDX_AMPLITUDE:IDX_AMPLITUDE + 3])
                                    + np.abs(p[IDX_BIAS:IDX_BIAS + 3])))

    def operator_force(self, t, x, xd) -> np.ndarray:
        """``f_h`` [N, N, N m] at time ``t`` [s], task position ``x``, velocity ``xd``."""
        out = np.empty(3)
        operator_force_into(float(t), np.asarray(x, float), np.asarray(xd, float), self.packed, out)
        return out

    def environment_force(self, x, xd) -> np.ndarray:
        """``f_e`` [N, N, N m] at task position ``x`` and velocity ``xd`` of the slave."""
        out = np.empty(3)
        environment_force_into(np.asarray(x, float), np.asarray(xd, float), self.packed, out)
        return out


def interaction_of(scenario) -> Interaction:
    """The paper's operator and environment of a scenario's ``[interaction]`` table."""
    spec = scenario.interaction
    a0 = spec.alpha_0
    return Interaction(spec.lam, spec.alpha_m, spec.alpha_s, a0.amplitude, a0.frequency,
                       a0.phase, a0.bias)


def pack_interaction(interaction: Interaction) -> np.ndarray:
    """The packed float64 parameter array of ``interaction`` (layout in the module doc)."""
    return interaction.packed


@njit(cache=True)
def alpha_0_tuple(t, p):
    """Operator's active force ``alpha_0(t)`` [N, N, N m] as a 3-tuple."""
    return (p[IDX_AMPLITUDE] * math.sin(p[IDX_FREQUENCY] * t + p[IDX_PHASE]) + p[IDX_BIAS],
            p[IDX_AMPLITUDE + 1] * math.sin(p[IDX_FREQUENCY + 1] * t + p[IDX_PHASE + 1])
            + p[IDX_BIAS + 1],
            p[IDX_AMPLITUDE + 2] * math.sin(p[IDX_FREQUENCY + 2] * t + p[IDX_PHASE + 2])
            + p[IDX_BIAS + 2])


@njit(cache=True)
def alpha_0_into(t, p, out):
    """Operator's active force ``alpha_0(t)`` [N, N, N m]."""
    for i in range(3):
        out[i] = p[IDX_AMPLITUDE + i] * math.sin(p[IDX_FREQUENCY + i] * t + p[IDX_PHASE + i]) \
            + p[IDX_BIAS + i]


@njit(cache=True)
def _r_into(x, xd, p, out):
    for i in range(3):
        out[i] = xd[i] + p[IDX_LAMBDA + 3 * i] * x[0] + p[IDX_LAMBDA + 3 * i + 1] * x[1] \
            + p[IDX_LAMBDA + 3 * i + 2] * x[2]


@njit(cache=True)
def _r_tuple(x0, x1, x2, v0, v1, v2, p):
    """``r = xd + lambda x`` as a 3-tuple, the arithmetic of :func:`_r_into`."""
    L = IDX_LAMBDA
    return (v0 + p[L] * x0 + p[L + 1] * x1 + p[L + 2] * x2,
            v1 + p[L + 3] * x0 + p[L + 4] * x1 + p[L + 5] * x2,
            v2 + p[L + 6] * x0 + p[L + 7] * x1 + p[L + 8] * x2)


@njit(cache=True)
def operator_force_alpha(a0, x0, x1, x2, v0, v1, v2, p):
    """``f_h = alpha_0 - alpha_m (xd + lambda x)`` for a given ``alpha_0 = a0`` (a 3-tuple).

    Task position ``x`` [m, m, rad] from home, velocity ``v = xd``; returns a 3-tuple.
    """
    r0, r1, r2 = _r_tuple(x0, x1, x2, v0, v1, v2, p)
    am = p[IDX_ALPHA_M]
    return a0[0] - am * r0, a0[1] - am * r1, a0[2] - am * r2


@njit(cache=True)
def environment_force_tuple(x0, x1, x2, v0, v1, v2, p):
    """``f_e = alpha_s (xd + lambda x)`` [N, N, N m] as a 3-tuple."""
    r0, r1, r2 = _r_tuple(x0, x1, x2, v0, v1, v2, p)
    a = p[IDX_ALPHA_S]
    return r0 * a, r1 * a, r2 * a


@njit(cache=True)
def operator_force_into(t, x, xd, p, out):
    """``f_h = alpha_0(t) - alpha_m (xd + lambda x)`` [N, N, N m], written into ``out``."""
    f0, f1, f2 = operator_force_alpha(alpha_0_tuple(t, p), x[0], x[1], x[2],
                                      xd[0], xd[1], xd[2], p)
    out[0] = f0
    out[1] = f1
    out[2] = f2


@njit(cache=True)
def environment_force_into(x, xd, p, out):
    """``f_e = alpha_s (xd + lambda x)`` [N, N, N m], written into ``out``."""
    f0, f1, f2 = environment_force_tuple(x[0], x[1], x[2], xd[0], xd[1], xd[2], p)
    out[0] = f0
    out[1] = f1
    out[2] = f2
