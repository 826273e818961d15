"""The wave channel linearised: its own two-port against the closed form, and the loop over
it against the simulator."""

import numpy as np
import pytest

from bilateral.scenario import load_scenario
from bilateral.twoport import analyze
from bilateral.twoport.criteria import llewellyn
from bilateral.twoport.crosscheck import sine_check
from bilateral.twoport.wave_channel import channel_hybrid, closed_form_hybrid

W = np.logspace(-1, 3, 60)


def _wave(**channel):
    over = {"channel.delay": 0.01, **{f"channel.{k}": v for k, v in channel.items()}}
    return load_scenario("wave-link", over)


@pytest.mark.parametrize("drift", [0.0, 1.0])
def test_the_unfiltered_channel_is_the_lossless_closed_form(drift):
    # the decoded force and velocity do not depend on the drift correction (it acts on the
    # position estimates only); the kernel is linear, so the match is to rounding
    sc = _wave(filter_cutoff=0.0, drift_gain=drift, impedance=10.0)
    H = channel_hybrid(sc, W)
    z = np.exp(1j * W * sc.simulation.dt)
    np.testing.assert_allclose(H, closed_form_hybrid(10.0, 10, z), rtol=1e-9, atol=1e-12)
    ll = llewellyn(H)
    np.testing.assert_allclose(ll.eta[:, 0], 1.0, atol=1e-9)   # lossless: eta = 1 exactly
    assert np.all(ll.holds)


# compiles a loop of its own (minutes cold on 2 cores); CI runs it with the slow checks
@pytest.mark.slow
def test_the_filtered_channel_stays_absolutely_stable():
    # the first-order filter on each incoming wave has gain <= 1, so the channel stays
    # passive (Niemeyer and Slotine): Llewellyn holds at every frequency and for any delay
    for delay in (0.001, 0.01, 0.1):
        H = channel_hybrid(_wave(delay=delay), W)
        ll = llewellyn(H)
        assert np.all(ll.holds), (delay, np.min(ll.eta))
        assert np.min(ll.eta) > 1.0 - 1e-9


def test_analyze_handles_a_wave_scenario():
    an = analyze(_wave(), w=np.logspace(0, 2, 8))
    assert an.H.shape == (8, 6, 6)
    assert any(s.startswith("wave_sm[") for s in an.linear.two_port.state_labels)
    assert an.linear.delays == (10, 10)


@pytest.mark.slow
def test_sine_response_over_waves_matches_the_simulator():
    # measured 2.3e-9 at 2 rad/s (wave-link with a 10 ms delay): the linear model is the
    # loop's own kernels, so only the differences' rounding (~1e-10 relative) and the
    # transient's e^-20 remain
    res = sine_check(_wave(), [2.0, 20.0])
    assert all(r.error < 1e-7 for r in res), [r.error for r in res]
