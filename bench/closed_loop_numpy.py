"""The paper's closed loop written the way a researcher would write it first: plain numpy.

Used by the side-by-side benchmark (``bench/side_by_side.py``) in three ways:

* :func:`continuous_rhs` - the continuous-time closed loop (controllers, adaptation and sliding
  integral as ODE states) for ``scipy.integrate.solve_ivp``;
* :class:`SampledController` - the same controllers as discrete-time laws at the control rate
  (zero-order hold, forward-Euler updates), which drive the MuJoCo arms and the
  tight-tolerance sampled-data reference;
* :func:`arm_qdd` and :func:`interaction_forces` - the plant and the operator/environment.

Everything is an independent re-implementation from the equations (docs/paper-notes.md), not a
call into ``bilateral``; only the numbers (gains, masses, home poses) are read from the
scenario, through :func:`model_of`. No projection of ``theta_hat`` in the continuous-time law:
on the benchmark's scenario the estimate stays inside the box (checked by ``side_by_side``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Model:
    """Numbers of one scenario (SI units)."""

    dt: float
    kin_m: np.ndarray      # link lengths [m]
    theta_m: np.ndarray    # true base parameters of the master plant [kg m^2]
    xhome_m: np.ndarray    # home pose (p_x, p_y, phi)
    kin_s: np.ndarray
    theta_s: np.ndarray
    xhome_s: np.ndarray
    theta0_m: np.ndarray   # master's initial estimate
    theta_nom_s: np.ndarray  # slave controller's nominal model
    Md_m: np.ndarray
    Bd_m: np.ndarray
    Kd_m: np.ndarray
    Gi: np.ndarray         # Gamma^-1, (6, 6)
    lam: np.ndarray        # lambda (3, 3)
    tmin: np.ndarray
    tmax: np.ndarray
    Md_s: np.ndarray
    Bd_s: np.ndarray
    Kd_s: np.ndarray
    kg: np.ndarray
    switching: str
    phi: float
    alpha_m: float
    alpha_s: float
    amp: np.ndarray
    freq: np.ndarray
    phase: np.ndarray
    bias: np.ndarray
    q0: np.ndarray         # initial plant state (12,)
    x0_m: np.ndarray       # initial master task position (from home)


def model_of(scenario) -> Model:
    """The numbers of a ``bilateral`` scenario with the paper's controller pair."""
    from bilateral.controllers import master_impedance as mi
    from bilateral.controllers import slave_sliding_mode as sm
    from bilateral.interaction import models as im
    from bilateral.plants import build_interaction
    from bilateral.simulate import pack_scenario

    r = pack_scenario(scenario)
    mp, sp, ip = r.master_params, r.slave_params, build_interaction(scenario).packed

    def mat(p, off):
        return p[off:off + 9].reshape(3, 3).copy()

    master_modes, slave_modes = dict(r.modes[0]), dict(r.modes[1])
    if master_modes[mi.ADAPTATION_MODE.name] != mi.ADAPTATION_MODE.code("paper"):
        raise ValueError("closed_loop_numpy implements the printed adaptation law only")
    return Model(
        dt=r.dt, kin_m=r.kin_m, theta_m=r.theta_m, xhome_m=r.xhome_m, kin_s=r.kin_s,
        theta_s=r.theta_s, xhome_s=r.xhome_s, theta0_m=r.master_state0[0:6].copy(),
        theta_nom_s=sp[sm._THETA:sm._THETA + 6].copy(), Md_m=mat(mp, mi._MD),
        Bd_m=mat(mp, mi._BD), Kd_m=mat(mp, mi._KD),
        Gi=mp[mi._GI:mi._GI + 36].reshape(6, 6).copy(), lam=mat(mp, mi._LAM),
        tmin=mp[mi._TMIN:mi._TMIN + 6].copy(), tmax=mp[mi._TMAX:mi._TMAX + 6].copy(),
        Md_s=mat(sp, sm._MD), Bd_s=mat(sp, sm._BD), Kd_s=mat(sp, sm._KD),
        kg=sp[sm._KG:sm._KG + 3].copy(), switching=sm.SWITCHING_MODE.choice(slave_modes[sm.SWITCHING_MODE.name]),
        phi=float(sp[sm._PHI]), alpha_m=float(ip[im.IDX_ALPHA_M]),
        alpha_s=float(ip[im.IDX_ALPHA_S]), amp=ip[im.IDX_AMPLITUDE:im.IDX_AMPLITUDE + 3].copy(),
        freq=ip[im.IDX_FREQUENCY:im.IDX_FREQUENCY + 3].copy(),
        phase=ip[im.IDX_PHASE:im.IDX_PHASE + 3].copy(), bias=ip[im.IDX_BIAS:im.IDX_BIAS + 3].copy(),
        q0=r.y0.copy(), x0_m=r.master_state0[6:9].copy())


# ------------------------------------------------------------------ arm kinematics, dynamics


