"""Lawrence's four-channel architecture for any task dimension, on chain arms
(``controllers.kind = "four-channel"``).

The law of :mod:`bilateral.controllers.four_channel` (its module doc derives it) with
``d``-vectors: each arm is linearised by inverse dynamics on its nominal chain model
(:mod:`.model`, gravity included), so that ``M_n xdd_m = tau_m + f_h`` and ``M_n xdd_s = tau_s
- f_e`` with exact models, and::

    a_m = xdd_s_est + M_n^-1 [B_m (xd_s_est - xd_m) + K_m (x_s - x_m) + (1 + c6)(f_h - f_e)]
    f_m = Y_x(q_m, qd_m, a_m) theta_m - f_h
    a_s = a + M_n^-1 [B_s (xd_m - xd_s) + K_s (x_m - x_s) - (1 + c5) f_e]
    f_s = Y_x(q_s, qd_s, a_s) theta_s + f_e

where ``a = a_m + (1 + c5) M_n^-1 f_h`` is what the master sends in the packet's acceleration
slot (logged as ``am``), and ``xd_s_est``, ``xdd_s_est`` are backward differences of the
received ``x_s`` (the master state's ``own`` group: the previous ``x_s``, the previous velocity
estimate, a start flag). Matrices on a task of ``d != 3`` dimensions are one number times the
identity. As on the planar arm, the architecture needs nominal masses that err on the light
side (``docs/baselines.md``).
"""

from __future__ import annotations

import numpy as np

from ..layout import Layout
from .layout import constants, layouts
from .model import task_model_wrench_into
from .registry import NdBuilt, NdControllerPair, layout_constants, register_nd_pair
from .values import task_matrix


def params(d: int, b: int) -> Layout:
    """The packed parameters of either side (task of ``d`` dimensions, ``b`` base
    parameters)."""
    return Layout("nd four-channel parameters", (
        ("K", d * d, "the side's local stiffness K_m or K_s, row-major [N/m]"),
        ("B", d * d, "the side's local damping B_m or B_s, row-major [N s/m]"),
        ("M_n_inv", d * d, "M_n^-1 of both linearised arms [1/kg]"),
        ("c5", 1, "local force feedback C_5 of the slave, on f_e [-]"),
        ("c6", 1, "local force feedback C_6 of the master, on f_h [-]"),
        ("theta", b, "the side's nominal base parameters"),
    ))


def build_nd_four_channel(scenario, master, slave) -> NdBuilt:
    """Packed parameters and states of the four-channel pair on chain arms ``master``,
    ``slave`` (:class:`~bilateral.robots.chain_arms.ChainArms`)."""
    spec = scenario.controllers.four_channel
    key = "controllers.four_channel"
    d = master.task_dim
    c5, c6 = float(spec.c5), float(spec.c6)  # checked by the spec (>= -1, not both -1)
    mn_inv = np.linalg.inv(task_matrix(f"{key}.M_n", spec.M_n, d))
    out = []
    for side, arm in (("m", master), ("s", slave)):
        out.append(params(d, arm.nominal.base.count).pack(
            K=task_matrix(f"{key}.K_{side}", getattr(spec, f"K_{side}"), d),
            B=task_matrix(f"{key}.B_{side}", getattr(spec, f"B_{side}"), d),
            M_n_inv=mn_inv, c5=c5, c6=c6, theta=arm.nominal.theta))
    bm, bs = master.nominal.base.count, slave.nominal.base.count
    mstate = np.zeros(layouts(d, master.dof, bm, "master")["state"].size)
    mc = constants(d, master.dof, bm, "master")
    mstate[mc["ST_THETA"]:mc["ST_THETA"] + bm] = master.nominal.theta
    mstate[mc["ST_XR"]:mc["ST_XR"] + d] = master.true.task_position(master.q0)
    own = mc["ST_OWN"]
    mstate[own:own + d] = slave.true.task_position(slave.q0)  # the received x_s at t = 0
    mstate[own + d:own + 2 * d] = slave.true.task_jacobian(slave.q0) @ slave.qd0
    sstate = np.zeros(layouts(d, slave.dof, bs, "slave")["state"].size)
    return NdBuilt(out[0], mstate, out[1], sstate, layout_constants(params(d, bm), "P_"),
                   layout_constants(params(d, bs), "P_"))


