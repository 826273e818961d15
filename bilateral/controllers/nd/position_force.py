"""Position-force control for any task dimension, on chain arms
(``controllers.kind = "position-force"``).

The law of :mod:`bilateral.controllers.position_force` with ``d``-vectors::

    f_m = -k_f f_e - B_m xd_m + ghat_x(q_m)                          (master)
    u_s = K_p (x_m - x_s) + K_d (xd_m - xd_s)                        (slave)
    f_s = compensated(u_s)

The slave's ``u_s`` becomes its command under ``compensation`` as for position-position
(:mod:`.position_position`: ``"none"``, ``"coriolis"``, ``"inverse-dynamics"``, the chain's
model, gravity included). The master uses no model of its dynamics; on an arm under gravity it
holds its own weight, ``ghat_x = J^-T g_hat(q)`` of its nominal model (what a haptic device's
own controller does; without that term the device would fall onto the operator's hand). On an
arm without gravity the term is not computed and the law is the planar one exactly: whether
the master holds its weight is the master step's mode ``GRAVITY`` (:data:`GRAVITY_MODE`,
:mod:`bilateral.modes`), derived from the master's nominal model (``master.gravity``) and
compiled in. Matrices on a task of ``d != 3`` dimensions are one number times the identity.
"""

from __future__ import annotations

import numpy as np

from ...modes import UNSET, Mode
from ..common import COMPENSATION_MODE
from ..layout import Layout
from .layout import constants, layouts
from .linalg import lu_solve_t_into
from .model import model_torque_into
from .position_position import _command_into, _servo_slave_into
from .registry import NdBuilt, NdControllerPair, layout_constants, register_nd_pair
from .values import task_matrix, task_vector


def master_params(d: int, b: int) -> Layout:
    """The nd position-force master's packed parameters (task of ``d`` dimensions, ``b``
    base parameters)."""
    return Layout("nd position-force master parameters", (
        ("k_f", 1, "force-scaling gain k_f [-]"),
        ("b", d, "the master's local damping B_m, diagonal [N s/m]"),
        ("theta", b, "the master's nominal base parameters (its weight; logged)"),
    ))


def slave_params(d: int, b: int) -> Layout:
    """The nd position-force slave's packed parameters."""
    return Layout("nd position-force slave parameters", (
        ("kp", d * d, "position gain K_p, row-major [N/m]"),
        ("kd", d * d, "velocity gain K_d, row-major [N s/m]"),
        ("M_n_inv", d * d, "M_n^-1 [1/kg]"),
        ("theta", b, "the slave's nominal base parameters"),
    ))


GRAVITY_MODE = Mode("GRAVITY", "master.gravity", ("off", "on"),
                    "whether the master holds its weight ghat_x (its nominal model has "
                    "gravity)")
GRAVITY = UNSET  # the master step's mode (bilateral.modes), bound per scenario


def build_nd_position_force(scenario, master, slave) -> NdBuilt:
    """Packed parameters and states of the position-force pair on chain arms ``master``,
    ``slave`` (:class:`~bilateral.robots.chain_arms.ChainArms`)."""
    spec = scenario.controllers.position_force
    key = "controllers.position_force"
    d = master.task_dim
    bm, bs = master.nominal.base.count, slave.nominal.base.count
    heavy = bool(np.any(np.asarray(master.nominal.model.gravity) != 0.0))
    mp = master_params(d, bm).pack(
        k_f=float(spec.k_f), b=task_vector(f"{key}.b_m", spec.b_m, d),
        theta=master.nominal.theta)
    sp = slave_params(d, bs).pack(
        kp=task_matrix(f"{key}.kp", spec.kp, d), kd=task_matrix(f"{key}.kd", spec.kd, d),
        M_n_inv=np.linalg.inv(task_matrix(f"{key}.M_n", spec.M_n, d)),
        theta=slave.nominal.theta)
    mstate = np.zeros(layouts(d, master.dof, bm, "master")["state"].size)
    mc = constants(d, master.dof, bm, "master")
    mstate[mc["ST_THETA"]:mc["ST_THETA"] + bm] = master.nominal.theta
    mstate[mc["ST_XR"]:mc["ST_XR"] + d] = master.true.task_position(master.q0)
    sstate = np.zeros(layouts(d, slave.dof, bs, "slave")["state"].size)
    return NdBuilt(mp, mstate, sp, sstate, layout_constants(master_params(d, bm), "P_"),
                   layout_constants(slave_params(d, bs), "P_"),
                   master_modes={GRAVITY_MODE.name: int(heavy)},
                   slave_modes={COMPENSATION_MODE.name: COMPENSATION_MODE.code(spec.compensation)})


# The steps read D, N, B and the IN_/OUT_/ST_/P_ offsets as globals, bound per set of
# dimensions by bilateral.loop.nd.assembly (these module-level values are the d = n = 3
# instance, for reading only).
globals().update(constants(3, 3, 6, "master"))
globals().update(layout_constants(master_params(3, 6), "P_"))


def nd_pf_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the force-reflecting master on a chain arm: ``f_m``, ``a_m = 0`` into
    ``out``, ``x_r = x_m`` into ``state``. Allocation-free."""
    if GRAVITY == UNSET:
        raise ValueError("nd_pf_master_step is a template: bind its mode GRAVITY "
                         "(bilateral.loop.nd.assembly)")
    arm = meas
    g = arm.sc[0]
    for i in range(D):
        g[i] = 0.0
    if GRAVITY == 1:  # ghat_x = J^-T Y_b(q, 0, 0) theta (n = d: the arm is square)
        zero = arm.qr
        for j in range(N):
            zero[j] = 0.0
        model_torque_into(inputs[IN_Q:IN_Q + N], zero, zero, p[P_THETA:P_THETA + B], arm,
                          arm.tq)
        lu_solve_t_into(arm.LU, arm.perm, arm.tq, arm.sc[7], g)
    kf = p[P_K_F]
    for i in range(D):
        out[OUT_FM + i] = (-kf * inputs[IN_FE + i] - p[P_B + i] * inputs[IN_XD + i]) + g[i]
        out[OUT_AM + i] = 0.0
        state[ST_XR + i] = inputs[IN_X + i]


globals().update(constants(3, 3, 6, "slave"))
globals().update(layout_constants(slave_params(3, 6), "P_"))
_servo_slave = _servo_slave_into  # the name the slave calls (a compiled copy per dimensions)


def nd_pf_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the position-servo slave on a chain arm: ``f_s``, ``S = 0`` into ``out``.
    Allocation-free."""
    _servo_slave(inputs, p, -1, out, meas)  # no local damping


ND_POSITION_FORCE = register_nd_pair(NdControllerPair(
    name="position-force", summary="position servo slave, force-reflecting master, on chain "
                                   "arms of any task dimension",
    build=build_nd_position_force, master_step=nd_pf_master_step,
    slave_step=nd_pf_slave_step, docs="docs/chain-loop.md", module=__name__,
    helpers={"_command": _command_into, "_servo_slave": _servo_slave_into},
    master_modes=(GRAVITY_MODE,),
    slave_modes=(COMPENSATION_MODE,)))
