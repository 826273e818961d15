"""Turn a scenario's controller section into packed parameters for the compiled loop."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dispatch import MASTER_IMPEDANCE, SLAVE_SLIDING_MODE
from .master_impedance import MasterImpedance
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


BUILDERS = {"proposed": build_proposed}


def build_controllers(scenario, master_arms, slave_arms, interaction) -> BuiltControllers:
    """The controller pair named by ``scenario.controllers.kind``."""
    return BUILDERS[scenario.controllers.kind](scenario, master_arms, slave_arms, interaction)