# The steps read D, N, B and the IN_/OUT_/ST_/P_ offsets as globals, bound per set of
# dimensions by bilateral.loop.nd.assembly (these module-level values are the d = n = 3
# instance, for reading only).
globals().update(constants(3, 3, 6, "master"))
globals().update(layout_constants(params(3, 6), "P_"))


def nd_4ch_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the four-channel master on a chain arm: ``f_m`` and the packet's
    acceleration ``a_m + M_n^-1 (1 + c5) f_h`` into ``out``; the differentiator of the
    received ``x_s`` and ``x_r = x_m`` into ``state``. Allocation-free."""
    arm = meas
    vs, acs, w, a, f = arm.sc[0], arm.sc[1], arm.sc[2], arm.sc[3], arm.sc[4]
    first = state[ST_OWN + 2 * D] == 0.0
    for i in range(D):
        xs = inputs[IN_XS + i]
        if first:
            vs[i] = state[ST_OWN + D + i]
            acs[i] = 0.0
        else:
            vs[i] = (xs - state[ST_OWN + i]) / dt
            acs[i] = (vs[i] - state[ST_OWN + D + i]) / dt
        state[ST_OWN + i] = xs
        state[ST_OWN + D + i] = vs[i]
    state[ST_OWN + 2 * D] = 1.0
    g6 = 1.0 + p[P_C6]
    g3 = 1.0 + p[P_C5]
    for i in range(D):
        s = 0.0
        for j in range(D):
            s += p[P_B + i * D + j] * (vs[j] - inputs[IN_XD + j])
        k = 0.0
        for j in range(D):
            k += p[P_K + i * D + j] * (inputs[IN_XS + j] - inputs[IN_X + j])
        w[i] = s + k + g6 * (inputs[IN_FH + i] - inputs[IN_FE + i])
    for i in range(D):
        s = 0.0
        for j in range(D):
            s += p[P_M_N_INV + i * D + j] * w[j]
        a[i] = acs[i] + s
    task_model_wrench_into(inputs[IN_Q:IN_Q + N], inputs[IN_QD:IN_QD + N], a,
                           p[P_THETA:P_THETA + B], arm, f)
    for i in range(D):
        s = 0.0
        for j in range(D):
            s += p[P_M_N_INV + i * D + j] * inputs[IN_FH + j]
        out[OUT_FM + i] = f[i] - inputs[IN_FH + i]
        out[OUT_AM + i] = a[i] + g3 * s
        state[ST_XR + i] = inputs[IN_X + i]


globals().update(constants(3, 3, 6, "slave"))


def nd_4ch_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the four-channel slave on a chain arm: ``f_s``, ``S = 0`` into ``out``.
    Allocation-free."""
    arm = meas
    w, a, f = arm.sc[0], arm.sc[1], arm.sc[2]
    g3 = 1.0 + p[P_C5]
    for i in range(D):
        s = 0.0
        for j in range(D):
            s += p[P_B + i * D + j] * (inputs[IN_XDM + j] - inputs[IN_XD + j])
        k = 0.0
        for j in range(D):
            k += p[P_K + i * D + j] * (inputs[IN_XM + j] - inputs[IN_X + j])
        w[i] = s + k - g3 * inputs[IN_FE + i]
    for i in range(D):
        s = 0.0
        for j in range(D):
            s += p[P_M_N_INV + i * D + j] * w[j]
        a[i] = inputs[IN_AM + i] + s
    task_model_wrench_into(inputs[IN_Q:IN_Q + N], inputs[IN_QD:IN_QD + N], a,
                           p[P_THETA:P_THETA + B], arm, f)
    for i in range(D):
        out[OUT_FS + i] = f[i] + inputs[IN_FE + i]
        out[OUT_S + i] = 0.0


ND_FOUR_CHANNEL = register_nd_pair(NdControllerPair(
    name="four-channel", summary="Lawrence's four-channel architecture, transparency-optimal, "
                                 "on chain arms of any task dimension",
    build=build_nd_four_channel, master_step=nd_4ch_master_step,
    slave_step=nd_4ch_slave_step, docs="docs/chain-loop.md", module=__name__))
