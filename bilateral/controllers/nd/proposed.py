"""The paper's pair for any task dimension: adaptive impedance master (eq. 4), sliding-mode
impedance slave (eqs. 6-8), on chain arms (``controllers.kind = "proposed"``).

The laws are those of :mod:`bilateral.controllers.master_impedance` and
:mod:`bilateral.controllers.slave_sliding_mode` with ``d``-vectors and the chain's task-space
model (:mod:`.model`): ``f_m = Y_x(q, qd, a_m) theta_hat - f_h`` with ``Y_x theta = J^-T
(Y_b(q, qd, qdd_r) theta + A qdd_r + D qd)``, ``qdd_r = J^-1 (a_m - Jdot qd)``, and the printed
law ``theta_hat_dot = -Gamma^-1 Y_x^T (xd_m + lambda x_m)`` on the base parameters; the slave's
``f_s = Y_x(q_s, qd_s, u) theta_nom + f_e``. Both models include gravity (a chain arm's
regressor does), so the targets hold on an arm under gravity too.

Restrictions on chain arms (refused in one line when the scenario is run):
``adaptation = "reference"`` (its law needs ``C(q, qd) v`` for a ``v`` other than ``qd``, which
the RNEA regressor does not give); ``theta0``, ``theta_min``, ``theta_max`` (sized for the
planar arm's six parameters; the estimate starts at the nominal base parameters, the box is
``[theta0 - 9 |theta0|, theta0 + 9 |theta0|]``, which is ``[0.1 theta0, 10 theta0]`` for a
positive parameter); matrices on a task of ``d != 3`` dimensions are one number times the
identity.
"""

from __future__ import annotations

import numpy as np

from ...errors import ParameterError
from ...modes import UNSET
from ...validation import as_array
from ..layout import Layout
from ..master_impedance import ADAPTATION_MODE, PROJECTION_MODE
from ..slave_sliding_mode import SWITCHING_MODE, _switch
from .layout import constants, layouts
from .model import regressor_t_into, task_model_wrench_into
from .registry import NdBuilt, NdControllerPair, layout_constants, register_nd_pair
from .values import task_matrix, task_vector


def master_params(d: int, b: int) -> Layout:
    """The nd master's packed parameters for a task of ``d`` dimensions, ``b`` base
    parameters."""
    return Layout("nd master impedance parameters", (
        ("M_d", d * d, "target inertia M_d, row-major [kg]"),
        ("B_d", d * d, "target damping B_d [N s/m]"),
        ("K_d", d * d, "target stiffness K_d [N/m]"),
        ("M_d_inv", d * d, "M_d^-1 [1/kg]"),
        ("gamma_inv", b, "the diagonal of Gamma^-1 (Gamma = gamma I on chain arms)"),
        ("lam", d * d, "lambda of r_m = xd_m + lambda x_m [1/s]"),
        ("theta_min", b, "lower bound of the projection box"),
        ("theta_max", b, "upper bound of the projection box"),
    ))


def slave_params(d: int, b: int) -> Layout:
    """The nd slave's packed parameters."""
    return Layout("nd sliding-mode parameters", (
        ("M_d", d * d, "target inertia M_ds [kg]"),
        ("B_d", d * d, "target damping B_ds [N s/m]"),
        ("K_d", d * d, "target stiffness K_ds [N/m]"),
        ("M_d_inv", d * d, "M_ds^-1 [1/kg]"),
        ("k_g", d, "switching gains, the diagonal of K_g [m/s^2]"),
        ("phi", 1, "boundary-layer width [m/s]"),
        ("theta", b, "the slave's nominal base parameters"),
    ))


def _impedance(key, spec, d):
    md = task_matrix(f"{key}.M_d", spec.M_d, d)
    return {"M_d": md, "B_d": task_matrix(f"{key}.B_d", spec.B_d, d),
            "K_d": task_matrix(f"{key}.K_d", spec.K_d, d), "M_d_inv": np.linalg.inv(md)}


