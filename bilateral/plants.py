"""The plants of a scenario: each arm's nominal model and true plant, and the interaction.

A leaf of the package's layering: it reads validated specs and builds the robot and
interaction objects, and imports nothing above them (the loop, simulation, analysis and reports
all build their plants here).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError
from .interaction.models import Interaction, interaction_of
from .robots import chain_arms as _chain_arms  # noqa: F401  (registers the serial chains)
from .robots import mass_damper as _mass_damper  # noqa: F401  (registers the 1-DOF axis)
from .robots.planar3r import Planar3R
from .robots.planar3r_spec import ArmSpec
from .robots.registry import ROBOTS, Robot, register_robot, robot_of


@dataclass(frozen=True)
class Arms:
    """The nominal model (what the controllers know) and the true plant of one arm."""

    nominal: Planar3R
    true: Planar3R


def build_arm(spec) -> Arms:
    """Nominal and true :class:`Planar3R` of an arm specification (``[master]``, ``[slave]``).

    The true masses are ``true_masses`` if given, else ``masses * (1 + mass_error)`` [kg].

    Raises
    ------
    ParameterError
        ``spec`` is a chain arm's table: what builds planar arms (``check``, ``design``, the
        stability analysis) takes the planar 3R only.
    """
    if not isinstance(spec, ArmSpec):
        raise ParameterError(
            f"robot: {getattr(spec, 'robot', '?')!r} is a chain arm, and this works on the planar "
            "3R (robot = 'planar3r') only; bilateral run, batch, compare and simulate() take "
            "chain arms (docs/chain-loop.md)")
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


PLANAR3R = register_robot(Robot(
    name="planar3r", summary="the paper's planar 3R arm, closed-form kernels (the fast loop)",
    spec=ArmSpec, build=build_arm, closed_form=True, docs="docs/robots.md",
    module="bilateral.robots.planar3r"))


def build_arms(spec):
    """The nominal model and true plant of any arm table (the builder of the robot it names:
    :class:`Arms` for the planar 3R, :class:`~bilateral.robots.chain_arms.ChainArms` for a
    serial chain)."""
    return robot_of(spec).build(spec)


__all__ = ["ROBOTS", "Arms", "build_arm", "build_arms", "build_interaction",
           "initial_joint_state", "initial_task_state"]
