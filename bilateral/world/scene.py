"""A world's MJCF scene read and checked against the slave's robot.

:func:`load_scene` compiles the scene with MuJoCo, finds the sensors the ``[slave.world]``
table names, takes the slave arm to be the joints on the path from the world to the force
sensor's site, and checks that arm against the slave's chain model: as many joints, each a
hinge or a slide, and the site at the robot's tool point in every one of a few configurations.
The masses may differ (the scene is the true plant; the robot's model is what the controllers
know). Everything else in the scene (fixtures, free objects, their friction) is the slave's
environment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .spec import WorldSpec, builtin_scenes

SITE_TOLERANCE = 1e-6
"""Largest distance between the sensor's site and the robot's tool point [m] (both are
forward kinematics in double precision; a scene built for the robot agrees to 1e-15 m)."""

CHECK_CONFIGURATIONS = 8
"""Configurations (home and seeded random ones within the joint limits) the check visits."""


@dataclass(frozen=True, eq=False)
class Scene:
    """A compiled scene and where the slave lives in it.

    Attributes
    ----------
    model : mujoco.MjModel
        The compiled scene (its ``opt.timestep`` set by :func:`load_scene`).
    site : int
        Id of the force sensor's site (the tool point).
    qadr, vadr : ndarray of int64, shape (n,)
        ``qpos`` and ``qvel`` addresses of the arm's joints, base to tool.
    force_adr, torque_adr : int
        ``sensordata`` addresses of the force and torque sensors (``-1``: no torque sensor).
    tool_body : int
        The site's body: contacts of this body and its subtree are the slave's.
    path : str
        The MJCF file.
    """

    model: object
    site: int
    qadr: np.ndarray
    vadr: np.ndarray
    force_adr: int
    torque_adr: int
    tool_body: int
    path: str


def _compile(spec: WorldSpec):
    import mujoco

    path = spec.scene_path()
    if not path.is_file():
        known = ", ".join(builtin_scenes())
        raise ParameterError(f"world.scene: no file {str(path)!r}; expected an MJCF file or a "
                             f"built-in scene ({known})")
    try:
        return mujoco.MjModel.from_xml_path(str(path)), str(path)
    except ValueError as exc:
        text = " ".join(str(exc).split())
        raise ParameterError(f"world.scene: {str(path)!r} is not a valid MJCF scene: "
                             f"{text}") from None


def _sensor(model, key: str, name: str, want, what: str):
    import mujoco

    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
    if sid < 0:
        names = [model.sensor(i).name for i in range(model.nsensor)]
        raise ParameterError(f"world.{key}: the scene has no sensor {name!r}; expected the "
                             f"name of a {what} sensor on the tool's site (sensors: "
                             f"{', '.join(n for n in names if n) or 'none'})")
    if model.sensor_type[sid] != want:
        raise ParameterError(f"world.{key}: sensor {name!r} is not a {what} sensor; expected "
                             f"an MJCF <{what}> sensor on the tool's site")
    return sid


def _arm_joints(model, site: int, dof: int, robot: str):
    import mujoco

    joints, body = [], int(model.site_bodyid[site])
    while body > 0:
        start, count = model.body_jntadr[body], model.body_jntnum[body]
        joints.extend(range(start + count - 1, start - 1, -1))
        body = int(model.body_parentid[body])
    joints.reverse()
    kinds = {int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)}
    for j in joints:
        if int(model.jnt_type[j]) not in kinds:
            raise ParameterError(
                f"world.scene: joint {model.joint(j).name or j!r} on the path to the sensor's "
                f"site is not a hinge or a slide; expected the arm of slave.robot = {robot!r}")
    if len(joints) != dof:
        raise ParameterError(
            f"world.scene: the arm carrying the sensor's site has {len(joints)} joints, "
            f"slave.robot = {robot!r} has {dof}; expected the scene's arm to be the slave's "
            "robot")
    return joints


def _check_kinematics(model, site, qadr, arm, robot: str) -> None:
    import mujoco

    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    lower, upper = np.asarray(arm.model.lower), np.asarray(arm.model.upper)
    lo, hi = np.maximum(lower, -np.pi), np.minimum(upper, np.pi)
    configs = [np.asarray(arm.home, dtype=float)]
    configs += [lo + (hi - lo) * rng.random(arm.dof) for _ in range(CHECK_CONFIGURATIONS - 1)]
    for q in configs:
        data.qpos[:] = model.qpos0
        data.qpos[qadr] = q
        mujoco.mj_kinematics(model, data)
        gap = float(np.linalg.norm(data.site_xpos[site] - arm.tool_pose(q).pos))
        if not gap <= SITE_TOLERANCE:
            raise ParameterError(
                f"world.sensor: the sensor's site is {gap:.3g} m from slave.robot = "
                f"{robot!r}'s tool point at q = {np.round(q, 4).tolist()}; expected the scene's "
                f"arm to be the slave's robot with the site at its tool (within "
                f"{SITE_TOLERANCE:g} m)")


def load_scene(spec: WorldSpec, arm, robot: str, timestep: float | None = None) -> Scene:
    """Compile and check the scene of ``spec`` for the slave arm ``arm``.

    Parameters
    ----------
    spec : WorldSpec
        The ``[slave.world]`` table.
    arm : ChainArm
        The slave's nominal arm (kinematics, joint limits, task).
    robot : str
        The slave's ``robot`` (for messages).
    timestep : float, optional
        MuJoCo's step [s] (``simulation.dt / simulation.substeps``); default the scene's.

    Raises
    ------
    ParameterError
        One line naming the key: a missing or invalid scene file, a sensor the scene lacks or
        of the wrong type, an arm that is not the slave's robot (joint count, joint kinds, the
        site away from the tool point).
    """
    import mujoco

    model, path = _compile(spec)
    fs = _sensor(model, "sensor", spec.sensor, mujoco.mjtSensor.mjSENS_FORCE, "force")
    if int(model.sensor_objtype[fs]) != int(mujoco.mjtObj.mjOBJ_SITE):
        raise ParameterError(f"world.sensor: sensor {spec.sensor!r} is not on a site; expected "
                             "a <force> sensor on the tool's site")
    site = int(model.sensor_objid[fs])
    torque_adr = -1
    if arm.task != "position" and not spec.torque_sensor:
        raise ParameterError(f"world.torque_sensor: the slave's task {arm.task!r} has rotations; "
                             "expected the name of a <torque> sensor on the tool's site")
    if spec.torque_sensor and arm.task != "position":
        ts = _sensor(model, "torque_sensor", spec.torque_sensor, mujoco.mjtSensor.mjSENS_TORQUE,
                     "torque")
        if int(model.sensor_objid[ts]) != site:
            raise ParameterError(
                f"world.torque_sensor: sensor {spec.torque_sensor!r} is on another site than "
                f"{spec.sensor!r}; expected both on the tool's site")
        torque_adr = int(model.sensor_adr[ts])
    joints = _arm_joints(model, site, arm.dof, robot)
    qadr = np.array([model.jnt_qposadr[j] for j in joints], dtype=np.int64)
    vadr = np.array([model.jnt_dofadr[j] for j in joints], dtype=np.int64)
    _check_kinematics(model, site, qadr, arm, robot)
    if timestep is not None:
        model.opt.timestep = float(timestep)
    return Scene(model=model, site=site, qadr=qadr, vadr=vadr, force_adr=int(model.sensor_adr[fs]),
                 torque_adr=torque_adr, tool_body=int(model.site_bodyid[site]), path=path)


def check_world_table(arm_spec) -> None:
    """Check an arm table's ``world`` against its arm (called when the table is validated).

    Raises
    ------
    ParameterError
        ``mass_error`` other than 0 (the scene is the true plant), or what
        :func:`load_scene` raises.
    """
    if np.any(np.asarray(arm_spec.mass_error, dtype=float) != 0.0):
        raise ParameterError(
            f"mass_error: {arm_spec.mass_error} with a world; expected 0 (the scene's arm is "
            "the true plant: give it other masses to model an error)")
    load_scene(arm_spec.world, arm_spec.arms().nominal, arm_spec.robot)
