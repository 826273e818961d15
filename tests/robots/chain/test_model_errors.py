"""Every way a model file or an arm's settings can be refused: one line naming the file and
the link or joint (or the setting), raised as a :class:`RobotModelError` or ParameterError."""

from __future__ import annotations

import numpy as np
import pytest

from bilateral.errors import (ParameterError, ParameterTypeError, RobotModelError,
                              SingularConfigurationError)
from bilateral.robots.chain import ChainArm, builtin_arm, builtin_robot, load_arm, load_model

INERTIAL = '<inertial pos="0.1 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>'


def mjcf(body: str, extra: str = "") -> str:
    return f'<mujoco model="t"><worldbody>{body}</worldbody>{extra}</mujoco>'


def link(name, joint="", inner="", inertial=INERTIAL, pos="0.3 0 0"):
    return f'<body name="{name}" pos="{pos}">{joint}{inertial}{inner}</body>'


def hinge(name, axis="0 0 1"):
    return f'<joint name="{name}" type="hinge" axis="{axis}"/>'


def arm3(inner3: str = '<site name="tool" pos="0.2 0 0"/>') -> str:
    """A valid spatial 3R body tree (yaw, pitch, pitch) with ``inner3`` inside the last link."""
    return link("l1", hinge("j1"), link("l2", hinge("j2", "0 1 0"),
                                        link("l3", hinge("j3", "0 1 0"), inner3)), pos="0 0 0")


