"""The paper's controller pair: the adaptive impedance master (eq. 4,
:mod:`.master_impedance`) and the sliding-mode impedance slave (eqs. 6-8,
:mod:`.slave_sliding_mode`), registered as ``controllers.kind = "proposed"``.

Reads ``[controllers.master]`` (:class:`~.master_impedance.MasterSpec`) and
``[controllers.slave]`` (:class:`~.slave_sliding_mode.SlaveSpec`); the master's ``lambda`` is
the interaction's (``interaction.lambda``), as in the paper.
"""

from __future__ import annotations

import numpy as np

from ..plants import initial_joint_state
from .master_impedance import (
    ADAPTATION_MODE, PROJECTION_MODE, MasterImpedance, MasterSpec, master_impedance_step_trig,
)
from .registry import (
    BuiltControllers, ControllerPair, ControllerTable, register_controller_pair,
)
from .slave_sliding_mode import (
    SWITCHING_MODE, SlaveSpec, SlidingModeImpedance, sliding_mode_step_trig,
)


def build_proposed(scenario, master, slave, interaction) -> BuiltControllers:
    """Packed parameters and initial states of the paper's pair for ``scenario``.

    ``theta_hat(0)`` is ``controllers.master.theta0`` or the master's nominal base parameters;
    the slave's model is the slave's nominal arm.
    """
    ms, ss = scenario.controllers.master, scenario.controllers.slave
    theta0 = master.nominal.theta if ms.theta0 is None else np.asarray(ms.theta0, float)
    m = MasterImpedance(
        M_d=ms.M_d, B_d=ms.B_d, K_d=ms.K_d, theta0=theta0, lengths=master.nominal.kin,
        adaptation=ms.adaptation, gamma=ms.gamma, lam=scenario.interaction.lam,
        lambda_r=ms.lambda_r, k_d=ms.k_d, projection=ms.projection, theta_min=ms.theta_min,
        theta_max=ms.theta_max)
    s = SlidingModeImpedance(
        M_d=ss.M_d, B_d=ss.B_d, K_d=ss.K_d, theta=slave.nominal.theta,
        lengths=slave.nominal.kin, k_g=ss.k_g, switching=ss.switching, phi=ss.phi)
    x0 = master.true.task_position(initial_joint_state(scenario.master)[0])
    return BuiltControllers(m.packed, m.initial_state(x0), s.packed, s.initial_state(), m, s,
                            master_modes=m.modes, slave_modes=s.modes)


PROPOSED = register_controller_pair(ControllerPair(
    name="proposed",
    summary="the paper's pair: adaptive impedance master, sliding-mode impedance slave",
    reads={"master": None, "slave": None},
    build=build_proposed,
    master_step=master_impedance_step_trig,
    slave_step=sliding_mode_step_trig,
    tables=(ControllerTable("master", MasterSpec, "the master's impedance controller"),
            ControllerTable("slave", SlaveSpec, "the slave's sliding-mode controller")),
    docs="docs/paper-notes.md",
    module=__name__,
    master_modes=(ADAPTATION_MODE, PROJECTION_MODE),
    slave_modes=(SWITCHING_MODE,),
))
