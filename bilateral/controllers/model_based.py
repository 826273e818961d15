"""Model-based nonlinear bilateral impedance control: the stand-in for the paper's [11]/[12].

The paper says its references [11] and [12] are nonlinear impedance schemes for teleoperation
that have "no method ... for uncertainties in manipulators", which "makes the controller highly
model based" (Section I). [12] could not be identified, so this pair is the honest member of
that family: **the same impedance targets as the proposed pair, realised by inverse dynamics on
the nominal model, with no adaptation and no sliding mode**. It is exactly what the paper's
contribution adds to, and nothing else.

Master (target impedance eq. 2, realised as eqs. 3-4 with the nominal model, never adapted)::

    a_m = M_dm^-1 (f_h - f_e - B_dm xd_m - K_dm (x_m - x_s))
    f_m = Mhat_m(q_m) a_m + Chat_m(q_m, qd_m) xd_m - f_h

Slave (target impedance eq. 6 of the error ``e_s = x_s - x_m``, realised by inverse dynamics;
this is the sliding-mode law of :mod:`.slave_sliding_mode` with ``K_g = 0``, where the
integral surface ``S`` no longer enters the command and is dropped)::

    u   = a_m - M_ds^-1 (B_ds ed_s + K_ds e_s + f_e)
    f_s = Mhat_s(q_s) u + Chat_s(q_s, qd_s) xd_s + f_e

``a_m`` is the master's commanded acceleration received over the channel (as for the proposed
slave). With exact models both arms obey their target impedances exactly (up to the zero-order
hold); with a model error ``theta = theta_nom + theta_tilde`` the master obeys
``M_dm xdd_m + B_dm xd_m + K_dm (x_m - x_s) = f_h - f_e + M_dm M_m^-1 Y_m theta_tilde`` and
nothing removes the last term: that is what the paper's adaptation law and sliding mode are for.

The impedance targets are read from the scenario's ``[controllers.master]`` and
``[controllers.slave]`` tables (``M_d``, ``B_d``, ``K_d``), so a comparison against the
proposed pair uses the same targets by construction.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..plants import initial_task_state
from .registry import BuiltControllers, ControllerPair, register_controller_pair

from .common import master_state_with_model, model_wrench_into, mv, pack_matrix, pack_model

# packed layout, master and slave alike
_MD, _BD, _KD, _MDI = 0, 9, 18, 27
_THETA = 36
_KIN = 42
N_PARAMS = 45


def _pack_impedance(M_d, B_d, K_d, theta, lengths) -> np.ndarray:
    p = np.zeros(N_PARAMS)
    md = pack_matrix(p, _MD, "M_d", M_d)
    pack_matrix(p, _BD, "B_d", B_d)
    pack_matrix(p, _KD, "K_d", K_d)
    p[_MDI:_MDI + 9] = np.linalg.inv(md).ravel()
    pack_model(p, _THETA, _KIN, theta, lengths)
    return p


@dataclass(frozen=True)
class ModelBasedMaster:
    """Parameters of the model-based impedance master.

    Parameters
    ----------
    M_d, B_d, K_d : float, array-like (3,) or (3, 3)
        Target inertia [kg], damping [N s/m], stiffness [N/m] of eq. (2) (rotational axis in the
        matching rotational units); symmetric positive definite.
    theta : array-like, shape (6,)
        The master's nominal base parameters [kg m^2] (the controller's model, never adapted).
    lengths : array-like, shape (3,)
        Link lengths [m].
    """

    M_d: object
    B_d: object
    K_d: object
    theta: object
    lengths: object
    packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "packed", _pack_impedance(self.M_d, self.B_d, self.K_d,
                                                           self.theta, self.lengths))

    def initial_state(self, x0) -> np.ndarray:
        """State at ``t = 0``: ``[0:6]`` the nominal ``theta`` (fixed), ``[6:9]`` ``x_m`` [m]."""
        return master_state_with_model(self.theta, x0)


@dataclass(frozen=True)
class ModelBasedSlave:
    """Parameters of the model-based impedance slave.

    Parameters
    ----------
    M_d, B_d, K_d : float, array-like (3,) or (3, 3)
        Target inertia [kg], damping [N s/m], stiffness [N/m] of the tracking error, eq. (6);
        symmetric positive definite.
    theta : array-like, shape (6,)
        The slave's nominal base parameters [kg m^2].
    lengths : array-like, shape (3,)
        Link lengths [m].
    """

    M_d: object
    B_d: object
    K_d: object
    theta: object
    lengths: object
    packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "packed", _pack_impedance(self.M_d, self.B_d, self.K_d,
                                                           self.theta, self.lengths))

    def initial_state(self) -> np.ndarray:
        """State at ``t = 0`` (unused by this slave): zeros."""
        from .layout import N_SLAVE_STATE

        return np.zeros(N_SLAVE_STATE)


@njit(cache=True)
def model_based_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the model-based master: writes ``f_m``, ``a_m`` into ``out``.

    ``state[6:9]`` is set to ``x_m`` [m] (logged as ``xr``); ``state[0:6]`` keeps the nominal
    parameters. Layouts in :mod:`.layout`.
    """
    x = inputs[0:3]
    xd = inputs[3:6]
    q = inputs[6:9]
    qd = inputs[9:12]
    fh = inputs[12:15]
    xs = inputs[15:18]
    fe = inputs[18:21]
    tmp = np.empty(3)
    rel = np.empty(3)
    a = np.empty(3)
    f = np.empty(3)
    for i in range(3):
        rel[i] = x[i] - xs[i]
    for i in range(3):
        tmp[i] = fh[i] - fe[i] - mv(p, _BD, xd, i) - mv(p, _KD, rel, i)
    for i in range(3):
        a[i] = mv(p, _MDI, tmp, i)
    model_wrench_into(q, qd, xd, a, p[_THETA:_THETA + 6], p[_KIN:_KIN + 3], f)
    for i in range(3):
        out[i] = f[i] - fh[i]
        out[3 + i] = a[i]
        state[6 + i] = x[i]


