"""The energy columns of the wave channel's trace: the kernel's own bookkeeping against the
independent numpy replay of the transform (:func:`bilateral.channels.wave.wave_energy`)."""

import numpy as np

from bilateral import load_scenario, simulate
from bilateral.trace_layout import column_names


def test_wave_columns_are_the_replayed_port_powers_and_energy():
    s = load_scenario("wave-link", {"simulation.duration": 2.0, "simulation.log_every": 1})
    trace = simulate(s)
    assert trace.columns[:len(column_names())] == column_names()
    assert trace.groups[-4:] == ("port_power_m", "port_power_s", "port_energy_m",
                                 "port_energy_s")
    from bilateral.channels.wave import wave_energy

    ref = wave_energy(trace)
    pm, ps = trace["port_power_m"].sum(axis=1), trace["port_power_s"].sum(axis=1)
    scale = np.abs(ref.power_master).max()
    # the same products summed in another order: a few rounding errors of the largest power
    np.testing.assert_allclose(pm, ref.power_master, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(ps, ref.power_slave, rtol=0, atol=1e-12 * scale)
    stored = (trace["port_energy_m"] - trace["port_energy_s"]).sum(axis=1)
    passed = np.abs(ref.energy).max()
    np.testing.assert_allclose(stored, ref.energy, rtol=0, atol=1e-12 * passed)
    assert stored.min() >= -1e-12 * passed   # a passive channel: never negative


def test_decimated_wave_trace_keeps_the_columns_of_its_rows():
    full = simulate(load_scenario("wave-link", {"simulation.duration": 0.5}))
    every5 = simulate(load_scenario("wave-link", {"simulation.duration": 0.5,
                                                  "simulation.log_every": 5}))
    assert np.array_equal(every5["port_energy_m"], full["port_energy_m"][::5])
