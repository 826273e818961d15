"""Position-position coupling for any task dimension, on chain arms
(``controllers.kind = "position-position"``).

The law of :mod:`bilateral.controllers.position_position` with ``d``-vectors: with ``e = x_s -
x_m``, ``u_m = K_p e + K_d (xd_s_est - xd_m) - B_m xd_m`` and ``u_s = -K_p e - K_d (xd_s -
xd_m) - B_s xd_s``; ``xd_s_est`` is the backward difference of the received ``x_s``. Each
``u`` becomes the command under ``compensation``: ``"none"`` ``f = u``; ``"coriolis"``
``f = u + Chat_x xd + ghat_x``; ``"inverse-dynamics"`` ``f = Mhat_x M_n^-1 u + Chat_x xd +
ghat_x`` (the chain's model, :mod:`.model`, gravity included; ``"none"`` leaves an arm under
gravity to sag). Matrices on a task of ``d != 3`` dimensions are one number times the
identity.
"""

from __future__ import annotations

import numpy as np

from ...modes import UNSET
from ..common import COMPENSATION_MODE
from ..layout import Layout
from .layout import constants, layouts
from .model import task_model_wrench_into
from .registry import NdBuilt, NdControllerPair, layout_constants, register_nd_pair
from .values import task_matrix, task_vector


def params(d: int, b: int) -> Layout:
    """The packed parameters of either side."""
    return Layout("nd position-position parameters", (
        ("kp", d * d, "coupling stiffness K_p, row-major [N/m]"),
        ("kd", d * d, "coupling damping K_d [N s/m]"),
        ("b", d, "the side's local damping, diagonal [N s/m]"),
        ("M_n_inv", d * d, "M_n^-1 [1/kg]"),
        ("theta", b, "the side's nominal base parameters"),
    ))


def build_nd_position_position(scenario, master, slave) -> NdBuilt:
    """Packed parameters and states of the position-position pair on chain arms."""
    spec = scenario.controllers.position_position
    d = master.task_dim
    key = "controllers.position_position"
    out = []
    for side, arm, b in (("master", master, spec.b_m), ("slave", slave, spec.b_s)):
        bvec = task_vector(f"{key}.b_{side[0]}", b, d)
        nb = arm.nominal.base.count
        out.append(params(d, nb).pack(
            kp=task_matrix(f"{key}.kp", spec.kp, d), kd=task_matrix(f"{key}.kd", spec.kd, d),
            b=bvec, M_n_inv=np.linalg.inv(task_matrix(f"{key}.M_n", spec.M_n, d)),
            theta=arm.nominal.theta))
    bm, bs = master.nominal.base.count, slave.nominal.base.count
    mstate = np.zeros(layouts(d, master.dof, bm, "master")["state"].size)
    mc = constants(d, master.dof, bm, "master")
    mstate[mc["ST_THETA"]:mc["ST_THETA"] + bm] = master.nominal.theta
    mstate[mc["ST_XR"]:mc["ST_XR"] + d] = master.true.task_position(master.q0)
    own = mc["ST_OWN"]
    mstate[own:own + d] = slave.true.task_position(slave.q0)  # the received x_s at t = 0
    mstate[own + d:own + 2 * d] = slave.true.task_jacobian(slave.q0) @ slave.qd0
    sstate = np.zeros(layouts(d, slave.dof, bs, "slave")["state"].size)
    code = {COMPENSATION_MODE.name: COMPENSATION_MODE.code(spec.compensation)}
    return NdBuilt(out[0], mstate, out[1], sstate, layout_constants(params(d, bm), "P_"),
                   layout_constants(params(d, bs), "P_"), master_modes=code, slave_modes=code)


COMPENSATION = UNSET  # the steps' mode (bilateral.modes), bound per scenario with the dimensions


