"""The time-domain passivity channel: its observers and controllers, the loop it keeps bounded,
its trace columns, its seeds and its bad settings."""

from typing import Literal

import numpy as np
import pytest
from numba import njit

from bilateral import load_scenario, simulate, simulate_batch
from bilateral.channels import Channel, ChannelSpec, register_channel
from bilateral.channels.tdpa import COLUMNS
from bilateral.cli.main import main
from bilateral.compare.scenarios import with_controller
from bilateral.errors import ParameterError, ScenarioError
from bilateral.trace_layout import N_COLUMNS, column_names

DT = 0.001
# A force-reflecting position-force loop against a stiff, damped environment (alpha_s = 20 in
# f_e = alpha_s (xd_s + x_s)), force gain k_f = 5, over a link whose delay swings 50 +- 30 ms
# (period 2 s) with 20 % independent loss, both ways. Measured: over the plain network
# channel the loop diverges at t = 2.66 s; over TDPA it stays within 8 cm of home for 10 s.
LINK = {"simulation.duration": 6.0, "channel.delay": 0.05, "channel.profile": "sine",
        "channel.amplitude": 0.03, "channel.period": 2.0, "channel.loss": "bernoulli",
        "channel.loss_probability": 0.2, "controllers.position_force.k_f": 5.0,
        "interaction.alpha_s": 20.0}


def run(kind="tdpa", **over):
    return simulate(with_controller("paper-fig4", "position-force",
                                    overrides={**LINK, "channel.kind": kind, **over}))


@pytest.fixture(scope="module")
def protected():
    return run()


@pytest.fixture(scope="module")
def observed_only():
    return run(**{"channel.passivity_controller": False})


def one_sample(trace, side):
    """The energy [J] that crosses the port in the tick of each row before the controller
    acts: dt |P| with the power before the controller (the logged power is after it, and the
    controller's dissipation of the tick is the difference)."""
    diss = np.diff(trace[f"dissipated_{side}"], axis=0, prepend=0.0)
    sign = -1.0 if side == "m" else 1.0   # the master's controller raises F_m . xd_m
    return np.abs(DT * trace[f"port_power_{side}"] + sign * diss)


def test_the_unprotected_loop_diverges_and_tdpa_keeps_it_bounded(protected, observed_only):
    plain = run("network")
    assert plain.status == "diverged" and plain.t_fail < 3.0, (plain.status, plain.t_fail)
    # observers alone change nothing of the energy balance: the same loop breaks
    assert observed_only.status == "diverged", observed_only.status
    assert protected.status == "ok", protected.cause
    assert np.abs(protected["xm"]).max() < 0.1   # m (rad on the third axis)
    assert np.abs(protected["xs"] - protected["xm"]).max() < 0.1


def test_the_observed_energy_goes_below_zero_by_one_sample_at_most(protected, observed_only):
    for side in "ms":
        w = protected[f"observed_{side}"]
        # before the controller acts the observer may dip by the energy of that one tick;
        # 1e-15 J: rounding of sums of about 1e-2 J
        assert np.all(w >= -one_sample(protected, side) - 1e-15), side
        assert w.min() < 0   # the controller did have to act
    # without the controller the observers run into deficit, far beyond one tick's energy:
    # the same inequality fails
    for side in "ms":
        w = observed_only[f"observed_{side}"]
        assert np.any(w < -10 * one_sample(observed_only, side) - 1e-15), side


def test_the_controller_dissipates_exactly_the_deficit(protected):
    for side, flow in (("m", protected["vm"]), ("s", protected["fe"])):
        w = protected[f"observed_{side}"]
        step = np.diff(protected[f"dissipated_{side}"], axis=0, prepend=0.0)
        acts = flow != 0.0   # a port with zero flow (or force) has nothing to act on
        expect = np.where(acts & (w < 0), -w, 0.0)
        np.testing.assert_allclose(step, expect, rtol=1e-9, atol=1e-18)


def test_the_channel_creates_no_energy_with_the_controller(protected, observed_only):
    # energy in at the master minus energy out at the slave, per axis; with the controllers it
    # is the sum of the two observers (at the newest counters) and never negative
    stored = protected["port_energy_m"] - protected["port_energy_s"]
    scale = np.abs(protected["port_energy_m"]).max()
    assert stored.min() >= -1e-12 * scale
    leak = observed_only["port_energy_m"] - observed_only["port_energy_s"]
    assert leak.min() < -0.01   # J: without them the link hands out energy it never got


def test_the_port_energies_integrate_the_port_powers(protected):
    for side in "ms":
        e = protected[f"port_energy_{side}"]
        np.testing.assert_allclose(e, DT * np.cumsum(protected[f"port_power_{side}"], axis=0),
                                   atol=1e-12 * np.abs(e).max())


def test_the_trace_names_the_layer_columns(protected):
    names = [f"{g}_{i}" for g, w, _ in COLUMNS for i in range(w)]
    assert protected.columns == column_names() + names
    assert protected.data.shape[1] == N_COLUMNS + 24
    assert protected["observed_s"].shape == (protected.n_rows, 3)


def test_the_ideal_channel_keeps_its_columns():
    trace = simulate(load_scenario("paper-fig4", {"simulation.duration": 0.05}))
    assert trace.columns == column_names() and trace.data.shape[1] == N_COLUMNS


