"""Serial-chain arms as robots of a scenario: their table, nominal model and true plant.

``[master] robot = "puma560"`` (or ``"haptic3"``, ``"planar3r-chain"``, ``"puma560-urdf"``)
names a built-in arm (:mod:`bilateral.robots.chain.builtin`); ``robot = "file"`` with
``model = "path/to/arm.urdf"`` (or ``.xml``) reads one. Keys (:class:`ChainArmSpec`):

``task``
    ``"position"`` (3), ``"planar"`` (3) or ``"pose"`` (6); default the built-in's own task
    (``"position"`` for a file).
``home``, ``q0``, ``qd0``
    Home configuration (task coordinates are measured from its tool pose), initial joint
    positions (default ``home``) and velocities (default zeros), one value per joint [rad or m].
``gravity``
    Keep the model's gravity (``true``) or none.
``tool``
    Site or body of a model file whose frame is the tool (default: ``tool`` or the last link).
``armature``
    Rotor inertia reflected to each joint [kg m^2 or kg], replacing the model file's (default
    the model's, and for the PUMA 560 its motors', :data:`BUILTIN_ARMATURE`; the
    motor's inertia times the gear ratio squared; both the true plant and the nominal model
    have it). A geared arm's wrist is dominated by it: without it the PUMA 560's last link
    (0.04e-3 kg m^2 about its axis) makes the paper's operator damping a stiff ODE for RK4 at
    1 kHz.
``mass_error``
    The true plant's link masses and inertias are the model's times ``1 + mass_error`` (one
    value, or one per link); the controllers know the model (the nominal arm).

The closed loop needs as many joints as task dimensions (non-redundant arms: ``J`` square and
invertible), a home and an initial configuration inside the joint limits and away from
singularities; all of it is checked when the scenario is loaded, in one line naming the key.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Literal, Union

import numpy as np
from pydantic import field_validator, model_serializer, model_validator

from ..errors import ParameterError
from ..specs import Spec, finite
from .chain import ChainArm, ChainModel, builtin_robot, load_model
from . import puma560_arm
from .chain.builtin import builtin_path
from .registry import Robot, register_robot
from ..world.scene import check_world_table
from ..world.spec import WorldSpec

BUILTIN_ARMATURE = {
    "puma560": (0.7840, 2.3247, 0.5769, 0.1908, 0.1708, 0.1941),
    "puma560-urdf": (0.7840, 2.3247, 0.5769, 0.1908, 0.1708, 0.1941),
    "puma560-arm": (0.7840, 2.3247, 0.5769),
}
"""Default ``armature`` of a built-in robot [kg m^2]: the PUMA 560's motor inertias reflected
through its gears, ``J_m G^2`` with ``J_m = (200, 200, 200, 33, 33, 33) 1e-6 kg m^2`` and
``G = (-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686)`` (Armstrong, Khatib and Burdick
1986, as in Corke's Robotics Toolbox ``mdl_puma560``)."""

SINGULAR_RATIO = 1e-3
"""Smallest singular value of the task Jacobian at ``q0``, relative to the largest, that a
scenario accepts (a start closer to a singularity asks for huge torques at once)."""


@dataclass(frozen=True, eq=False)
class ChainArms:
    """The nominal model (what the controllers know) and the true plant of one chain arm.

    Attributes
    ----------
    nominal, true : ChainArm
        Same kinematics, task and home; the true plant's masses and inertias are scaled by
        ``1 + mass_error``.
    q0, qd0 : ndarray, shape (n,)
        Initial joint positions [rad or m] and velocities [rad/s or m/s].
    """

    nominal: ChainArm
    true: ChainArm
    q0: np.ndarray
    qd0: np.ndarray

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self.nominal.dof

    @property
    def task_dim(self) -> int:
        """Task dimension."""
        return self.nominal.task_dim


def with_armature(model: ChainModel, armature) -> ChainModel:
    """``model`` with another armature per joint [kg m^2 or kg]."""
    fields = {k: getattr(model, k) for k in model.__dataclass_fields__}
    fields["armature"] = np.asarray(armature, dtype=float)
    return ChainModel(**fields)


def scaled_model(model: ChainModel, factors) -> ChainModel:
    """``model`` with each link's mass and rotational inertia times ``factors[i]`` (centres of
    mass unchanged, so the link's first moment and inertia about its origin scale too)."""
    f = np.asarray(factors, dtype=float)
    fields = {k: getattr(model, k) for k in model.__dataclass_fields__}
    fields["mass"] = model.mass * f
    fields["inertia"] = model.inertia * f[:, None, None]
    return ChainModel(**fields)


_SOURCE = {"planar3r-chain": "planar3r"}
"""Robot name -> the chain's built-in model it reads, where they differ: the chain's
``planar3r`` is registered as ``planar3r-chain``, ``planar3r`` being the paper's closed form
(the fast loop)."""


def _source(robot: str) -> str:
    return _SOURCE.get(robot, robot)


OWN_ARMS = {"puma560-arm": (puma560_arm.FILE, "position", (0.0, 0.8, -3.55))}
"""Robots of this module's own model files: ``(file, default task, default home)``."""


@lru_cache(maxsize=32)
def _model(robot: str, path: str, gravity: bool, tool: str | None) -> ChainModel:
    if robot == "file":
        return load_model(path, gravity=gravity, tool=tool)
    if robot in OWN_ARMS:
        return load_model(OWN_ARMS[robot][0], gravity=gravity, name=robot)
    return load_model(builtin_path(_source(robot)), gravity=gravity, name=robot)


def _default(robot: str, what: str):
    """The default task or home of a built-in robot."""
    if robot in OWN_ARMS:
        return OWN_ARMS[robot][1 if what == "task" else 2]
    return getattr(builtin_robot(_source(robot)), what)


def _file_key(path: str) -> tuple:
    p = Path(path)
    try:
        return (str(p.resolve()), p.stat().st_mtime_ns)
    except OSError:
        return (path, 0)


@lru_cache(maxsize=64)
def _arms(robot, path, stamp, gravity, tool, task, home, q0, qd0, mass_error,
          armature) -> ChainArms:
    """Built once per distinct table (a study of many runs loads each model once)."""
    model = _model(robot, path, gravity, tool)
    n = model.dof
    if armature is None:
        armature = BUILTIN_ARMATURE.get(robot)
    if armature is not None:
        arm = _vector("armature", armature, n)
        if np.any(arm < 0):
            raise ParameterError(f"armature: expected values >= 0, got {arm.tolist()}")
        model = with_armature(model, arm)
    if home is None and robot != "file":
        home = _default(robot, "home")
    nominal = _arm(model, task, home, "home")
    dim = nominal.task_dim
    if n != dim:
        raise ParameterError(
            f"task: {task!r} has {dim} dimensions and arm {model.name!r} has {n} joints; the "
            f"closed loop needs as many joints as task dimensions (a non-redundant arm: "
            f"choose a task of {n} dimensions or an arm of {dim} joints)")
    err = np.asarray(mass_error, dtype=float)
    if err.ndim == 1 and err.shape != (n,):
        raise ParameterError(f"mass_error: expected one value or {n} (one per link), got "
                             f"{err.size}")
    factors = (1.0 + err) * np.ones(n)
    true = nominal if np.all(factors == 1.0) else ChainArm(scaled_model(model, factors),
                                                           nominal.task, nominal.home)
    q = np.array(nominal.home if q0 is None else _vector("q0", q0, n))
    nominal.check_limits(q, "q0")
    sv = np.linalg.svd(nominal.task_jacobian(q), compute_uv=False)
    if sv[-1] <= SINGULAR_RATIO * sv[0]:
        raise ParameterError(
            f"q0: configuration {[round(float(v), 6) for v in q]} is (near) singular for task "
            f"{nominal.task!r} (singular values {sv[-1]:.3g} of {sv[0]:.3g}); expected one "
            "away from the arm's singularities")
    qd = np.zeros(n) if qd0 is None else _vector("qd0", qd0, n)
    return ChainArms(nominal, true, q, qd)


def _arm(model, task, home, key) -> ChainArm:
    try:
        return ChainArm(model, task, None if home is None else _vector(key, home, model.dof))
    except ParameterError as exc:
        text = str(exc)
        raise ParameterError(text if text.startswith(("home", "task")) else
                             f"task: {text}") from None


def _vector(key, value, n) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (n,):
        raise ParameterError(f"{key}: expected {n} values (one per joint), got {arr.size}")
    return arr


def _tuple(v):
    if v is None:
        return None
    return tuple(float(x) for x in np.ravel(v)) if np.ndim(v) else float(v)


class ChainArmSpec(Spec):
    """``[master]`` / ``[slave]`` for a serial-chain arm (see the module doc for the keys)."""

    robot: str = "file"
    model: str | None = None
    task: Literal["position", "planar", "pose"] | None = None
    home: list[float] | None = None
    q0: list[float] | None = None
    qd0: list[float] | None = None
    gravity: bool = True
    tool: str | None = None
    armature: list[float] | None = None
    mass_error: Union[float, list[float]] = 0.0
    world: WorldSpec | None = None

    _f = field_validator("home", "q0", "qd0", "armature", "mass_error")(
        classmethod(lambda cls, v: v if v is None else finite(v)))

    @field_validator("mass_error")
    @classmethod
    def _mass_error(cls, v):
        if np.any(np.asarray(v, dtype=float) <= -1.0):
            raise ValueError(f"expected values > -1 (true masses = masses (1 + mass_error)), "
                             f"got {v}")
        return v

    @model_validator(mode="after")
    def _arm_builds(self):
        if self.robot == "file":
            if not self.model:
                raise ValueError("model: robot = 'file' needs model = \"path/to/arm.urdf\" "
                                 "(or .xml, MJCF)")
        elif self.model is not None:
            raise ValueError(f"model: given for the built-in robot {self.robot!r}, which has "
                             "its own; expected robot = 'file' to read a model file")
        elif self.tool is not None:
            raise ValueError(f"tool: given for the built-in robot {self.robot!r}; expected "
                             "robot = 'file' (the built-ins have their tool)")
        try:
            self.arms()
        except ParameterError as exc:
            text = str(exc)
            if text.split(": ", 1)[0] not in type(self).model_fields:
                text = f"model: {text}"  # the file's own error, naming its link or joint
            raise ValueError(text) from None
        if self.world is not None:
            check_world_table(self)
        return self

    @model_serializer(mode="wrap")
    def _without_world(self, handler):
        # a table without a world serialises as before (scenario hashes unchanged)
        out = handler(self)
        if isinstance(out, dict) and out.get("world", 0) is None:
            del out["world"]
        return out

    def arms(self) -> ChainArms:
        """The nominal and true arm of this table (built once per distinct table)."""
        task = self.task
        if task is None:
            task = "position" if self.robot == "file" else _default(self.robot, "task")
        path = self.model or ""
        return _arms(self.robot, path, _file_key(path) if path else None, self.gravity,
                     self.tool, task, _tuple(self.home), _tuple(self.q0), _tuple(self.qd0),
                     _tuple(self.mass_error), _tuple(self.armature))


def build_chain_arms(spec: ChainArmSpec) -> ChainArms:
    """The :class:`ChainArms` of a validated chain table."""
    return spec.arms()


def _spec_for(name: str) -> type:
    """The table of robot ``name``: :class:`ChainArmSpec` with ``robot`` defaulting to it."""
    return type(f"{name.title().replace('-', '')}ArmSpec", (ChainArmSpec,), {
        "__annotations__": {"robot": Literal[name]}, "robot": name, "__module__": __name__,
        "__doc__": f"``[master]`` / ``[slave]`` with ``robot = {name!r}``."})


_BUILTINS = {
    "planar3r-chain": "the paper's planar 3R as a serial chain (generic kernels), planar task",
    "haptic3": "3-DOF haptic device, PHANToM Omni kinematics, position task",
    "puma560": "PUMA 560 (Armstrong, Khatib and Burdick 1986), pose task",
    "puma560-urdf": "the PUMA 560 read from its URDF, pose task",
    "puma560-arm": "the PUMA 560's positioning arm (joints 1-3, wrist locked), position task",
}


def register_chain_robot(name: str, model, *, summary: str, task: str = "position",
                         home=None, armature=None, docs: str = "", module: str = "",
                         replace: bool = False) -> Robot:
    """Register the serial arm of a model file as ``robot = name`` (its own table, defaults
    ``task``, ``home`` and ``armature``); returns the record.

    Parameters
    ----------
    name : str
        The value of ``robot`` in ``[master]`` / ``[slave]``.
    model : str or os.PathLike
        MJCF (``.xml``) or URDF (``.urdf``) file, read by MuJoCo's loader when a scenario
        names the robot.
    summary, docs, module : str
        One line for ``bilateral list --parts``, where it is documented, who registered it.
    task : {"position", "planar", "pose"}
        Default task.
    home, armature : sequence of float, optional
        Default home configuration [rad or m] and rotor inertias [kg m^2 or kg].
    """
    OWN_ARMS[name] = (str(model), task, None if home is None else tuple(float(v) for v in home))
    if armature is not None:
        BUILTIN_ARMATURE[name] = tuple(float(v) for v in armature)
    _model.cache_clear()
    _arms.cache_clear()
    return register_robot(Robot(name=name, summary=summary, spec=_spec_for(name),
                                build=build_chain_arms, docs=docs, module=module),
                          replace=replace)


FILE = register_robot(Robot(
    name="file", summary="a serial arm read from an MJCF or URDF file (model = \"...\")",
    spec=_spec_for("file"), build=build_chain_arms, docs="docs/robots.md", module=__name__))

for _name, _summary in _BUILTINS.items():
    register_robot(Robot(name=_name, summary=_summary, spec=_spec_for(_name),
                         build=build_chain_arms, docs="docs/arms.md", module=__name__))
