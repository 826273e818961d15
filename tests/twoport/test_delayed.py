"""The loop with its delays out of the state (``z^-d`` factors) against the shift-register
models of ``assemble``, and the sparse eigenvalue routes against the dense ones."""

import control
import numpy as np
import pytest

from bilateral.compare.scenarios import with_controller
from bilateral.errors import ParameterError
from bilateral.scenario import load_scenario
from bilateral.twoport import analyze
from bilateral.twoport.delay_free import delayed_loop
from bilateral.twoport.delayed import DelayedLTI, largest_eigenvalues, spectral_radius
from bilateral.twoport.linearise import assemble, linearise, linearise_core
from bilateral.twoport.ports import sparse_unstable_port_poles, unstable_port_poles
from bilateral.twoport.wave_channel import reduced_decoders, wave_decoders

W = np.logspace(-1, 3, 40)

# the wave link with a 2 Hz filter on the incoming waves, where the 100 ms loop is unstable
TWO_HZ = {"channel.filter_cutoff": 2.0}


def _assert_the_simulated_two_hz_link_grows_as_predicted():
    # the simulator: it stops on a limit, and the tracking error's envelope grows at about
    # the predicted rate, ln(1.000595) / 1 ms = 0.595 /s; the second pair (0.523 /s) beats
    # with it and the operator's drive masks the start, so within 0.3 to 0.7 /s (measured 0.47)
    from bilateral.simulate import simulate

    tr = simulate(load_scenario("wave-link", TWO_HZ))
    assert tr.status == "diverged"
    e = tr["xs"][:, 0] - tr["xm"][:, 0]
    starts = np.arange(8.0, 16.0, 0.5)
    env = [np.log(np.max(np.abs(e[(tr.t >= a) & (tr.t < a + 0.5)]))) for a in starts]
    assert 0.3 < np.polyfit(starts, env, 1)[0] < 0.7


def _echo(g, lag):
    # y = w + g r, p = y, r = z^-L p: y = w / (1 - g z^-L); poles z^L = g, |z| = g^(1/L)
    free = control.ss(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((2, 0)),
                      [[1.0, g], [1.0, g]], 1e-3, inputs=["w", "r"], outputs=["y", "p"])
    return DelayedLTI(free, 1, 1, (lag,))


def test_an_echo_in_closed_form():
    sys = _echo(0.9, 50)
    z = np.exp(1j * W * 1e-3)
    np.testing.assert_allclose(sys.response(z)[:, 0, 0], 1.0 / (1.0 - 0.9 * z ** -50),
                               rtol=1e-12)
    A = sys.companion()[0]
    assert A.shape == (50, 50) and sys.nstates == 50
    # the 50 roots of z^50 = 0.9 all have |z| = 0.9^(1/50): a crowded circle, the hard case
    for method in ("dense", "sparse"):
        assert spectral_radius(A, method) == pytest.approx(0.9 ** (1 / 50), rel=1e-12)
    np.testing.assert_allclose(np.ravel(sys.statespace()(z[:5])), 1.0 / (1.0 - 0.9 * z[:5] ** -50),
                               rtol=1e-9)


def test_bad_delays_and_methods_are_refused():
    free = _echo(0.5, 3).free
    with pytest.raises(ParameterError, match="lags: expected one per delayed signal"):
        DelayedLTI(free, 1, 1, (3, 4))
    with pytest.raises(ParameterError, match="lags: expected whole numbers of ticks >= 1"):
        DelayedLTI(free, 1, 1, (0,))
    with pytest.raises(ParameterError, match="method: expected 'auto', 'dense' or 'sparse'"):
        largest_eigenvalues(np.eye(3), 1, "qr")


@pytest.fixture(scope="module")
def pp_core():
    return linearise_core(with_controller("paper-fig5", "position-position"))


@pytest.fixture(scope="module")
def wave_core():
    return linearise_core(load_scenario("wave-link", {"channel.delay": 0.004}))


def _same_response(core, delays, terminated):
    # the two models are built from the same Jacobians; they differ in how a delay is
    # realised (z^-d against d shift-register states) and in the order of the sums, so they
    # agree to rounding: 1e-9 of each entry's largest magnitude over the band leaves that
    # margin (measured: 4e-12)
    z = np.exp(1j * W * core.dt)
    full = assemble(core, *delays, terminated)
    ref = np.moveaxis(np.asarray(full(z)), -1, 0)
    new = delayed_loop(core, *delays, terminated)
    got = new.response(z)
    scale = np.max(np.abs(ref), axis=0, keepdims=True)
    assert np.all(np.abs(got - ref) <= 1e-9 * np.maximum(scale, 1e-300))
    # the eigenvalues: the companion's nonzero ones are the shift-register model's
    rho_full = np.max(np.abs(np.linalg.eigvals(full.A)))
    assert spectral_radius(new.companion()[0], "dense") == pytest.approx(rho_full, abs=1e-12)
    return full, new


@pytest.mark.parametrize("delays", [(0, 0), (3, 5), (0, 4), (7, 0)])
@pytest.mark.parametrize("terminated", [False, True])
def test_delay_free_equals_the_shift_registers(pp_core, delays, terminated):
    full, new = _same_response(pp_core, delays, terminated)
    assert new.free.nstates == full.nstates - 6 * delays[1] - 9 * delays[0]
    assert new.nstates == full.nstates


