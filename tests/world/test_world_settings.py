"""Bad ``[slave.world]`` settings end in one line naming the key or the file (status 2 from
the CLI); a scene built for the robot passes the check."""

from pathlib import Path

import numpy as np
import pytest

import bilateral
from bilateral.cli.main import main
from bilateral.errors import BilateralWarning, ParameterError, ScenarioError
from bilateral.world.scene import load_scene
from bilateral.world.spec import SCENES_DIR, WorldSpec, builtin_scenes

SCENE = (SCENES_DIR / "planar3r-wall.xml").read_text()


def _scene(tmp_path, text, name="scene.xml") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def _load(world, **over):
    return bilateral.load_scenario("mujoco-wall", {"slave.world": world, **over})


def test_the_builtin_scene_is_listed_and_is_the_builtin_robot():
    assert "planar3r-wall" in builtin_scenes()
    sc = bilateral.load_scenario("mujoco-wall")
    arm = sc.slave.arms().nominal
    scene = load_scene(sc.slave.world, arm, "planar3r-chain", timestep=1e-4)
    assert scene.model.opt.timestep == 1e-4
    assert list(scene.qadr) == [0, 1, 2] and scene.torque_adr == 3
    # the scene's arm is the robot's exactly: MuJoCo's mass matrix against the chain's (CRBA),
    # both double precision, at seeded random configurations
    import mujoco

    data = mujoco.MjData(scene.model)
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, 3)
        data.qpos[:] = q
        mujoco.mj_forward(scene.model, data)
        M = np.zeros((3, 3))
        mujoco.mj_fullM(scene.model, data, M)
        np.testing.assert_allclose(M, arm.mass_matrix(q), rtol=0, atol=1e-12)
        np.testing.assert_allclose(data.site_xpos[scene.site], arm.tool_pose(q).pos, atol=1e-12)


def test_a_missing_scene_file_is_named(tmp_path):
    missing = str(tmp_path / "nowhere.xml")
    with pytest.raises(ScenarioError, match=r"slave\.world\.scene: no file '.*nowhere\.xml'; "
                                            r"expected an MJCF file or a built-in scene"):
        _load({"scene": missing})


def test_a_file_that_is_not_mjcf_is_named(tmp_path):
    path = _scene(tmp_path, "<mujoco><worldbody><body></mujoco>")
    with pytest.raises(ScenarioError, match=r"slave\.world\.scene: '.*scene\.xml' is not a "
                                            "valid MJCF scene"):
        _load({"scene": path})


@pytest.mark.parametrize("key, name, message", [
    ("sensor", "wrist", r"slave\.world\.sensor: the scene has no sensor 'wrist'; expected the "
                        r"name of a force sensor on the tool's site \(sensors: ee_force, "
                        r"ee_torque\)"),
    ("sensor", "ee_torque", r"slave\.world\.sensor: sensor 'ee_torque' is not a force sensor"),
    ("torque_sensor", "ee_force", r"slave\.world\.torque_sensor: sensor 'ee_force' is not a "
                                  "torque sensor"),
    ("torque_sensor", "", r"slave\.world\.torque_sensor: the slave's task 'planar' has "
                          "rotations"),
])
def test_a_sensor_the_scene_lacks_is_named(key, name, message):
    with pytest.raises(ScenarioError, match=message):
        _load({"scene": "planar3r-wall", key: name})


def test_a_torque_sensor_on_another_site_is_named(tmp_path):
    text = SCENE.replace('<site name="ee" pos="0 0 0" size="0.005"/>',
                         '<site name="ee" pos="0 0 0" size="0.005"/><site name="other"/>')
    text = text.replace('<torque name="ee_torque" site="ee"/>',
                        '<torque name="ee_torque" site="other"/>')
    with pytest.raises(ScenarioError, match=r"slave\.world\.torque_sensor: sensor 'ee_torque' "
                                            "is on another site than 'ee_force'"):
        _load({"scene": _scene(tmp_path, text)})


def test_a_scene_whose_arm_is_not_the_robot_is_named(tmp_path):
    # link 2 of 0.7 m instead of 0.8: the site is off the robot's tool point
    text = SCENE.replace('<body name="link3" pos="0.8 0 0">', '<body name="link3" pos="0.7 0 0">')
    with pytest.raises(ScenarioError, match=r"slave\.world\.sensor: the sensor's site is "
                                            r"0\.1 m from slave\.robot = 'planar3r-chain''s tool "
                                            r"point at q = \[0\.3, 1\.4, -0\.9\]"):
        _load({"scene": _scene(tmp_path, text)})