def _gamma_inv(value, b):
    g = np.asarray(value, dtype=float)
    if g.ndim != 0:
        raise ParameterError(f"controllers.master.gamma: expected one number on a chain arm "
                             f"(Gamma = gamma I over its {b} base parameters), got {value!r}")
    return np.full(b, 1.0 / float(g))


def build_nd_proposed(scenario, master, slave) -> NdBuilt:
    """Packed parameters and states of the paper's pair on chain arms ``master``, ``slave``."""
    ms, ss = scenario.controllers.master, scenario.controllers.slave
    d = master.task_dim
    bm, bs = master.nominal.base.count, slave.nominal.base.count
    if ms.adaptation == "reference":
        raise ParameterError(
            "controllers.master.adaptation: 'reference' is not available on chain arms (its "
            "law needs C(q, qd) v for v other than qd); expected 'paper' or 'off'")
    for key in ("theta0", "theta_min", "theta_max"):
        if getattr(ms, key) is not None:
            raise ParameterError(
                f"controllers.master.{key}: not available on chain arms (sized for the planar "
                f"arm's 6 parameters; the chain's {bm} base parameters start at the nominal "
                "model's); expected it unset")
    theta0 = master.nominal.theta
    spread = 9.0 * np.abs(theta0)
    mp = master_params(d, bm).pack(
        **_impedance("controllers.master", ms, d),
        gamma_inv=_gamma_inv(ms.gamma, bm),
        lam=task_matrix("interaction.lambda", scenario.interaction.lam, d),
        theta_min=theta0 - spread, theta_max=theta0 + spread)
    mstate = np.zeros(layouts(d, master.dof, bm, "master")["state"].size)
    mc = constants(d, master.dof, bm, "master")
    mstate[mc["ST_THETA"]:mc["ST_THETA"] + bm] = theta0
    mstate[mc["ST_XR"]:mc["ST_XR"] + d] = master.true.task_position(master.q0)
    sp = slave_params(d, bs).pack(
        **_impedance("controllers.slave", ss, d),
        k_g=task_vector("controllers.slave.k_g", ss.k_g, d),
        phi=float(ss.phi),
        theta=as_array("theta", slave.nominal.theta, (bs,)))
    sstate = np.zeros(layouts(d, slave.dof, bs, "slave")["state"].size)
    return NdBuilt(mp, mstate, sp, sstate, layout_constants(master_params(d, bm), "P_"),
                   layout_constants(slave_params(d, bs), "P_"),
                   master_modes={ADAPTATION_MODE.name: ADAPTATION_MODE.code(ms.adaptation),
                                 PROJECTION_MODE.name: int(bool(ms.projection))},
                   slave_modes={SWITCHING_MODE.name: SWITCHING_MODE.code(ss.switching)})


# The steps read D, N, B and the IN_/OUT_/ST_/P_ offsets as globals, bound per set of
# dimensions by bilateral.loop.nd.assembly (these module-level values are the d = n = 3
# instance, for reading only), and their modes ADAPTATION, PROJECTION (master) and SWITCHING
# (slave), bound per scenario (bilateral.modes; UNSET here: the template refuses to run).
ADAPTATION = PROJECTION = SWITCHING = UNSET
globals().update(constants(3, 3, 6, "master"))
globals().update(layout_constants(master_params(3, 6), "P_"))


