"""The plants of a scenario: each arm's nominal model and true plant, and the interaction.

A leaf of the package's layering: it reads validated specs and builds the robot and
interaction objects, and imports nothing above them (the loop, simulation, analysis and reports
all build their plants here).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .interaction.models import Interaction, interaction_of
from .robots.planar3r import Planar3R


@dataclass(frozen=True)
class Arms:
    """The nominal model (what the controllers know) and the true plant of one arm."""

    nominal: Planar3R
    true: Planar3R


def build_arm(spec) -> Arms:
    """Nominal and true :class:`Planar3R` of an arm specification (``[master]``, ``[slave]``).

    The true masses are ``true_masses`` if given, else ``masses * (1 + mass_error)`` [kg].
    """
    nominal = Planar3R(spec.masses, spec.lengths, spec.link_model, spec.home)
    masses = (spec.true_masses if spec.true_masses is not None
              else tuple(np.asarray(spec.masses) * (1.0 + np.asarray(spec.mass_error, float))))
    true = Planar3R(masses, spec.lengths, spec.true_link_model or spec.link_model, spec.home)
    return Arms(nominal, true)


def build_interaction(scenario) -> Interaction:
    """The operator and environment of a scenario (``[interaction]``)."""
    return interaction_of(scenario)


def initial_joint_state(spec) -> tuple[np.ndarray, np.ndarray]:
    """``(q0 [rad], qd0 [rad/s])`` of an arm specification (``q0`` defaults to ``home``)."""
    q0 = np.array(spec.q0 if spec.q0 is not None else spec.home, dtype=float)
    return q0, np.array(spec.qd0, dtype=float)


def initial_task_state(scenario, master: Arms, slave: Arms):
    """``x_m(0)`` [m], ``x_s(0)`` [m] and ``xd_s(0)`` [m/s] of the scenario's initial state, on
    the true plants."""
    qm0, _ = initial_joint_state(scenario.master)
    qs0, qds0 = initial_joint_state(scenario.slave)
    xm0 = master.true.task_position(qm0)
    xs0 = slave.true.task_position(qs0)
    xds0 = slave.true.joint_to_task_velocity(qs0, qds0)
    return xm0, xs0, xds0
