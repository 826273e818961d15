"""Wave variables: the kernel is the transform (against an independent numpy replay), the
channel stores energy and never creates it, and it keeps loops bounded where the plain delay
does not."""

import numpy as np
import pytest

from bilateral import load_scenario, simulate, simulate_batch
from bilateral.channels import build_channel
from bilateral.channels.wave import (
    filter_alpha, replay, wave_decode, wave_energy, wave_receive, wave_send,
)
from bilateral.compare.scenarios import with_controller
from bilateral.errors import ScenarioError


def _kernel(xd_m, f_s, x_m, x_s, a_m, scenario):
    """Run both directions' kernels on given signals, as the loop calls them."""
    setup = build_channel(scenario.channel, scenario.simulation)
    ms, sm = setup.master_to_slave, setup.slave_to_master
    buf_ms, buf_sm = np.empty((ms.rows, 9)), np.empty((sm.rows, 6))
    cs_ms, cs_sm = np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64)
    n = xd_m.shape[0]
    f_m, xs_hat, x_sd, xd_sd, a_sd = (np.empty((n, 3)) for _ in range(5))
    z = (0.0, 0.0, 0.0)
    for k in range(n):
        wave_send(k, buf_sm, cs_sm, (*x_s[k], *f_s[k]), sm.ip, sm.fp)
        r = wave_receive(k, buf_sm, cs_sm, sm.ip, sm.fp)
        r = wave_decode(k, buf_sm, r, cs_sm, sm.ip, sm.fp, (*x_m[k], *xd_m[k], *z))
        xs_hat[k], f_m[k] = buf_sm[r, :3], buf_sm[r, 3:6]
        wave_send(k, buf_ms, cs_ms, (*x_m[k], *xd_m[k], *a_m[k]), ms.ip, ms.fp)
        r = wave_receive(k, buf_ms, cs_ms, ms.ip, ms.fp)
        r = wave_decode(k, buf_ms, r, cs_ms, ms.ip, ms.fp, (*x_s[k], *z, *f_s[k]))
        x_sd[k], xd_sd[k], a_sd[k] = buf_ms[r, :3], buf_ms[r, 3:6], buf_ms[r, 6:9]
    return f_m, xs_hat, x_sd, xd_sd, a_sd


@pytest.mark.parametrize("cutoff", [0.0, 5.0])
def test_kernel_is_the_wave_transform(cutoff):
    s = load_scenario("paper-fig4", {"simulation.duration": 1.0, "channel.kind": "wave",
                                     "channel.delay": 0.007, "channel.impedance": [5, 10, 2],
                                     "channel.filter_cutoff": cutoff,
                                     "channel.drift_gain": 0.0})
    rng = np.random.default_rng(0)
    n = 600
    xd_m, f_s, a_m = rng.normal(size=(n, 3)), rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    x_m = np.cumsum(xd_m, axis=0) * 1e-3
    x_s = rng.normal(size=(n, 3))
    f_m, xs_hat, x_sd, xd_sd, a_sd = _kernel(xd_m, f_s, x_m, x_s, a_m, s)
    ref = replay(xd_m, f_s, 7, [5, 10, 2], filter_alpha(cutoff, 1e-3), 1e-3)
    # the same arithmetic in another order: agreement to a few rounding errors of O(1) values
    assert np.allclose(f_m, ref.force_master, rtol=0, atol=1e-12)
    assert np.allclose(xd_sd, ref.velocity_slave, rtol=0, atol=1e-12)
    # the slave's position command integrates its velocity command (no drift correction)
    assert np.allclose(x_sd[1:], x_m[0] + 1e-3 * np.cumsum(xd_sd[:-1], axis=0), atol=1e-12)
    # a_m is forwarded as sent, delayed
    assert np.array_equal(a_sd[7:], a_m[:-7])
    # before the first wave arrives the master feels the damping b, the slave gives way
    assert np.allclose(f_m[:7], xd_m[:7] * [5, 10, 2], atol=1e-15)
    assert np.allclose(xd_sd[:7], -f_s[:7] / [5, 10, 2], atol=1e-15)


