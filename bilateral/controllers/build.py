"""Turn a scenario's controller section into packed parameters for the compiled loop."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dispatch import (
    MASTER_FOUR_CHANNEL,
    MASTER_IMPEDANCE,
    MASTER_MODEL_BASED,
    MASTER_POSITION_FORCE,
    MASTER_POSITION_POSITION,
    SLAVE_FOUR_CHANNEL,
    SLAVE_MODEL_BASED,
    SLAVE_POSITION_FORCE,
    SLAVE_POSITION_POSITION,
    SLAVE_SLIDING_MODE,
)
from .four_channel import FourChannel
from .master_impedance import MasterImpedance
from .model_based import ModelBasedMaster, ModelBasedSlave
from .position_force import PositionForce
from .position_position import PositionPosition
from .slave_sliding_mode import SlidingModeImpedance


@dataclass(frozen=True)
class BuiltControllers:
    """Kind codes, packed parameters and initial states of a controller pair."""

    master_kind: int
    master_params: np.ndarray
    master_state0: np.ndarray
    slave_kind: int
    slave_params: np.ndarray
    slave_state0: np.ndarray
    master: object = None
    slave: object = None


def _q0(arm_spec) -> np.ndarray:
    return np.asarray(arm_spec.q0 if arm_spec.q0 is not None else arm_spec.home, dtype=float)


def _initial_task(scenario, master_arms, slave_arms):
    """``x_m(0)`` [m], ``x_s(0)`` [m] and ``xd_s(0)`` [m/s] of the scenario's initial state."""
    qm0, qs0 = _q0(scenario.master), _q0(scenario.slave)
    xm0 = master_arms.true.task_position(qm0)
    xs0 = slave_arms.true.task_position(qs0)
    xds0 = slave_arms.true.joint_to_task_velocity(qs0, np.asarray(scenario.slave.qd0, float))
    return xm0, xs0, xds0


def build_proposed(scenario, master_arms, slave_arms, interaction) -> BuiltControllers:
    """The paper's pair: adaptive impedance master, sliding-mode impedance slave."""
    ms, ss = scenario.controllers.master, scenario.controllers.slave
    theta0 = master_arms.nominal.theta if ms.theta0 is None else np.asarray(ms.theta0, float)
    master = MasterImpedance(
        M_d=ms.M_d, B_d=ms.B_d, K_d=ms.K_d, theta0=theta0, lengths=master_arms.nominal.kin,
        adaptation=ms.adaptation, gamma=ms.gamma, lam=scenario.interaction.lam,
        lambda_r=ms.lambda_r, k_d=ms.k_d, projection=ms.projection, theta_min=ms.theta_min,
        theta_max=ms.theta_max)
    slave = SlidingModeImpedance(
        M_d=ss.M_d, B_d=ss.B_d, K_d=ss.K_d, theta=slave_arms.nominal.theta,
        lengths=slave_arms.nominal.kin, k_g=ss.k_g, switching=ss.switching, phi=ss.phi)
    x0 = master_arms.true.task_position(scenario.master.q0 or scenario.master.home)
    return BuiltControllers(MASTER_IMPEDANCE, master.packed, master.initial_state(x0),
                            SLAVE_SLIDING_MODE, slave.packed, slave.initial_state(),
                            master, slave)


def build_model_based(scenario, master_arms, slave_arms, interaction) -> BuiltControllers:
    """Model-based impedance pair: the proposed targets by inverse dynamics on the nominal
    model, no adaptation, no sliding mode (``bilateral.controllers.model_based``)."""
    ms, ss = scenario.controllers.master, scenario.controllers.slave
    master = ModelBasedMaster(ms.M_d, ms.B_d, ms.K_d, master_arms.nominal.theta,
                              master_arms.nominal.kin)
    slave = ModelBasedSlave(ss.M_d, ss.B_d, ss.K_d, slave_arms.nominal.theta,
                            slave_arms.nominal.kin)
    xm0, _, _ = _initial_task(scenario, master_arms, slave_arms)
    return BuiltControllers(MASTER_MODEL_BASED, master.packed, master.initial_state(xm0),
                            SLAVE_MODEL_BASED, slave.packed, slave.initial_state(),
                            master, slave)


def build_position_position(scenario, master_arms, slave_arms, interaction) -> BuiltControllers:
    """Position-position pair (``bilateral.controllers.position_position``)."""
    spec = scenario.controllers.position_position
    pair = PositionPosition(spec.kp, spec.kd, spec.b_m, spec.b_s, spec.compensation, spec.M_n,
                            master_arms.nominal.theta, slave_arms.nominal.theta,
                            master_arms.nominal.kin, slave_arms.nominal.kin)
    xm0, xs0, xds0 = _initial_task(scenario, master_arms, slave_arms)
    return BuiltControllers(MASTER_POSITION_POSITION, pair.master_packed,
                            pair.master_initial_state(xm0, xs0, xds0),
                            SLAVE_POSITION_POSITION, pair.slave_packed,
                            pair.slave_initial_state(), pair, pair)


def build_position_force(scenario, master_arms, slave_arms, interaction) -> BuiltControllers:
    """Position-force pair (``bilateral.controllers.position_force``)."""
    spec = scenario.controllers.position_force
    pair = PositionForce(spec.kp, spec.kd, spec.k_f, spec.b_m, spec.compensation, spec.M_n,
                         master_arms.nominal.theta, slave_arms.nominal.theta,
                         slave_arms.nominal.kin)
    xm0, _, _ = _initial_task(scenario, master_arms, slave_arms)
    return BuiltControllers(MASTER_POSITION_FORCE, pair.master_packed,
                            pair.master_initial_state(xm0), SLAVE_POSITION_FORCE,
                            pair.slave_packed, pair.slave_initial_state(), pair, pair)


def build_four_channel(scenario, master_arms, slave_arms, interaction) -> BuiltControllers:
    """Lawrence's four-channel pair (``bilateral.controllers.four_channel``)."""
    spec = scenario.controllers.four_channel
    pair = FourChannel(spec.K_m, spec.B_m, spec.K_s, spec.B_s, spec.M_n, spec.c5, spec.c6,
                       master_arms.nominal.theta, slave_arms.nominal.theta,
                       master_arms.nominal.kin, slave_arms.nominal.kin)
    xm0, xs0, xds0 = _initial_task(scenario, master_arms, slave_arms)
    return BuiltControllers(MASTER_FOUR_CHANNEL, pair.master_packed,
                            pair.master_initial_state(xm0, xs0, xds0), SLAVE_FOUR_CHANNEL,
                            pair.slave_packed, pair.slave_initial_state(), pair, pair)


BUILDERS = {
    "proposed": build_proposed,
    "model-based": build_model_based,
    "position-position": build_position_position,
    "position-force": build_position_force,
    "four-channel": build_four_channel,
}


def build_controllers(scenario, master_arms, slave_arms, interaction) -> BuiltControllers:
    """The controller pair named by ``scenario.controllers.kind``."""
    return BUILDERS[scenario.controllers.kind](scenario, master_arms, slave_arms, interaction)
