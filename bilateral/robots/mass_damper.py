"""The 1-DOF linear axis: a mass with viscous damping (``robot = "mass-damper"``).

The classic plant of two-port analysis (Hashtrudi-Zaad and Salcudean 2001; Lawrence 1993):
``M xdd + B xd = f`` along one axis, for the master (``f = f_m + f_h``) and the slave
(``f = f_s - f_e``). With ``[master] robot = "mass-damper"`` and the same for ``[slave]`` a
scenario runs this pair in the simulator (``bilateral run``), and ``bilateral analyze`` compares
it with the closed-form hybrid matrices of :mod:`bilateral.twoport.onedof`
(:mod:`bilateral.twoport.onedof_scenario`).

**Why a one-joint chain.** The axis is a serial chain of one prismatic joint along the base
``x`` axis, with the joint's viscous damping, no gravity and no limits, read by the task
``"x"`` (the tool's ``p_x``, one dimension; :mod:`bilateral.robots.chain.tasks`). So it runs
in the dimension-generic loop (:mod:`bilateral.loop.nd`) with its RK4 integration, its
divergence checks, its trace layout and every controller pair written for chain arms, and
needs no plant kernel of its own: the chain's forward dynamics of one prismatic joint is
exactly ``xdd = (f - B xd) / M`` (mass matrix ``M``, no Coriolis or gravity terms, the
damping ``-B qd`` of :func:`bilateral.robots.chain.kernels.forward_dynamics_into`). A
dedicated linear plant would duplicate all of that for one line of dynamics.

Keys (:class:`MassDamperSpec`):

``mass``
    ``M`` [kg], > 0.
``damping``
    ``B`` [N s/m], >= 0 (the plant's own; the controllers' local dampings are theirs).
``q0``, ``qd0``
    Initial position [m] (from home, ``x = 0``) and velocity [m/s], one value each (a list of
    one, as for every robot's joints).
``mass_error``
    The true mass is ``mass (1 + mass_error)``, > -1; the controllers know ``mass``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from pydantic import field_validator
from typing import Literal

from ..specs import Spec, finite, nonnegative_finite
from .chain import ChainArm, ChainModel
from .chain_arms import ChainArms
from .registry import Robot, register_robot

NAME = "mass-damper"
TASK = "x"


def axis_model(mass: float, damping: float, name: str = NAME) -> ChainModel:
    """One prismatic joint along the base ``x`` axis: a carriage of ``mass`` [kg] with viscous
    damping ``damping`` [N s/m], no gravity, no limits."""
    return ChainModel(
        name=name, source="", joint_names=("slide",), link_names=("carriage",),
        joint_types=("prismatic",), axis=[[1.0, 0.0, 0.0]], parent_rot=[np.eye(3)],
        parent_pos=[[0.0, 0.0, 0.0]], mass=[float(mass)], com=[[0.0, 0.0, 0.0]],
        inertia=[np.zeros((3, 3))], lower=[-np.inf], upper=[np.inf], damping=[float(damping)],
        armature=[0.0], tool_name="", tool_rot=np.eye(3), tool_pos=[0.0, 0.0, 0.0],
        gravity=[0.0, 0.0, 0.0])


@lru_cache(maxsize=64)
def _arms(mass, damping, q0, qd0, mass_error) -> ChainArms:
    nominal = ChainArm(axis_model(mass, damping), TASK, (0.0,))
    true = nominal if mass_error == 0.0 else ChainArm(
        axis_model(mass * (1.0 + mass_error), damping), TASK, (0.0,))
    return ChainArms(nominal, true, np.array([q0]), np.array([qd0]))


class MassDamperSpec(Spec):
    """``[master]`` / ``[slave]`` with ``robot = "mass-damper"`` (see the module doc)."""

    robot: Literal["mass-damper"] = NAME
    mass: float = 1.0
    damping: float = 0.0
    q0: list[float] = [0.0]
    qd0: list[float] = [0.0]
    mass_error: float = 0.0

    @field_validator("mass")
    @classmethod
    def _mass(cls, v):
        v = finite(v)
        if not v > 0:
            raise ValueError(f"expected a value > 0 [kg], got {v}")
        return v

    _damping = field_validator("damping")(classmethod(lambda cls, v: nonnegative_finite(v)))
    @field_validator("q0", "qd0")
    @classmethod
    def _one(cls, v):
        v = finite(v)
        if len(v) != 1:
            raise ValueError(f"expected 1 value (one joint), got {len(v)}")
        return v

    @field_validator("mass_error")
    @classmethod
    def _mass_error(cls, v):
        v = finite(v)
        if not v > -1.0:
            raise ValueError(f"expected a value > -1 (true mass = mass (1 + mass_error)), "
                             f"got {v}")
        return v

    def arms(self) -> ChainArms:
        """The nominal and true axis of this table."""
        return _arms(float(self.mass), float(self.damping), float(self.q0[0]),
                     float(self.qd0[0]), float(self.mass_error))


def build_mass_damper(spec: MassDamperSpec) -> ChainArms:
    """The :class:`~bilateral.robots.chain_arms.ChainArms` of a validated table."""
    return spec.arms()


def is_mass_damper(scenario) -> bool:
    """Whether both arms of a scenario are the 1-DOF mass-damper."""
    return (getattr(scenario.master, "robot", None) == NAME
            and getattr(scenario.slave, "robot", None) == NAME)


MASS_DAMPER = register_robot(Robot(
    name=NAME, summary="1-DOF linear axis: a mass with viscous damping (task x, one dimension)",
    spec=MassDamperSpec, build=build_mass_damper, docs="docs/analysis.md", module=__name__))
