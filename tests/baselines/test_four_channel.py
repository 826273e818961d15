"""Lawrence's four-channel pair: transparency in free motion, and where it breaks."""

import numpy as np
import pytest

from bilateral import simulate
from bilateral.scenario import validate_scenario

AMP = 0.3  # operator's active force [N]; larger drives the transparent master to its singularity


def _free(dt, **fc):
    return validate_scenario({
        "simulation": {"duration": 5.0, "dt": dt},
        "interaction": {"alpha_s": 0.0, "alpha_0": {"amplitude": AMP}},  # free motion
        "controllers": {"kind": "four-channel", "four_channel": fc}})


@pytest.fixture(scope="module")
def runs():
    return {(dt, c5): simulate(_free(dt, c5=c5)) for dt in (1e-3, 5e-4) for c5 in (0.0, -1.0)}


@pytest.mark.parametrize("c5", [0.0, -1.0])
def test_free_motion_tracking_error_near_zero(runs, c5):
    tr = runs[(1e-3, c5)]
    assert tr.status == "ok"
    e = np.abs(tr["xs"] - tr["xm"]).max()
    motion = np.abs(tr["xm"]).max()
    # Exact models, zero initial error: in continuous time e = 0 for ever. The sampled loop's
    # error comes from the master's one-tick-late estimates of xd_s, xdd_s: measured 9e-6 m
    # (C_2 = C_3 = 1) against 0.11 m of motion. Bound 1e-3 of the motion, and require that it
    # vanishes with dt at least to first order (measured ratios 2.3 for C_3 = 1, 3.4 for C_3 = 0,
    # where the slave ignores forces and only the feed-forward lag is left).
    assert e < 1e-3 * motion
    e_half = np.abs(runs[(5e-4, c5)]["xs"] - runs[(5e-4, c5)]["xm"]).max()
    assert e / e_half > 1.8


def test_operator_feels_nothing_in_free_motion(runs):
    """Transparency with no environment: f_h = f_e = 0, so the operator's own dynamics alone
    set the motion, xd + lambda x = alpha_0 / alpha_m: x(t) = A (sin t - cos t + e^-t) / 4."""
    dev = {}
    for dt in (1e-3, 5e-4):
        tr = runs[(dt, 0.0)]
        closed = np.outer(AMP * (np.sin(tr.t) - np.cos(tr.t) + np.exp(-tr.t)) / 4.0, np.ones(3))
        dev[dt] = np.abs(tr["xm"] - closed).max()
        # what remains of f_h is the sampled loop's: measured 2 % of the active force at 1 ms
        assert np.abs(tr["fh"]).max() < 0.05 * AMP
    # measured 1.8e-4 m against 0.11 m of motion at 1 ms, and first order in dt
    assert dev[1e-3] < 5e-3 * np.abs(runs[(1e-3, 0.0)]["xm"]).max()
    assert 1.8 < dev[1e-3] / dev[5e-4] < 2.2


def test_contact_transparency_on_paper_fig5():
    """With the paper's passive environment, heavier true plants (30 %): the operator's force
    and the environment force agree closely and the slave tracks, as the error mode predicts."""
    sc = validate_scenario({"simulation": {"duration": 5.0},
                            "master": {"mass_error": 0.3}, "slave": {"mass_error": 0.3},
                            "controllers": {"kind": "four-channel"}})
    tr = simulate(sc)
    assert tr.status == "ok"
    f = np.linalg.norm(tr["fh"][:, :2], axis=1)
    df = np.linalg.norm(tr["fh"][:, :2] - tr["fe"][:, :2], axis=1)
    # Measured: RMS |f_h - f_e| 0.034 N (5 % of RMS |f_h|), RMS |e_s| 3e-4 m.
    assert np.sqrt(np.mean(df**2)) < 0.1 * np.sqrt(np.mean(f**2))
    assert np.sqrt(np.mean(np.sum((tr["xs"] - tr["xm"])[:, :2] ** 2, axis=1))) < 1e-3


@pytest.mark.parametrize("u", [-0.05, -0.3])
def test_diverges_when_the_model_overestimates_the_masses(u):
    """The acceleration channels close a loop through the master's estimate of xdd_s whose gain
    is the nominal-to-true mass ratio: above one (true plants lighter than the model) it grows
    every tick. Documented in docs/baselines.md; this checks that the simulator says so."""
    sc = validate_scenario({"simulation": {"duration": 2.0},
                            "master": {"mass_error": u}, "slave": {"mass_error": u},
                            "controllers": {"kind": "four-channel"}})
    tr = simulate(sc)
    assert tr.status == "diverged"
    assert tr.t_fail < 1.0  # measured 0.57 s at u = -0.05, 0.06 s at u = -0.3
