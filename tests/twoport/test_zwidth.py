"""Z-width against sample rate and delay."""

import numpy as np
import pytest

from bilateral.compare.scenarios import with_controller
from bilateral.errors import ParameterError
from bilateral.twoport import analyze
from bilateral.twoport.hybrid import z_width
from bilateral.twoport.onedof import OneDofPair, hybrid_closed_form
from bilateral.twoport.zwidth import z_width_sweep

W = np.logspace(0, 2, 12)


@pytest.fixture(scope="module")
def pp():
    return with_controller("paper-fig5", "position-position")


def test_sweep_rows_and_consistency_with_the_analysis(pp):
    rows = z_width_sweep(pp, [1e-3, 5e-4], [0.0, 0.01], W)
    assert [(r["dt"], r["delay"], r["ticks"]) for r in rows] == [
        (1e-3, 0.0, 0), (1e-3, 0.01, 10), (5e-4, 0.0, 0), (5e-4, 0.01, 20)]
    _, _, width = analyze(pp, w=W).z_width()
    # the scenario's own dt and delay: the same linearisation, the same numbers
    assert rows[0]["z_width_db_min"] == pytest.approx(np.min(width), rel=1e-9)
    assert rows[0]["z_width_db_max"] == pytest.approx(np.max(width), rel=1e-9)
    assert all(r["closed_loop_stable"] for r in rows)
    # why the width hardly moves with dt (docs/analysis.md, "The Z-width sweep"): it is the
    # 1-DOF pair's, apparent mass 1.3 kg on every axis (inverse dynamics on a model 30 %
    # light, M_n = 1 kg), K_p = 50, K_d = 10, b_m = 10, b_s = 0: largest at the band's lowest
    # frequency, where |z_max / z_min| -> K_p / (w (b_m + b_s)); the sampled loop departs
    # from the continuous closed form by O(w dt) (at 1 rad/s, 1e-3 relative: 0.01 dB)
    pair = OneDofPair(M_m=1.3, M_s=1.3, K_p=50.0, K_d=10.0, b_m=10.0, b_s=0.0)
    _, _, w1 = z_width(hybrid_closed_form(pair, W))
    for r in rows:
        if r["delay"] == 0.0:
            assert r["z_width_db_max"] == pytest.approx(np.max(w1), abs=0.01)
            # the minimum sits at the band's top (100 rad/s, w dt = 0.1 at 1 ms): measured
            # 0.036 dB off at dt = 1 ms
            assert r["z_width_db_min"] == pytest.approx(np.min(w1), abs=0.05)
        assert r["w_at_max"] == W[0]


@pytest.mark.parametrize("dts, delays, w, match", [
    ([0.0], [0.0], W, "dt: expected a finite value > 0"),
    ([1e-3], [0.0105], W, "delay: expected a whole number >= 0 of dt"),
    ([1e-3], [-0.01], W, "delay: expected a whole number >= 0 of dt"),
    ([1e-2], [0.0], np.array([1.0, 400.0]), "w: expected below the Nyquist frequency"),
])
def test_bad_sweep(pp, dts, delays, w, match):
    with pytest.raises(ParameterError, match=match):
        z_width_sweep(pp, dts, delays, w)


def test_the_sweep_is_stable_with_and_without_delay(pp):
    # an earlier note had position-position at 1 ms unstable with no delay and stable at 10
    # ticks. Not so, today or at the commit that added the sweep: the slowest mode (the
    # operator's spring on the pair's common position) has |z| = 0.999888 at no delay and
    # moves outwards with the delay, 0.999897 at 10 ticks and 0.999905 at 20; at 0.5 ms,
    # 0.999944 to 0.999953 (the same time constants, 8.9 s to 10.6 s, in ticks of half the
    # length). Values to 1e-6: the linearisation's differences are exact to ~1e-10.
    rows = z_width_sweep(pp, [1e-3, 5e-4], [0.0, 0.01, 0.02], W)
    rho = [r["closed_loop_spectral_radius"] for r in rows]
    np.testing.assert_allclose(rho, [0.999888, 0.999897, 0.999905, 0.999944, 0.999949,
                                     0.999953], atol=1e-6)
    assert all(r["closed_loop_stable"] for r in rows)
    assert rho[0] < rho[1] < rho[2] and rho[3] < rho[4] < rho[5]


@pytest.mark.slow
def test_the_simulator_agrees_the_sweep_is_stable(pp):
    # started at rest with a kick of 1e-3 rad/s on the master's joints, 20 s: the envelope
    # does not grow over the second half at 0, 10 or 20 ticks
    from bilateral.twoport.crosscheck import grows

    assert not any(grows(pp, d, 20.0) for d in (0, 10, 20))
