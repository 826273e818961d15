"""Without contact, the slave stepped by MuJoCo is the compiled slave: both are classical RK4
with the same step on the same arm under the same held torques."""

from pathlib import Path

import numpy as np
import pytest

import bilateral
from bilateral.world.driver import simulate_world
from bilateral.world.spec import SCENES_DIR

# the operator pulls the master back (-x) and along +y: the tool moves away from the wall and
# the post, so the scene's contacts never act (checked)
FREE = {"simulation.duration": 1.0, "interaction.alpha_0.amplitude": [-4.0, 1.0, 0.0]}


def _pair(overrides, scene=None):
    sc = bilateral.load_scenario("mujoco-wall", {**FREE, **overrides})
    if scene is not None:
        sc = sc.replace(**{"slave.world.scene": scene})
    contacts = []
    world = simulate_world(sc, on_tick=lambda k, m, d: contacts.append(d.ncon))
    compiled = bilateral.simulate(sc.replace(**{"slave.world": None}))
    assert world.status == compiled.status == "ok"
    assert max(contacts) == 0
    return world, compiled


# compiles a loop of its own (minutes cold on 2 cores); CI runs it with the slow checks
@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
def test_without_contact_the_mujoco_slave_is_the_compiled_slave():
    world, compiled = _pair({})
    assert np.abs(compiled["xs"][:, 0]).max() > 0.05  # the slave moves 5 cm and more
    # The two integrators are the same method (classical RK4, h = dt / 8 = 125 us) on the same
    # ODE with the same held torques: their truncation errors are the same term for term
    # (each about 1.4e-12 rad here: the compiled run's change from 8 to 16 substeps) and cancel
    # in the difference. What is left is rounding of two evaluation orders of the same
    # dynamics, a random walk of about sqrt(8000 steps) x 2.2e-16 x |q| ~ 3e-14 rad (measured:
    # 2.2e-16 rad over 2 s). The tolerance, 1e-13 rad, is below either run's own truncation
    # error, so another integrator or another step fails it (MuJoCo's Euler: about 5e-6 rad).
    np.testing.assert_allclose(world["qs"], compiled["qs"], rtol=0, atol=1e-13)
    np.testing.assert_allclose(world["vs"], compiled["vs"], rtol=0, atol=1e-11)
    # the master is the compiled plant in both, fed the same packets: bit for bit up to the
    # slave's rounding fed back through the controllers
    np.testing.assert_allclose(world["qm"], compiled["qm"], rtol=0, atol=1e-13)
    np.testing.assert_allclose(world["fs"], compiled["fs"], rtol=0, atol=1e-9)
    assert np.all(world["fe"] == 0.0)


@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
def test_with_mujocos_euler_the_gap_is_first_order_in_the_step(tmp_path):
    # the same comparison with the scene's integrator set to MuJoCo's semi-implicit Euler: the
    # gap is Euler's own error, O(h): halving h (16 substeps) halves it (measured 9.7e-6 and
    # 4.3e-6 rad over 2 s, ratio 2.3), which shows the RK4 agreement above is not an accident
    text = (SCENES_DIR / "planar3r-wall.xml").read_text()
    euler = Path(tmp_path / "euler.xml")
    euler.write_text(text.replace('integrator="RK4"', 'integrator="Euler"'))
    gaps = []
    for n in (8, 16):
        world, compiled = _pair({"simulation.substeps": n}, scene=str(euler))
        gaps.append(np.abs(world["qs"] - compiled["qs"]).max())
    assert gaps[0] > 1e-7
    assert 1.6 < gaps[0] / gaps[1] < 2.8