def fk(q, l):
    t = np.cumsum(q)
    return np.array([l @ np.cos(t), l @ np.sin(t), t[2]])


def jac(q, l):
    t = np.cumsum(q)
    s, c = np.sin(t), np.cos(t)
    J = np.ones((3, 3))
    for j in range(3):
        J[0, j] = -(l[j:] @ s[j:])
        J[1, j] = l[j:] @ c[j:]
    return J


def jacdot(q, qd, l):
    t, w = np.cumsum(q), np.cumsum(qd)
    s, c = np.sin(t), np.cos(t)
    Jd = np.zeros((3, 3))
    for j in range(3):
        Jd[0, j] = -np.sum(l[j:] * c[j:] * w[j:])
        Jd[1, j] = -np.sum(l[j:] * s[j:] * w[j:])
    return Jd


def mass(q, th):
    a1, a2, a3, a4, a5, a6 = th
    c2, c3, c23 = np.cos(q[1]), np.cos(q[2]), np.cos(q[1] + q[2])
    m11 = a1 + a2 + a3 + 2 * (a4 * c2 + a5 * c23 + a6 * c3)
    m12 = a2 + a3 + a4 * c2 + a5 * c23 + 2 * a6 * c3
    m13 = a3 + a5 * c23 + a6 * c3
    m22 = a2 + a3 + 2 * a6 * c3
    m23 = a3 + a6 * c3
    return np.array([[m11, m12, m13], [m12, m22, m23], [m13, m23, a3]])


def coriolis(q, qd, th):
    """Christoffel-form ``C(q, qd)``, from the partial derivatives of ``M``."""
    a4, a5, a6 = th[3:]
    s2, s3, s23 = np.sin(q[1]), np.sin(q[2]), np.sin(q[1] + q[2])
    dM = np.zeros((3, 3, 3))  # dM[k] = dM/dq_k
    dM[1] = [[-2 * (a4 * s2 + a5 * s23), -(a4 * s2 + a5 * s23), -a5 * s23],
             [-(a4 * s2 + a5 * s23), 0, 0], [-a5 * s23, 0, 0]]
    dM[2] = [[-2 * (a5 * s23 + a6 * s3), -(a5 * s23 + 2 * a6 * s3), -(a5 * s23 + a6 * s3)],
             [-(a5 * s23 + 2 * a6 * s3), -2 * a6 * s3, -a6 * s3],
             [-(a5 * s23 + a6 * s3), -a6 * s3, 0]]
    # Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2 with dM[k, i, j] = dM_ij/dq_k
    gamma = 0.5 * (np.einsum("kij->ijk", dM) + np.einsum("jik->ijk", dM) - dM)
    return gamma @ qd


def regressor(q, qd, r, a):
    """``Y_q`` with ``Y_q theta = M(q) a + C(q, qd) r``, shape (3, 6)."""
    s2, s3, s23 = np.sin(q[1]), np.sin(q[2]), np.sin(q[1] + q[2])
    c2, c3, c23 = np.cos(q[1]), np.cos(q[2]), np.cos(q[1] + q[2])
    w1, w2, w3 = qd
    r1, r2, r3 = r
    a0, a1, a2 = a
    ws = w1 + w2 + w3
    Y = np.zeros((3, 6))
    Y[0, 0] = a0
    Y[0, 1] = Y[1, 1] = a0 + a1
    Y[:, 2] = a0 + a1 + a2
    Y[0, 3] = 2 * c2 * a0 + c2 * a1 - s2 * w2 * r1 - s2 * (w1 + w2) * r2
    Y[1, 3] = c2 * a0 + s2 * w1 * r1
    Y[0, 4] = (2 * a0 + a1 + a2) * c23 - s23 * ((w2 + w3) * r1 + ws * (r2 + r3))
    Y[1, 4] = Y[2, 4] = c23 * a0 + s23 * w1 * r1
    Y[0, 5] = Y[1, 5] = (2 * a0 + 2 * a1 + a2) * c3 - s3 * (w3 * (r1 + r2) + ws * r3)
    Y[2, 5] = (a0 + a1) * c3 + s3 * (w1 + w2) * (r1 + r2)
    return Y


def task_regressor(q, qd, v, a, l):
    """``Y_x = J^-T Y_q(q, qd, J^-1 v, J^-1 (a - Jdot J^-1 v))``."""
    Ji = np.linalg.inv(jac(q, l))
    qr = Ji @ v
    qdr = Ji @ (a - jacdot(q, qd, l) @ qr)
    return Ji.T @ regressor(q, qd, qr, qdr)


def arm_qdd(q, qd, tau, th):
    return np.linalg.solve(mass(q, th), tau - coriolis(q, qd, th) @ qd)


def task_state(q, qd, l, xhome):
    J = jac(q, l)
    return fk(q, l) - xhome, J @ qd, J