def _seeded(seed):
    over = {**LINK, "simulation.duration": 1.0, "channel.kind": "tdpa"}
    return with_controller("paper-fig4", "position-force", overrides={**over, "seed": seed})


def test_the_same_seed_gives_the_same_bits():
    a, b = _seeded(3), _seeded(4)
    one, again = simulate(a), simulate(a)
    assert np.array_equal(one.data, again.data)
    assert not np.array_equal(one.data, simulate(b).data)


# slow: the batch kernel of position-force over this channel is one only this check compiles
# (10 s or more cold); the default suite checks a batch's own streams over the network
# channel (tests/channels/test_network_loop.py)
@pytest.mark.slow
def test_a_batch_gives_each_seeded_run_its_own_stream():
    a, b = _seeded(3), _seeded(4)
    one, other = simulate(a), simulate(b)
    batch = simulate_batch([a, b, load_scenario("paper-fig4", {"simulation.duration": 1.0})],
                           workers=2)
    assert np.array_equal(batch[0].data, one.data) and np.array_equal(batch[1].data, other.data)
    assert batch[0].columns == one.columns
    # a run of another channel in the same batch keeps its own columns and bits
    assert batch[2].columns == column_names()
    alone = simulate(load_scenario("paper-fig4", {"simulation.duration": 1.0}))
    assert np.array_equal(batch[2].data, alone.data)


BAD = [
    (["channel.drift_gain=-1"], ["channel.drift_gain", ">= 0", "-1"]),
    (["channel.drift_gain=nan"], ["channel.drift_gain", "finite"]),
    (["channel.passivity_controller=maybe"], ["channel.passivity_controller", "bool"]),
    (["channel.loss=bernoulli", "channel.loss_probability=1.5"],
     ["channel.loss_probability", "[0, 1]", "1.5"]),
    (["channel.slave_to_master.delay=-0.01"], ["channel.slave_to_master.delay", ">= 0"]),
    (["channel.packet_rate=300"], ["channel.packet_rate", "divides the control rate"]),
    (["channel.drift_gian=1"], ["channel.drift_gian", "did you mean"]),
]


@pytest.mark.parametrize("overrides, words", BAD, ids=[b[0][-1] for b in BAD])
def test_a_bad_setting_is_one_line_with_status_2(overrides, words, tmp_path, capsys):
    args = ["run", "lossy-link", "--out", str(tmp_path / "out"), "--no-figures",
            "--set", "channel.kind=tdpa"]
    for o in overrides:
        args += ["--set", o]
    status = main(args)
    err = capsys.readouterr().err
    assert status == 2, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    for word in words:
        assert word in err, (word, err)


def test_the_api_raises_the_same_line():
    with pytest.raises(ScenarioError, match=r"channel\.drift_gain: .*expected a finite value "
                                            r">= 0, got -2"):
        load_scenario("lossy-link", {"channel.kind": "tdpa", "channel.drift_gain": -2.0})


def test_chain_arms_refuse_the_layer():
    s = load_scenario("puma560-fig4", {"channel.kind": "tdpa", "simulation.duration": 0.01})
    with pytest.raises(ParameterError, match=r"channel\.kind: 'tdpa' exchanges state between "
                                             r"the sides .* expected a channel without it"):
        simulate(s)


@njit
def _send(k, buf, cs, packet, ip, fp):
    buf[0, 0] = packet[0]


@njit
def _receive(k, buf, cs, ip, fp):
    return 0


@njit
def _end(k, buf_sm, ip_sm, buf_ms):
    return None


class _Spec(ChannelSpec):
    kind: Literal["test-end"] = "test-end"


def test_an_end_tick_kernel_and_columns_are_checked_at_registration():
    fields = dict(name="test-end", summary="s", spec=_Spec, build=lambda spec, sim: None,
                  send=_send, receive=_receive)
    with pytest.raises(ParameterError, match=r"channel 'test-end': end_tick takes \(k, buf_sm, "
                                             r"ip_sm, buf_ms\); expected 8 parameters"):
        register_channel(Channel(**fields, end_tick=_end))
    with pytest.raises(ParameterError, match="channel 'test-end': columns need an end_tick"):
        register_channel(Channel(**fields, columns=(("e", 1, "energy [J]"),)))


def test_chain_arms_refuse_a_channel_that_decodes():
    # the wave channel decodes with the receiving side's measurements, which the loop of
    # chain arms does not pass: refused rather than run without the transform (it is refused
    # for its end-of-tick energy exchange first; without that, for its decode)
    import dataclasses

    from bilateral.channels import CHANNELS

    s = load_scenario("puma560-fig4", {"channel.kind": "wave", "channel.delay": 0.005,
                                       "simulation.duration": 0.01})
    with pytest.raises(ParameterError, match=r"^channel\.kind: 'wave' exchanges state"):
        simulate(s)
    wave = CHANNELS.get("wave")
    register_channel(dataclasses.replace(wave, end_tick=None, columns=()), replace=True)
    with pytest.raises(ParameterError, match=r"^channel\.kind: 'wave' decodes what each side "
                                             r"receives .* expected a channel without it"):
        simulate(s)
