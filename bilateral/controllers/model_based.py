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

Master and slave pack their parameters alike, by :data:`PARAMS` (listed below, generated from
its declaration). The master's state holds the nominal ``theta`` (fixed) and ``x_r = x_m``; the
slave's is unused.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..plants import initial_task_state
from .registry import BuiltControllers, ControllerPair, register_controller_pair

from .common import (
    IMPEDANCE_GROUPS, MODEL_GROUPS, differences_into, impedance_values, master_state_with_model,
    model_of, model_values, model_wrench_into, mv,
)
from .layout import N_SLAVE_STATE, Layout, with_layouts
from .vectors import (
    ZERO3, add3, master_input_views, slave_input_views, sub3, write_master, write_slave,
)

PARAMS = Layout("model-based parameters, master and slave alike",
                (*IMPEDANCE_GROUPS, *MODEL_GROUPS))
"""The packed parameters of either side (``packed`` of :class:`ModelBasedMaster` and
:class:`ModelBasedSlave`)."""

_P = PARAMS.offset
_MD, _BD, _KD, _MDI = _P["M_d"], _P["B_d"], _P["K_d"], _P["M_d_inv"]
_THETA, _KIN = _P["theta"], _P["lengths"]
N_PARAMS = PARAMS.size


@dataclass(frozen=True)
class _ImpedanceOnModel:
    """The parameters both sides have: impedance targets and the nominal model, packed."""

    M_d: object
    B_d: object
    K_d: object
    theta: object
    lengths: object
    packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "packed", PARAMS.pack(
            **impedance_values(self.M_d, self.B_d, self.K_d),
            **model_values(self.theta, self.lengths)))


@dataclass(frozen=True)
class ModelBasedMaster(_ImpedanceOnModel):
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

    def initial_state(self, x0) -> np.ndarray:
        """State at ``t = 0``: ``theta`` the nominal parameters (fixed), ``xr`` ``x_m`` [m]."""
        return master_state_with_model(self.theta, x0)


@dataclass(frozen=True)
class ModelBasedSlave(_ImpedanceOnModel):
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

    def initial_state(self) -> np.ndarray:
        """State at ``t = 0`` (unused by this slave): zeros."""
        return np.zeros(N_SLAVE_STATE)


@njit(cache=True)
def model_based_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the model-based master: writes ``f_m``, ``a_m`` into ``out``.

    The state's ``xr`` is set to ``x_m`` [m]; its ``theta`` keeps the nominal parameters.
    Layouts in :mod:`.layout`.
    """
    x, xd, q, qd, fh, xs, fe = master_input_views(inputs)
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
    theta, kin = model_of(p, _THETA, _KIN)
    model_wrench_into(q, qd, xd, a, theta, kin, f)
    write_master(out, state, sub3(f, fh), a, x)


@njit(cache=True)
def model_based_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the model-based slave: writes ``f_s`` and ``S = 0`` into ``out``."""
    xs, xds, q, qd, fe, xm, xdm, am = slave_input_views(inputs)
    e = np.empty(3)
    ed = np.empty(3)
    tmp = np.empty(3)
    u = np.empty(3)
    f = np.empty(3)
    differences_into(xs, xm, xds, xdm, e, ed)
    for i in range(3):
        tmp[i] = mv(p, _BD, ed, i) + mv(p, _KD, e, i) + fe[i]
    for i in range(3):
        u[i] = am[i] - mv(p, _MDI, tmp, i)
    theta, kin = model_of(p, _THETA, _KIN)
    model_wrench_into(q, qd, xds, u, theta, kin, f)
    write_slave(out, add3(f, fe), ZERO3)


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


__doc__ = with_layouts(__doc__, PARAMS)