@pytest.mark.parametrize("terminated", [False, True])
def test_delay_free_over_waves(wave_core, terminated):
    # the decoders' round-trip history (2 n ticks each side) leaves the state too: the
    # replayed wave, delayed 2 n - 1 ticks
    full, new = _same_response(wave_core, (4, 4), terminated)
    assert new.free.nstates == full.nstates - 15 * 4 - 2 * 3 * 2 * 4
    assert "wave_past_m[0]" in new.free.input_labels


def test_the_reduced_wave_decoder_is_the_full_one():
    sc = load_scenario("wave-link", {"channel.delay": 0.01})
    full, red = wave_decoders(sc), reduced_decoders(sc)
    assert red[2] == full[2] == 10
    z = np.exp(1j * W * sc.simulation.dt)
    for f, r in zip(full[:2], red[:2]):
        assert r.lag == 19
        w9 = r.width + 9
        for zi in z[::5]:
            Gf = f.C @ np.linalg.solve(zi * np.eye(f.A.shape[0]) - f.A, f.B) + f.D
            # past = z^-lag (replayed filter, state 3:6): close that loop on the reduced one
            Ar = r.A + r.B[:, w9:] @ np.eye(9)[3:6] * zi ** -r.lag
            Cr = r.C + r.D[:, w9:] @ np.eye(9)[3:6] * zi ** -r.lag
            Gr = Cr @ np.linalg.solve(zi * np.eye(9) - Ar, r.B[:, :w9]) + r.D[:, :w9]
            np.testing.assert_allclose(Gr, Gf, rtol=1e-9, atol=1e-9 * np.max(np.abs(Gf)))


def test_delay_free_refuses_bad_delays(pp_core, wave_core):
    with pytest.raises(ParameterError, match="delay_ms: expected a whole number of ticks"):
        delayed_loop(pp_core, 1.5, 0, False)
    with pytest.raises(ParameterError, match="the wave channel has one delay >= 1 tick"):
        delayed_loop(wave_core, 3, 4, False)


@pytest.mark.parametrize("kd, delay, n_bad", [(3000.0, 0.002, 3), (10.0, 0.002, 0)])
def test_sparse_port_poles_equal_the_dense_pencil(kd, delay, n_bad):
    # kd = 3000: the slave's sampled PD servo alternates and grows (a real pole < -1 on each
    # axis, test_ports.py); the default kd: only the common position z = 1, which H cancels
    sc = with_controller("paper-fig5", "position-position", overrides=[
        f"controllers.position_position.kd={kd}", "channel.kind=delay",
        f"channel.delay={delay}"])
    lin = linearise(sc)
    dense = np.sort_complex(unstable_port_poles(lin.two_port))
    sparse = np.sort_complex(sparse_unstable_port_poles(lin.free_two_port))
    assert dense.size == sparse.size == n_bad
    np.testing.assert_allclose(sparse, dense, rtol=1e-9)


def test_a_long_wave_link_without_the_big_model():
    # 30 ms over waves: 843 states with the delays as registers, 39 without; past the dense
    # limit (600), so the spectral radius comes from ARPACK and no dense model is built
    sc = load_scenario("wave-link", {"channel.delay": 0.03})
    an = analyze(sc, w=np.logspace(0, 2, 6))
    assert an.linear.free_two_port.free.nstates == 39 and an.linear.free_two_port.nstates == 843
    rho = an.linear.spectral_radius()
    an.verdicts()
    assert "two_port" not in vars(an.linear) and "closed_loop" not in vars(an.linear)
    dense = np.max(np.abs(np.linalg.eigvals(an.linear.closed_loop.A)))
    assert rho == pytest.approx(dense, abs=1e-12)
    _assert_the_simulated_two_hz_link_grows_as_predicted()


@pytest.mark.slow
def test_wave_link_at_its_own_delay():
    # 100 ms: 2,733 states as registers (the analysis took more than 17 minutes on them).
    # With a 2 Hz filter on the waves (the scenario has 1 Hz) the loop
    # is unstable: a pair of modes at 22.7 rad/s with |z| = 1.000595 per tick, a
    # growth of 0.595 /s; the simulator diverges at 17.5 s (a joint-speed limit), its
    # envelope growing about 0.47 /s from 8 to 16 s under the operator's drive
    an = analyze(load_scenario("wave-link", TWO_HZ), w=np.logspace(-1, 3, 50))
    rho = an.linear.spectral_radius()
    assert rho == pytest.approx(1.0005953496912, abs=1e-10)
    assert an.unstable_port_poles().size == 0
    dense = np.max(np.abs(np.linalg.eigvals(an.linear.closed_loop.A)))
    assert rho == pytest.approx(dense, abs=1e-12)
    _assert_the_simulated_two_hz_link_grows_as_predicted()


@pytest.mark.slow
def test_cli_on_wave_link_at_its_own_delay(tmp_path, capsys):
    # the command that had been stopped after 17 minutes (measured now: 13.5 s with figures)
    import json

    from bilateral.cli.main import main

    out = tmp_path / "wl"
    assert main(["analyze", "wave-link", "--points", "40", "--no-figures", "--out",
                 str(out)]) == 0
    data = json.loads((out / "analysis.json").read_text())
    assert data["states"] == {"two_port": 2733, "closed_loop": 2733,
                              "delay_free_two_port": 39, "delay_free_closed_loop": 39}
    # the scenario as shipped (1 Hz filter) is stable: its slowest mode decays at 4.7e-3 /s
    assert data["closed_loop_spectral_radius"] == pytest.approx(0.9999953417998, abs=1e-10)
    assert "spectral radius 0.999995" in capsys.readouterr().out