@njit(cache=True)
def model_based_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the model-based slave: writes ``f_s`` and ``S = 0`` into ``out``."""
    xs = inputs[0:3]
    xds = inputs[3:6]
    q = inputs[6:9]
    qd = inputs[9:12]
    fe = inputs[12:15]
    xm = inputs[15:18]
    xdm = inputs[18:21]
    am = inputs[21:24]
    e = np.empty(3)
    ed = np.empty(3)
    tmp = np.empty(3)
    u = np.empty(3)
    f = np.empty(3)
    for i in range(3):
        e[i] = xs[i] - xm[i]
        ed[i] = xds[i] - xdm[i]
    for i in range(3):
        tmp[i] = mv(p, _BD, ed, i) + mv(p, _KD, e, i) + fe[i]
    for i in range(3):
        u[i] = am[i] - mv(p, _MDI, tmp, i)
    model_wrench_into(q, qd, xds, u, p[_THETA:_THETA + 6], p[_KIN:_KIN + 3], f)
    for i in range(3):
        out[i] = f[i] + fe[i]
        out[3 + i] = 0.0


# ------------------------------------------------------------------ registration


def build_model_based(scenario, master, slave, interaction) -> BuiltControllers:
    """The model-based pair with the proposed pair's impedance targets (``M_d``, ``B_d``,
    ``K_d`` of ``[controllers.master]`` and ``[controllers.slave]``) on the nominal models."""
    ms, ss = scenario.controllers.master, scenario.controllers.slave
    m = ModelBasedMaster(ms.M_d, ms.B_d, ms.K_d, master.nominal.theta, master.nominal.kin)
    s = ModelBasedSlave(ss.M_d, ss.B_d, ss.K_d, slave.nominal.theta, slave.nominal.kin)
    xm0, _, _ = initial_task_state(scenario, master, slave)
    return BuiltControllers(m.packed, m.initial_state(xm0), s.packed, s.initial_state(), m, s)


IMPEDANCE_TARGETS = ("M_d", "B_d", "K_d")

MODEL_BASED = register_controller_pair(ControllerPair(
    name="model-based",
    summary="the proposed targets by inverse dynamics on the nominal model (no adaptation, "
            "no sliding mode)",
    reads={"master": IMPEDANCE_TARGETS, "slave": IMPEDANCE_TARGETS},
    build=build_model_based,
    master_step=model_based_master_step,
    slave_step=model_based_slave_step,
    docs="docs/baselines.md",
    module=__name__,
))