def nd_master_impedance_step(t, state, inputs, p, dt, out, meas):
    """One tick of the master on a chain arm: ``f_m``, ``a_m`` into ``out``; ``theta_hat``
    (printed law, if ``ADAPTATION`` is not off) and ``x_r = x_m`` into ``state``.
    Allocation-free."""
    if ADAPTATION == UNSET or PROJECTION == UNSET:
        raise ValueError("nd_master_impedance_step is a template: bind its modes "
                         "(bilateral.loop.nd.assembly)")
    arm = meas
    e = arm.sc[0]
    for i in range(D):
        s = inputs[IN_FH + i] - inputs[IN_FE + i]
        for j in range(D):
            s -= (p[P_B_D + i * D + j] * inputs[IN_XD + j]
                  + p[P_K_D + i * D + j] * (inputs[IN_X + j] - inputs[IN_XS + j]))
        e[i] = s
    for i in range(D):
        a = 0.0
        for j in range(D):
            a += p[P_M_D_INV + i * D + j] * e[j]
        out[OUT_AM + i] = a
    q = inputs[IN_Q:IN_Q + N]
    qd = inputs[IN_QD:IN_QD + N]
    theta = state[ST_THETA:ST_THETA + B]
    f = arm.sc[1]
    task_model_wrench_into(q, qd, out[OUT_AM:OUT_AM + D], theta, arm, f)
    for i in range(D):
        out[OUT_FM + i] = f[i] - inputs[IN_FH + i]
        state[ST_XR + i] = inputs[IN_X + i]
    if ADAPTATION != 0:
        r = arm.sc[2]
        for i in range(D):
            s = inputs[IN_XD + i]
            for j in range(D):
                s += p[P_LAM + i * D + j] * inputs[IN_X + j]
            r[i] = s
        g = arm.gb
        regressor_t_into(arm, r, g)
        for k in range(B):
            th = theta[k] - dt * (p[P_GAMMA_INV + k] * g[k])  # Gamma^-1 diagonal
            if PROJECTION != 0:
                lo, hi = p[P_THETA_MIN + k], p[P_THETA_MAX + k]
                th = lo if th < lo else (hi if th > hi else th)
            theta[k] = th


globals().update(constants(3, 3, 6, "slave"))
globals().update(layout_constants(slave_params(3, 6), "P_"))


def nd_sliding_mode_step(t, state, inputs, p, dt, out, meas):
    """One tick of the slave on a chain arm: ``f_s``, ``S`` into ``out``; the integral of
    eq. (7) (the state's ``own`` group) into ``state``, switching by ``SWITCHING``.
    Allocation-free."""
    if SWITCHING == UNSET:
        raise ValueError("nd_sliding_mode_step is a template: bind its mode "
                         "(bilateral.loop.nd.assembly)")
    arm = meas
    e, ed, w, u = arm.sc[0], arm.sc[1], arm.sc[2], arm.sc[3]
    for i in range(D):
        e[i] = inputs[IN_X + i] - inputs[IN_XM + i]
        ed[i] = inputs[IN_XD + i] - inputs[IN_XDM + i]
    for i in range(D):
        s = inputs[IN_FE + i]
        for j in range(D):
            s += p[P_B_D + i * D + j] * ed[j] + p[P_K_D + i * D + j] * e[j]
        u[i] = s
    phi = p[P_PHI]
    for i in range(D):
        s = 0.0
        for j in range(D):
            s += p[P_M_D_INV + i * D + j] * u[j]
        w[i] = s
    for i in range(D):
        S = ed[i] + state[ST_OWN + i]
        out[OUT_S + i] = S
        u[i] = inputs[IN_AM + i] - w[i] - p[P_K_G + i] * _switch(S, SWITCHING, phi)
    q = inputs[IN_Q:IN_Q + N]
    qd = inputs[IN_QD:IN_QD + N]
    f = arm.sc[4]
    task_model_wrench_into(q, qd, u, p[P_THETA:P_THETA + B], arm, f)
    for i in range(D):
        out[OUT_FS + i] = f[i] + inputs[IN_FE + i]
        state[ST_OWN + i] += dt * w[i]


ND_PROPOSED = register_nd_pair(NdControllerPair(
    name="proposed", summary="the paper's pair on chain arms of any task dimension",
    build=build_nd_proposed, master_step=nd_master_impedance_step,
    slave_step=nd_sliding_mode_step, docs="docs/chain-loop.md", module=__name__,
    master_modes=(ADAPTATION_MODE, PROJECTION_MODE), slave_modes=(SWITCHING_MODE,)))