def test_an_arm_with_another_joint_count_is_named(tmp_path):
    text = SCENE.replace('<joint name="joint3" type="hinge" axis="0 0 1"/>',
                         '<joint name="joint3" type="hinge" axis="0 0 1"/>'
                         '<joint name="joint4" type="hinge" axis="0 1 0"/>')
    with pytest.raises(ScenarioError, match=r"slave\.world\.scene: the arm carrying the "
                                            r"sensor's site has 4 joints, slave\.robot = "
                                            r"'planar3r-chain' has 3"):
        _load({"scene": _scene(tmp_path, text)})


def test_a_ball_joint_on_the_arm_is_named(tmp_path):
    text = SCENE.replace('<joint name="joint3" type="hinge" axis="0 0 1"/>',
                         '<joint name="joint3" type="ball"/>')
    with pytest.raises(ScenarioError, match=r"slave\.world\.scene: joint 'joint3' on the path "
                                            "to the sensor's site is not a hinge or a slide"):
        _load({"scene": _scene(tmp_path, text)})


def test_a_sensor_on_a_body_rather_than_a_site_is_refused(tmp_path):
    # MuJoCo's force sensor takes a site only; its own loader names the problem
    text = SCENE.replace('<force name="ee_force" site="ee"/>',
                         '<force name="ee_force" site="nosuchsite"/>')
    with pytest.raises(ScenarioError, match=r"slave\.world\.scene: '.*' is not a valid MJCF"):
        _load({"scene": _scene(tmp_path, text)})


def test_mass_error_with_a_world_is_refused():
    with pytest.raises(ScenarioError, match=r"slave\.mass_error: 0\.1 with a world; expected 0"):
        bilateral.load_scenario("mujoco-wall", {"slave.mass_error": 0.1})


def test_a_world_on_the_master_is_refused():
    with pytest.raises(ScenarioError, match=r"master\.world: the master is the compiled plant"):
        bilateral.load_scenario("mujoco-wall", {"master.world": {"scene": "planar3r-wall"},
                                                "master.mass_error": 0.0})


def test_a_world_on_the_closed_form_arm_is_an_unknown_key():
    with pytest.raises(ScenarioError, match=r"slave\.world"):
        bilateral.load_scenario("paper-fig4", {"slave.world": {"scene": "planar3r-wall"}})


def test_an_unknown_world_kind_is_named():
    with pytest.raises(ScenarioError, match=r"slave\.world\.kind"):
        _load({"scene": "planar3r-wall", "kind": "bullet"})


def test_a_compiled_environment_beside_a_world_is_refused():
    from bilateral.world.driver import pack_world

    sc = bilateral.load_scenario("mujoco-wall", {"environment": {"kind": "plane",
                                                                 "point": [0.05, 0.0]}})
    with pytest.raises(ParameterError, match=r"environment\.kind: 'plane' with a slave world; "
                                             r"expected the \[environment\] table left out"):
        pack_world(sc)


def test_alpha_s_beside_a_world_warns():
    from bilateral.world.driver import check_world_scenario

    sc = bilateral.load_scenario("mujoco-wall", {"interaction.alpha_s": 1.0})
    with pytest.warns(BilateralWarning, match=r"interaction\.alpha_s = 1 is not used"):
        check_world_scenario(sc)


def test_a_table_without_a_world_serialises_as_before():
    sc = bilateral.load_scenario("haptic3-puma560")
    assert "world" not in sc.resolved()["slave"]
    world = bilateral.load_scenario("mujoco-wall")
    assert world.resolved()["slave"]["world"]["scene"] == "planar3r-wall"
    assert bilateral.scenario.validate_scenario(world.resolved()) == world


@pytest.mark.parametrize("override, word", [
    ("slave.world.scene='missing.xml'", "slave.world.scene: no file 'missing.xml'"),
    ("slave.world.sensor='wrist'", "slave.world.sensor: the scene has no sensor 'wrist'"),
    ("slave.world.scene='{bad}'", "slave.world.sensor: the sensor's site is 0.1 m from"),
])
def test_cli_bad_world_settings_end_with_status_2_and_one_line(override, word, tmp_path,
                                                              capsys):
    bad = _scene(tmp_path, SCENE.replace('<body name="link3" pos="0.8 0 0">',
                                         '<body name="link3" pos="0.7 0 0">'))
    override = override.replace("{bad}", bad)
    args = ["run", "mujoco-wall", "--out", str(tmp_path / "r"), "--no-figures", "--set",
            override]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and word in err
    assert not Path(tmp_path / "r").exists()
