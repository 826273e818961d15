"""In contact, the force the scene's sensor measures is the force MuJoCo's contacts exert, and
the logged ``f_e`` is that measurement; the wall pushes, never pulls, and its friction stays in
its cone."""

import numpy as np
import pytest

import bilateral
from bilateral.cli.main import main
from bilateral.world.driver import simulate_world

# the MuJoCo world's tick compiles for the scene's pair (minutes cold on 2 cores); CI runs
# these with the slow checks
pytestmark = [pytest.mark.slow, pytest.mark.timeout(1200)]

CONTACT = {"simulation.duration": 1.5}  # the tool reaches the wall at about 0.9 s


def _tool_wrench_on_world(model, data, tool_body, site):
    """The force and torque (about the site) the tool's contacts exert on the rest of the
    scene, world frame, from ``mj_contactForce`` (contact frame: normal from geom1 to geom2,
    the force geom1 exerts on geom2)."""
    import mujoco

    force, torque, c = np.zeros(3), np.zeros(3), np.zeros(6)
    for i in range(data.ncon):
        con = data.contact[i]
        b1, b2 = model.geom_bodyid[con.geom1], model.geom_bodyid[con.geom2]
        if tool_body not in (b1, b2):
            continue
        sign = 1.0 if b1 == tool_body else -1.0
        mujoco.mj_contactForce(model, data, i, c)
        frame = con.frame.reshape(3, 3)  # rows: normal, two tangents (world)
        f, t = sign * frame.T @ c[:3], sign * frame.T @ c[3:]
        force += f
        torque += t + np.cross(con.pos - data.site_xpos[site], f)
    return force, torque


@pytest.fixture(scope="module")
def contact_run():
    sc = bilateral.load_scenario("mujoco-wall", CONTACT)
    from bilateral.world.driver import pack_world

    scene = pack_world(sc).scene
    seen = []

    def on_tick(k, model, data):
        R = data.site_xmat[scene.site].reshape(3, 3)
        sensor_f = R @ data.sensordata[scene.force_adr:scene.force_adr + 3]
        sensor_t = R @ data.sensordata[scene.torque_adr:scene.torque_adr + 3]
        contact_f, contact_t = _tool_wrench_on_world(model, data, scene.tool_body, scene.site)
        seen.append((k, data.ncon, sensor_f, sensor_t, contact_f, contact_t))

    trace = simulate_world(sc, on_tick=on_tick)
    return trace, seen


def test_the_sensor_balances_the_contact_force_mujoco_reports(contact_run):
    trace, seen = contact_run
    assert trace.status == "ok"
    in_contact = [s for s in seen if s[1] > 0]
    assert len(in_contact) > 400  # the tool presses on the wall from about 0.9 s
    peak = max(np.linalg.norm(s[4]) for s in in_contact)
    assert peak > 1.0
    for k, ncon, sf, st, cf, ct in seen:
        # the tool is massless, so the force its parent transmits (the sensor, from MuJoCo's
        # cfrc_int) is the sum of its contact forces at every instant: the two are sums of the
        # same few doubles in another order, equal to rounding (|f| <= 10 N, 1e-15 relative);
        # 1e-9 N and 1e-11 N m bound that with room
        np.testing.assert_allclose(sf, cf, rtol=0, atol=1e-9)
        np.testing.assert_allclose(st, ct, rtol=0, atol=1e-11)
        if ncon == 0:
            assert np.all(sf == 0.0) and np.all(st == 0.0)


def test_the_logged_force_is_the_sensors_reading_at_the_tick(contact_run):
    trace, seen = contact_run
    fe = trace["fe"]
    for k, _, sf, st, _, _ in seen[::37]:
        # on_tick(k) sees the state at t_{k+1}, which tick k + 1 measures and logs
        np.testing.assert_allclose(fe[k + 1], [sf[0], sf[1], st[2]], rtol=1e-14, atol=1e-15)


def test_the_wall_pushes_never_pulls_and_friction_stays_in_its_cone(contact_run):
    trace, seen = contact_run
    fe = trace["fe"]
    # the wall's normal is -x: the slave's force on it has F_x >= 0 (MuJoCo's contact force is
    # unilateral by construction; rounding only)
    assert fe[:, 0].min() >= -1e-12
    pressing = fe[:, 0] > 0.5
    assert pressing.sum() > 400
    # elliptic cone, mu = 0.3 (the scene's): |F_y| <= mu F_x to the solver's tolerance; the
    # operator drags the tool along the wall (+y), so it slides and the friction is mu F_x
    ratio = np.abs(fe[pressing, 1]) / fe[pressing, 0]
    assert ratio.max() <= 0.3 * (1 + 1e-6)
    assert np.median(ratio) > 0.29
    # (the compiled walls are frictionless: their F_y is 0 here; docs/contact.md)


def test_cli_run_writes_trace_metrics_and_figures(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "mujoco-wall", "--out", str(out), "--set",
                 "simulation.duration=0.3"]) == 0
    names = {p.name for p in out.rglob("*") if p.is_file()}
    assert any(n.startswith("trace") for n in names), names
    assert any(n.startswith("metrics") for n in names), names
    assert any(n.endswith(".png") for n in names), names