def test_the_channel_never_creates_energy():
    # energy balance of the channel from the trace: E(t) = dt sum (xd_m F_m - xd_sd F_s) >= 0;
    # without a filter it is the energy of the waves in transit, (dt/2) sum over the last
    # delay of (u_m^2 + v_s^2), so it is >= 0 up to the rounding of the running sum
    for cutoff in (0.0, 2.0):
        for delay in (0.001, 0.02, 0.1):
            s = load_scenario("paper-fig4", {"simulation.duration": 5.0, "channel.kind": "wave",
                                             "channel.delay": delay,
                                             "channel.filter_cutoff": cutoff})
            e = wave_energy(simulate(s))
            scale = np.sum(np.abs(e.power_master)) * 1e-3
            assert e.energy.min() >= -1e-12 * scale, (cutoff, delay, e.energy.min())
            assert e.energy.max() > 0


def test_energy_needs_a_wave_trace_of_every_tick():
    with pytest.raises(ValueError, match="channel.kind: expected 'wave'"):
        wave_energy(simulate(load_scenario("paper-fig4", {"simulation.duration": 0.1})))
    s = load_scenario("paper-fig4", {"simulation.duration": 0.1, "channel.kind": "wave",
                                     "simulation.log_every": 2})
    with pytest.raises(ValueError, match="simulation.log_every: expected 1"):
        wave_energy(simulate(s))


@pytest.mark.parametrize("over, words", [
    ({"channel.delay": 0.0}, "channel.delay: expected a whole number >= 1"),
    ({"channel.delay": 0.0015}, "channel.delay: expected a whole number >= 1"),
    ({"channel.delay": 30.0}, "channel.delay: expected less than simulation.duration"),
    ({"channel.impedance": 0.0}, r"channel.impedance: expected values > 0"),
    ({"channel.impedance": [1, -1, 1]}, r"channel.impedance: expected values > 0"),
    ({"channel.filter_cutoff": -1.0}, r"channel.filter_cutoff: expected a finite value >= 0"),
    ({"channel.drift_gain": float("nan")}, r"channel.drift_gain: expected a finite value"),
])
def test_bad_wave_settings(over, words):
    with pytest.raises(ScenarioError, match=words):
        load_scenario("paper-fig4", {"channel.kind": "wave", **over})


STIFF_PP = {"simulation.duration": 10.0, "controllers.position_position.kp": 1000.0,
            "controllers.position_position.kd": 10.0}


def test_waves_keep_position_position_bounded_where_the_delay_breaks_it():
    # stiff position-position coupling (K_p = 1000 N/m, K_d = 10 N s/m) on Fig. 4's operator
    # and environment: over a plain delay of 50, 100 and 200 ms each way the loop diverges
    # (measured: within 10 s; it holds at 20 ms); over waves (b = 10 N s/m, 2 Hz filter,
    # drift gain 1/s) it stays bounded (measured |x_m| <= 0.23 m, the ideal loop's 0.25)
    delays = (0.05, 0.1, 0.2)
    runs = [with_controller("paper-fig4", "position-position",
                            overrides={**STIFF_PP, "channel.kind": kind, "channel.delay": d})
            for kind in ("delay", "wave") for d in delays]
    traces = simulate_batch(runs)
    plain, wave = traces[:3], traces[3:]
    assert all(t.status == "diverged" for t in plain), [t.cause for t in plain]
    for t in wave:
        assert t.status == "ok"
        assert np.abs(t["xm"]).max() < 0.3
        e = wave_energy(t)
        assert e.energy.min() >= -1e-12 * np.sum(np.abs(e.power_master)) * 1e-3


def test_wave_link_scenario_is_stable_and_its_plain_delay_is_not():
    # its whole 20 s: with a 2 Hz filter a mode growing 0.595 /s ends the run at 17.5 s, which
    # a 10 s run did not show (tests/twoport/test_delayed.py)
    s = load_scenario("wave-link")
    assert s.simulation.duration == 20.0
    tr = simulate(s)
    assert tr.status == "ok"
    # bounded under the periodic drive: RMS error over the last 5 s within 1.5 times that of
    # the first 5 s (a 60 s run measured 3.9 against 3.8 mm over its last and first 10 s; a
    # mode growing 0.595 /s would multiply it by e^(0.595 * 15) ~ 7,500)
    e = np.linalg.norm(tr["xs"][:, :2] - tr["xm"][:, :2], axis=1)
    assert np.sqrt(np.mean(e[tr.t > 15.0] ** 2)) < 1.5 * np.sqrt(np.mean(e[tr.t < 5.0] ** 2))
    s = load_scenario("wave-link", {"simulation.duration": 10.0})
    from bilateral.scenario import validate_scenario

    plain = s.resolved()
    plain["channel"] = {"kind": "delay", "delay": 0.1}
    assert simulate(validate_scenario(plain)).status == "diverged"
