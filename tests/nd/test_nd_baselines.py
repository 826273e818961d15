"""Position-force and four-channel on chain arms: the planar loop's traces on the paper's arm
through the chain kernels, and runs on the built-in chain scenarios."""

import numpy as np
import pytest

from bilateral import load_scenario, simulate
from bilateral.controllers.nd import ND_PAIRS

CHAIN = {"master.robot": "planar3r-chain", "slave.robot": "planar3r-chain"}
GROUPS = ("qm", "qs", "xm", "xs", "vm", "vs", "fh", "fe", "fm", "fs", "am", "S")

# a cold numba cache compiles the loop of each combination of parts and dimensions first
# (minutes on a loaded 2-core machine); warm, each test takes seconds
# each test compiles the chain loop of a pair (minutes cold on 2 cores); CI runs them with
# the slow checks
pytestmark = [pytest.mark.slow, pytest.mark.timeout(1200)]


def _pair(kind, duration, **over):
    return {"controllers": {"kind": kind}, "simulation.duration": duration, **over}


def test_both_pairs_are_registered_for_chain_arms():
    assert {"position-force", "four-channel"} <= set(ND_PAIRS.names())
    assert ND_PAIRS.names()[:3] == ("proposed", "model-based", "position-position")


# The chain kernels (RNEA regressor, LU solves of J) and the closed form compute the same
# quantities in another order: each differs by a few ulps per tick. Position-force uses them
# only in the slave's inverse dynamics: every signal agrees to ~1e-13 of its size after 1 s
# (measured 2e-13 N on f_s). The four-channel master differentiates the received x_s twice:
# a rounding difference of eps * |x| ~ 2e-16 m becomes ~4 eps |x| / dt^2 ~ 1e-9 m/s^2 in its
# acceleration at dt = 1 ms, so its forces and accelerations agree to ~5e-9 (measured) and
# the integrated motion, which averages that noise, to ~1e-12.
@pytest.mark.parametrize("kind, tol_motion, tol_force", [
    ("position-force", 1e-12, 1e-11),
    ("four-channel", 1e-11, 1e-7),
])
def test_on_the_paper_arm_through_the_chain_kernels_the_trace_is_the_planar_loops(
        kind, tol_motion, tol_force):
    planar = simulate(load_scenario("paper-fig4", _pair(kind, 1.0)))
    chain = simulate(load_scenario("paper-fig4", _pair(kind, 1.0, **CHAIN)))
    assert planar.status == chain.status == "ok"
    for g in GROUPS:
        tol = tol_force if g in ("fm", "fs", "am") else tol_motion
        scale = max(1.0, float(np.abs(planar[g]).max()))
        assert np.abs(chain[g] - planar[g]).max() <= tol * scale, g
    assert np.abs(planar["fm"]).max() > 0.1 and np.abs(planar["xs"]).max() > 1e-2  # not idle


def test_the_position_force_master_reflects_the_force_on_an_arm_without_gravity():
    tr = simulate(load_scenario("puma560-fig4", _pair("position-force", 1.0)))
    assert tr.status == "ok"
    # f_m = -k_f f_e - B_m xd_m exactly (k_f = 1, B_m = 10 by default; no gravity, so no
    # weight term): the logged command is the law to rounding
    assert np.abs(tr["fm"] - (-tr["fe"] - 10.0 * tr["vm"])).max() < 1e-13
    assert np.abs(tr["am"]).max() == 0.0 and np.abs(tr["S"]).max() == 0.0
    assert np.abs(tr["fe"]).max() > 1e-3


def test_the_position_force_master_holds_its_weight_under_gravity():
    tr = simulate(load_scenario("haptic3-puma560", _pair("position-force", 2.0)))
    assert tr.status == "ok"
    late = tr.t > 1.0
    # the servo (K_p = 100, K_d = 20, exact models, inverse dynamics: 10 rad/s, damping 1)
    # follows a master moving at ~1 rad/s within a few per cent of its motion
    assert np.abs(tr["xs"] - tr["xm"])[late].max() < 0.1 * np.abs(tr["xm"]).max()
    assert np.abs(tr["xm"]).max() > 5e-3
    # without the weight term the master falls (gravity ~9.8 m/s^2 for 2 s: metres); with it
    # it stays where the operator's springs and f_e hold it, centimetres from home
    assert np.abs(tr["xm"]).max() < 0.1
    # and its command carries the weight: f_m - (-f_e - B xd_m) = J^-T g(q_m) of its nominal
    # model (exact here), computed independently by the arm's Python API at some rows
    arm = load_scenario("haptic3-puma560").master.arms().nominal
    extra = tr["fm"] - (-tr["fe"] - 10.0 * tr["vm"])
    for k in (0, 700, 2000):
        q = tr["qm"][k]
        weight = np.linalg.solve(arm.task_jacobian(q).T, arm.gravity_forces(q))
        assert np.abs(extra[k] - weight).max() < 1e-12 * max(1.0, np.abs(weight).max())
    assert np.abs(extra).max() > 0.3  # a weight of tenths of a newton at the handle


# The transparent pair leaves the common motion to the operator and the environment alone
# (f_h = f_e: no impedance of its own); at the scenarios' operator amplitudes (1 N and
# 0.2 N) that motion reaches a master joint limit within 2 s (a run marked diverged with that
# cause, measured at 1.8 s and 1.5 s), so these runs drive it with a fifth of it
# (force_ratio: with exact models, haptic3-puma560, f_h - f_e is the O(dt) residue of the
# sampled loop; puma560-fig4's plants are 30 % heavier than the model, and the unmodelled
# inertia times the acceleration shows in f_h - f_e: measured 14 % of the peak f_h there,
# as the planar arm's four-channel loses transparency with the model error, docs/baselines.md)
@pytest.mark.parametrize("scenario, amplitude, force_ratio", [("puma560-fig4", 0.2, 0.2),
                                                              ("haptic3-puma560", 0.04, 0.05)])
def test_four_channel_is_transparent_on_the_chain_scenarios(scenario, amplitude, force_ratio):
    tr = simulate(load_scenario(scenario, _pair("four-channel", 3.0, **{
        "interaction.alpha_0.amplitude": amplitude})))
    assert tr.status == "ok"
    late = tr.t > 1.0
    # with the transparency-optimal gains e obeys 2 M_n edd + 40 ed + 200 e = (model error)
    # and f_h - f_e -> 0: both small next to the motion and the forces exchanged
    e = np.abs(tr["xs"] - tr["xm"])[late].max()
    assert e < 0.05 * np.abs(tr["xm"]).max()
    df = np.abs(tr["fh"] - tr["fe"])[late].max()
    assert df < force_ratio * np.abs(tr["fh"]).max()