def _command_into(q, qd, u, p, arm, f):
    """``f`` from ``u`` under the compensation ``COMPENSATION`` (see the module doc)."""
    if COMPENSATION == UNSET:
        raise ValueError("the position-position steps are templates: bind their mode "
                         "COMPENSATION (bilateral.loop.nd.assembly)")
    D = u.shape[0]
    a = arm.sc[5]
    for i in range(D):
        s = 0.0
        if COMPENSATION == 2:
            for j in range(D):
                s += p[P_M_N_INV + i * D + j] * u[j]
        a[i] = s
    if COMPENSATION == 0:
        for i in range(D):
            f[i] = u[i]
        return
    task_model_wrench_into(q, qd, a, p[P_THETA:P_THETA + arm.Yb.shape[1]], arm, f)
    if COMPENSATION == 1:
        for i in range(D):
            f[i] += u[i]


_command = _command_into  # the name the steps call (bound to a compiled copy per dimensions)
globals().update(constants(3, 3, 6, "master"))
globals().update(layout_constants(params(3, 6), "P_"))


def nd_pp_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the position-position master on a chain arm (``a_m = M_n^-1 u_m`` under
    ``"inverse-dynamics"``, 0 otherwise)."""
    arm = meas
    u, f = arm.sc[0], arm.sc[1]
    started = state[ST_OWN + 2 * D] != 0.0
    for i in range(D):
        xs = inputs[IN_XS + i]
        v = (xs - state[ST_OWN + i]) / dt if started else state[ST_OWN + D + i]
        state[ST_OWN + i] = xs
        state[ST_OWN + D + i] = v
        arm.sc[2, i] = v
    state[ST_OWN + 2 * D] = 1.0
    for i in range(D):
        s = -p[P_B + i] * inputs[IN_XD + i]
        for j in range(D):
            s += (p[P_KP + i * D + j] * (inputs[IN_XS + j] - inputs[IN_X + j])
                  + p[P_KD + i * D + j] * (arm.sc[2, j] - inputs[IN_XD + j]))
        u[i] = s
    _command(inputs[IN_Q:IN_Q + N], inputs[IN_QD:IN_QD + N], u, p, arm, f)
    for i in range(D):
        out[OUT_FM + i] = f[i]
        out[OUT_AM + i] = arm.sc[5, i] if COMPENSATION == 2 else 0.0
        state[ST_XR + i] = inputs[IN_X + i]


globals().update(constants(3, 3, 6, "slave"))


def _servo_slave_into(inputs, p, b, out, arm):
    """The position-servo slave's tick: ``u = K_p (x_m - x_s) + K_d (xd_m - xd_s) - B xd_s``,
    ``B`` the diagonal at offset ``b`` of ``p`` (none for ``b < 0``: position-force's slave),
    commanded under ``COMPENSATION`` (``_command``); ``f_s`` and ``S = 0`` into ``out``."""
    u, f = arm.sc[0], arm.sc[1]
    for i in range(D):
        s = -p[b + i] * inputs[IN_XD + i] if b >= 0 else 0.0
        for j in range(D):
            s += (p[P_KP + i * D + j] * (inputs[IN_XM + j] - inputs[IN_X + j])
                  + p[P_KD + i * D + j] * (inputs[IN_XDM + j] - inputs[IN_XD + j]))
        u[i] = s
    _command(inputs[IN_Q:IN_Q + N], inputs[IN_QD:IN_QD + N], u, p, arm, f)
    for i in range(D):
        out[OUT_FS + i] = f[i]
        out[OUT_S + i] = 0.0


_servo_slave = _servo_slave_into  # the name the slaves call (a compiled copy per dimensions)


def nd_pp_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the position-position slave on a chain arm (``S = 0``)."""
    _servo_slave(inputs, p, P_B, out, meas)


ND_POSITION_POSITION = register_nd_pair(NdControllerPair(
    name="position-position", summary="symmetric PD coupling on chain arms of any task "
                                      "dimension",
    build=build_nd_position_position, master_step=nd_pp_master_step,
    slave_step=nd_pp_slave_step, docs="docs/chain-loop.md", module=__name__,
    helpers={"_command": _command_into, "_servo_slave": _servo_slave_into},
    master_modes=(COMPENSATION_MODE,), slave_modes=(COMPENSATION_MODE,)))
