"""Open-loop simulation of one arm under a joint-torque schedule (compiled RK4)."""

from __future__ import annotations

import numpy as np
from numba import njit

from ..errors import ParameterError, ParameterTypeError
from ..validation import as_array, as_count, as_positive
from .planar3r_kernels import forward_dynamics_into


@njit(cache=True)
def _rk4_rollout(q0, qd0, tau, dt, substeps, theta):
    n = tau.shape[0]
    out = np.empty((n + 1, 6))
    y = np.empty(6)
    y[:3] = q0
    y[3:] = qd0
    out[0] = y
    h = dt / substeps
    k1 = np.empty(6)
    k2 = np.empty(6)
    k3 = np.empty(6)
    k4 = np.empty(6)
    ys = np.empty(6)
    m = np.empty((3, 3))
    c = np.empty((3, 3))
    dm = np.empty((3, 3, 3))
    tmp = np.empty(3)
    qdd = np.empty(3)
    for step in range(n):
        u = tau[step]
        for _ in range(substeps):
            for stage in range(4):
                if stage == 0:
                    for i in range(6):
                        ys[i] = y[i]
                elif stage == 3:
                    for i in range(6):
                        ys[i] = y[i] + h * k3[i]
                else:
                    kp = k1 if stage == 1 else k2
                    for i in range(6):
                        ys[i] = y[i] + 0.5 * h * kp[i]
                kk = k1 if stage == 0 else (k2 if stage == 1 else (k3 if stage == 2 else k4))
                forward_dynamics_into(ys[:3], ys[3:], u, theta, m, c, dm, tmp, qdd)
                for i in range(3):
                    kk[i] = ys[3 + i]
                    kk[3 + i] = qdd[i]
            for i in range(6):
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        out[step + 1] = y
    return out


def rollout(arm, q0, qd0, tau, dt: float, substeps: int = 1) -> np.ndarray:
    """Integrate one arm with RK4 under joint torques held over each step.

    Parameters
    ----------
    arm : Planar3R
        The plant.
    q0, qd0 : array-like, shape (3,)
        Initial joint angles [rad] and velocities [rad/s].
    tau : array-like, shape (n_steps, 3)
        Joint torque applied over ``[k dt, (k+1) dt)`` [N m] (zero-order hold).
    dt : float
        Step [s], > 0.
    substeps : int
        RK4 steps per ``dt``, >= 1.

    Returns
    -------
    states : ndarray, shape (n_steps + 1, 6)
        ``(q, qd)`` at ``t = 0, dt, ..., n_steps dt``.
    """
    q0 = as_array("q0", q0, (3,))
    qd0 = as_array("qd0", qd0, (3,))
    try:
        if isinstance(tau, (str, bytes)):
            raise TypeError
        shape = np.array(tau, dtype=float).shape
    except (TypeError, ValueError):
        raise ParameterTypeError(f"tau: expected numbers of shape (n_steps, 3), got "
                                 f"{str(tau)[:60]!r}") from None
    if len(shape) != 2 or shape[1] != 3:
        raise ParameterError(f"tau: expected shape (n_steps, 3), got shape {shape}")
    tau = as_array("tau", tau, shape)
    dt = as_positive("dt", dt)
    substeps = as_count("substeps", substeps)
    return _rk4_rollout(q0, qd0, np.ascontiguousarray(tau), dt, substeps, arm.theta)