def write(tmp_path, text, name="m.xml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_a_valid_arm_loads(tmp_path):
    arm = load_arm(write(tmp_path, mjcf(arm3())), home=(0.0, 0.5, 1.0))
    assert arm.dof == 3 and arm.model.joint_names == ("j1", "j2", "j3")


@pytest.mark.parametrize("text, match", [
    (mjcf(link("l1", hinge("j1"), inertial='<geom type="sphere" size="0.1"/>')),
     r"m\.xml: link 'l1' \(joint 'j1'\) has no inertial element"),
    (mjcf(link("l1", hinge("j1"), inertial="")),
     r"m\.xml: link 'l1' \(joint 'j1'\) has no inertial element"),
    (mjcf(link("l1", hinge("j1"), inertial='<inertial pos="0 0 0" mass="0" '
                                           'diaginertia="0.01 0.01 0.01"/>')),
     r"link 'l1' \(joint 'j1'\): mass 0 kg; expected > 0"),
    (mjcf(link("l1", hinge("j1"), inertial='<inertial pos="0 0 0" mass="-2" '
                                           'diaginertia="0.01 0.01 0.01"/>')),
     r"link 'l1' \(joint 'j1'\): mass -2 kg; expected > 0"),
    (mjcf(link("l1", hinge("j1"), link("a", hinge("ja")) + link("b", hinge("jb")))),
     r"body 'l1' branches into 'a', 'b', each with joints; expected a serial chain"),
    (mjcf(link("l1", '<freejoint name="float"/>')),
     r"joint 'float' of link 'l1' is a free joint \(floating base\); expected a fixed base"),
    (mjcf(link("l1", '<joint name="ball" type="ball"/>')),
     r"joint 'ball' of link 'l1' has type 'ball'; expected revolute \(hinge\) or prismatic"),
    (mjcf(link("l1", hinge("j1") + hinge("j2", "0 1 0"))),
     r"link 'l1' has 2 joints \('j1', \.\.\.\); expected one revolute or prismatic joint"),
    (mjcf(link("l1", hinge("j1"), link("l2", hinge("j2"))),
          '<equality><connect name="loop" body1="l2" body2="world" anchor="0 0 0"/></equality>'),
     r"closed chain: equality constraint 'loop' joins 'l2' and 'world'; expected an open"),
    (mjcf(link("l1")), r"m\.xml: the model has no moving joint; expected a serial arm"),
    ("<mujoco><worldbody><body></mujoco>", r"m\.xml: MuJoCo cannot read the model: "),
])
def test_bad_mjcf(tmp_path, text, match):
    with pytest.raises(RobotModelError, match=match) as info:
        load_model(write(tmp_path, text))
    assert "\n" not in str(info.value)


URDF_LINK = ('<link name="{n}"><inertial><origin xyz="0.1 0 0"/><mass value="{m}"/><inertia '
             'ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>')


def urdf(joints: str, links: str) -> str:
    return f'<robot name="u"><link name="base"/>{links}{joints}</robot>'


def ujoint(name, kind, parent, child, extra=""):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>{extra}</joint>')


@pytest.mark.parametrize("joints, links, match", [
    (ujoint("j1", "continuous", "base", "l1"), '<link name="l1"/>',
     r"u\.urdf: link 'l1' \(joint 'j1'\) has no inertial element"),
    (ujoint("j1", "continuous", "base", "l1"), URDF_LINK.format(n="l1", m=0),
     r"link 'l1' \(joint 'j1'\): mass 0 kg; expected > 0"),
    (ujoint("j1", "floating", "base", "l1"), URDF_LINK.format(n="l1", m=1),
     r"u\.urdf: joint 'j1' of link 'l1' is a free joint \(floating base\); expected a fixed "
     r"base"),
    (ujoint("j1", "continuous", "base", "l1") + ujoint("j2", "continuous", "l1", "l2")
     + ujoint("j3", "continuous", "l2", "l1"),
     URDF_LINK.format(n="l1", m=1) + URDF_LINK.format(n="l2", m=1),
     r"u\.urdf: MuJoCo cannot read the model: "),
    (ujoint("j1", "spherical", "base", "l1"), URDF_LINK.format(n="l1", m=1),
     r"u\.urdf: joint 'j1' of link 'l1' has type 'ball'; expected revolute \(hinge\)"),
])
def test_bad_urdf(tmp_path, joints, links, match):
    with pytest.raises(RobotModelError, match=match) as info:
        load_model(write(tmp_path, urdf(joints, links), "u.urdf"))
    assert "\n" not in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(RobotModelError, match=r"nope\.urdf: no such model file; expected an "
                                              r"MJCF or URDF file"):
        load_model(tmp_path / "nope.urdf")


def test_tool_errors(tmp_path):
    path = write(tmp_path, mjcf(arm3('<site name="tip" pos="0.2 0 0"/>'
                                     '<site name="tool" pos="0.1 0 0"/>')))
    assert load_model(path, tool="tip").tool_name == "tip"
    with pytest.raises(RobotModelError, match=r"tool 'hand' is not a site or body of the model; "
                                              r"expected one of l1, l2, l3, tip, tool"):
        load_model(path, tool="hand")
    with pytest.raises(RobotModelError, match=r"tool 'l1' is welded to link 'l1'; expected the "
                                              r"last link 'l3'"):
        load_model(path, tool="l1")


def test_task_the_arm_cannot_serve(tmp_path):
    planar = write(tmp_path, mjcf(link("l1", hinge("j1"), link("l2", hinge("j2"))), ), "p.xml")
    with pytest.raises(RobotModelError, match=r"p\.xml: task 'position' has 3 dimensions; arm "
                                              r"'p' has only 2 joints"):
        load_arm(planar)
    with pytest.raises(RobotModelError, match=r"task 'pose' has 6 dimensions; arm 'haptic3' has "
                                              r"only 3 joints"):
        builtin_arm("haptic3", task="pose")
    flat3 = write(tmp_path, mjcf(link("l1", hinge("j1"), link("l2", hinge("j2"), link(
        "l3", hinge("j3"), '<site name="tool" pos="0.2 0 0"/>')))), "flat.xml")
    with pytest.raises(RobotModelError, match=r"flat\.xml: task 'position' needs the tool to "
                                              r"move in 3 independent directions; arm 'flat' "
                                              r"moves it in at most 2"):
        load_arm(flat3, task="position")
    with pytest.raises(RobotModelError, match=r"task 'planar' needs an arm moving in the base "
                                              r"x-y plane; joint 'joint2' \(revolute\) is not "
                                              r"along z"):
        builtin_arm("haptic3", task="planar")
    with pytest.raises(ParameterError, match=r"task: expected one of position, planar, pose, x; "
                                             r"got 'joint'"):
        builtin_arm("haptic3", task="joint")


def test_home_errors():
    with pytest.raises(ParameterError, match=r"home: joint 'joint2' at 2 is outside its limits "
                                             r"\[0, 1\.8326\]"):
        builtin_arm("haptic3", home=(0.0, 2.0, -1.0))
    with pytest.raises(SingularConfigurationError, match=r"home: configuration \(0\.3, 0\.0, "
                                                         r"-0\.9\) is singular for task 'planar'"):
        builtin_arm("planar3r", home=(0.3, 0.0, -0.9))
    with pytest.raises(ParameterError, match=r"home: expected shape \(3,\), got shape \(2,\)"):
        builtin_arm("planar3r", home=(0.3, 1.0))
    with pytest.raises(ParameterError, match=r"robot: unknown built-in robot 'ur5'; expected one "
                                             r"of planar3r, haptic3, puma560, puma560-urdf"):
        builtin_robot("ur5")


def test_call_arguments_are_checked():
    arm = builtin_arm("planar3r")
    with pytest.raises(ParameterError, match=r"qd: expected shape \(3,\), got shape \(4,\)"):
        arm.bias_forces(np.zeros(3), np.zeros(4))
    with pytest.raises(ParameterError, match=r"q: expected finite values"):
        arm.mass_matrix([0.0, np.nan, 0.0])
    with pytest.raises(ParameterTypeError, match=r"tau: expected numbers of shape \(3,\)"):
        arm.forward_dynamics(np.zeros(3), np.zeros(3), "abc")
    with pytest.raises(ParameterError, match=r"q: joint 'joint1' at 3 is outside its limits"):
        builtin_arm("haptic3").check_limits([3.0, 0.5, -1.0])


def test_rollout_arguments_are_checked():
    from bilateral.robots.chain.rollout import rollout

    arm = builtin_arm("planar3r")
    with pytest.raises(ParameterError, match=r"tau: expected shape \(steps, 3\), got shape "
                                             r"\(5, 2\)"):
        rollout(arm, arm.home, np.zeros(3), np.zeros((5, 2)), 1e-3)
    with pytest.raises(ParameterError, match=r"dt: expected values > 0"):
        rollout(arm, arm.home, np.zeros(3), np.zeros((5, 3)), 0.0)
    with pytest.raises(ParameterError, match=r"substeps: expected an integer >= 1"):
        rollout(arm, arm.home, np.zeros(3), np.zeros((5, 3)), 1e-3, substeps=0)
    with pytest.raises(ParameterError, match=r"tau: expected finite values"):
        rollout(arm, arm.home, np.zeros(3), np.full((5, 3), np.inf), 1e-3)


def test_chain_arm_direct(tmp_path):
    model = load_model(write(tmp_path, mjcf(arm3())))
    assert ChainArm(model, "position", (0.0, 0.5, 1.0)).task_dim == 3


def _model_fields(**change):
    model = builtin_arm("planar3r").model
    fields = {f: getattr(model, f) for f in model.__dataclass_fields__}
    fields.update(change)
    return fields


@pytest.mark.parametrize("change, match", [
    (dict(joint_names=()), r"joint_names: expected at least one joint, as many links and "
                           r"joint types; got 0 joints, 3 links, 3 types"),
    (dict(axis=np.zeros((2, 3))), r"axis: expected shape \(3, 3\), got shape \(2, 3\)"),
    (dict(gravity=(0.0, np.nan, 0.0)), r"gravity: expected finite values"),
    (dict(joint_types=("revolute", "helical", "revolute")),
     r"joint 'joint2': type 'helical'; expected one of revolute, prismatic"),
    (dict(mass=(1.0, 1.0, -1.0)), r"link 'link3' \(joint 'joint3'\): mass -1 kg; expected > 0"),
    (dict(axis=((0, 0, 1), (0, 0, 2), (0, 0, 1))),
     r"joint 'joint2': axis \(0\.0, 0\.0, 2\.0\); expected a unit vector"),
    (dict(damping=(0.0, -1.0, 0.0)), r"joint 'joint2': damping -1, armature 0, limits \[-inf, "
                                     r"inf\]; expected damping >= 0"),
])
def test_a_model_built_in_memory_is_checked(change, match):
    from bilateral.robots.chain import ChainModel

    with pytest.raises(ParameterError, match=match):
        ChainModel(**_model_fields(**change))


def test_forward_dynamics_reports_a_mass_matrix_that_is_not_positive_definite():
    """Only a changed array can get there (a model is checked); the kernel says so instead of
    returning garbage, and the rollout stops with the cause."""
    from bilateral.errors import SimulationDiverged
    from bilateral.robots.chain import kernels as K
    from bilateral.robots.chain.rollout import rollout

    arm = builtin_arm("planar3r")
    arm.arrays.armature[:] = -100.0  # the arm's own copy of the arrays
    out = np.empty(3)
    assert not K.forward_dynamics_into(np.array(arm.home), np.zeros(3), np.zeros(3),
                                       arm.arrays, arm.work, out)
    assert np.all(np.isnan(out))
    with pytest.raises(SimulationDiverged, match=r"rollout: the mass matrix is not positive "
                                                 r"definite at t = 0 s") as info:
        rollout(arm, arm.home, np.zeros(3), np.zeros((5, 3)), 1e-3)
    assert info.value.trace.shape == (1, 6)


def test_without_mujoco_the_loader_says_what_to_install(monkeypatch):
    import sys

    from bilateral.errors import MissingDependencyError
    from bilateral.robots.chain import builtin_path

    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco now raises ImportError
    with pytest.raises(MissingDependencyError, match=r"load_model: reading MJCF/URDF needs "
                                                     r"MuJoCo \(pip install 'mujoco>=3.3', a "
                                                     r"dependency of the package\)"):
        load_model(builtin_path("puma560"))