def interaction_forces(md: Model, t, xm, vm, xs, vs):
    """``f_h = alpha_0(t) - alpha_m (xd_m + lambda x_m)``, ``f_e = alpha_s (xd_s + lambda x_s)``."""
    a0 = md.amp * np.sin(md.freq * t + md.phase) + md.bias
    return a0 - md.alpha_m * (vm + md.lam @ xm), md.alpha_s * (vs + md.lam @ xs)


def switch(md: Model, s):
    return np.sign(s) if md.switching == "sign" else np.clip(s / md.phi, -1.0, 1.0)


# ------------------------------------------------------------------ controllers


def master_law(md: Model, xm, vm, q, qd, fh, xs, fe, theta_hat):
    """``a_m``, ``f_m`` and ``theta_hat_dot`` of the printed adaptive impedance law."""
    a = np.linalg.solve(md.Md_m, fh - fe - md.Bd_m @ vm - md.Kd_m @ (xm - xs))
    Y = task_regressor(q, qd, vm, a, md.kin_m)
    f = Y @ theta_hat - fh
    theta_dot = -md.Gi @ (Y.T @ (vm + md.lam @ xm))
    return a, f, theta_dot


def slave_law(md: Model, xs, vs, q, qd, fe, xm, vm, am, sigma):
    """``f_s``, ``S`` and ``sigma_dot`` of the sliding-mode impedance law."""
    e, ed = xs - xm, vs - vm
    w = np.linalg.solve(md.Md_s, md.Bd_s @ ed + md.Kd_s @ e + fe)
    S = ed + sigma
    u = am - w - md.kg * switch(md, S)
    f = task_regressor(q, qd, vs, u, md.kin_s) @ md.theta_nom_s + fe
    return f, S, w


class SampledController:
    """Both controllers at the control rate: zero-order hold, forward-Euler state updates."""

    def __init__(self, md: Model):
        self.md = md
        self.theta_hat = md.theta0_m.copy()
        self.sigma = np.zeros(3)

    def __call__(self, t, y):
        """Joint torques ``(tau_m, tau_s)`` [N m] held over the tick starting at ``t``."""
        md = self.md
        qm, qdm, qs, qds = y[0:3], y[3:6], y[6:9], y[9:12]
        xm, vm, Jm = task_state(qm, qdm, md.kin_m, md.xhome_m)
        xs, vs, Js = task_state(qs, qds, md.kin_s, md.xhome_s)
        fh, fe = interaction_forces(md, t, xm, vm, xs, vs)
        am, f_m, theta_dot = master_law(md, xm, vm, qm, qdm, fh, xs, fe, self.theta_hat)
        self.theta_hat = np.clip(self.theta_hat + md.dt * theta_dot, md.tmin, md.tmax)
        f_s, _, w = slave_law(md, xs, vs, qs, qds, fe, xm, vm, am, self.sigma)
        self.sigma = self.sigma + md.dt * w
        return Jm.T @ f_m, Js.T @ f_s


def plant_rhs(md: Model, t, y, tau_m, tau_s):
    """Both arms with the commanded torques held and the interaction evaluated at ``(t, y)``."""
    qm, qdm, qs, qds = y[0:3], y[3:6], y[6:9], y[9:12]
    xm, vm, Jm = task_state(qm, qdm, md.kin_m, md.xhome_m)
    xs, vs, Js = task_state(qs, qds, md.kin_s, md.xhome_s)
    fh, fe = interaction_forces(md, t, xm, vm, xs, vs)
    return np.concatenate([qdm, arm_qdd(qm, qdm, tau_m + Jm.T @ fh, md.theta_m),
                           qds, arm_qdd(qs, qds, tau_s - Js.T @ fe, md.theta_s)])


def continuous_rhs(md: Model):
    """Right-hand side ``f(t, z)`` of the continuous-time closed loop,
    ``z = (q_m, qd_m, q_s, qd_s, theta_hat (6), sigma (3))``, shape (21,)."""

    def rhs(t, z):
        qm, qdm, qs, qds = z[0:3], z[3:6], z[6:9], z[9:12]
        theta_hat, sigma = z[12:18], z[18:21]
        xm, vm, Jm = task_state(qm, qdm, md.kin_m, md.xhome_m)
        xs, vs, Js = task_state(qs, qds, md.kin_s, md.xhome_s)
        fh, fe = interaction_forces(md, t, xm, vm, xs, vs)
        am, f_m, theta_dot = master_law(md, xm, vm, qm, qdm, fh, xs, fe, theta_hat)
        f_s, _, w = slave_law(md, xs, vs, qs, qds, fe, xm, vm, am, sigma)
        qddm = arm_qdd(qm, qdm, Jm.T @ (f_m + fh), md.theta_m)
        qdds = arm_qdd(qs, qds, Js.T @ (f_s - fe), md.theta_s)
        return np.concatenate([qdm, qddm, qds, qdds, theta_dot, w])

    return rhs


def continuous_initial_state(md: Model) -> np.ndarray:
    return np.concatenate([md.q0, md.theta0_m, np.zeros(3)])
