"""The channel: a constant delay shifts what each side receives by a whole number of ticks."""

import numpy as np
import pytest

from bilateral import load_scenario, simulate

BASE = {"master.mass_error": 0.0, "slave.mass_error": 0.0, "controllers.master.adaptation": "off",
        "controllers.slave.switching": "saturation", "controllers.slave.phi": 0.01,
        "simulation.duration": 5.0, "interaction.alpha_s": 0.0}  # free motion: f_e = 0


# slow: exact models with the adaptation off and the boundary layer over a delay is a loop
# that only this check compiles; the default suite runs the delay channel in
# tests/channels/test_network_loop.py and tests/perf/test_equivalence.py
@pytest.mark.slow
def test_slave_tracks_the_delayed_master():
    d = 50  # ticks: 50 ms one way
    tr = simulate(load_scenario("paper-fig4", {**BASE, "channel.kind": "delay",
                                               "channel.delay": d * 1e-3}))
    assert tr.status == "ok"
    xs, xm = tr["xs"], tr["xm"]
    against_now = np.sqrt(np.mean((xs[d:] - xm[d:]) ** 2))
    against_delayed = np.sqrt(np.mean((xs[d:] - xm[:-d]) ** 2))
    # The slave's surface is built on x_m(t - 50 ms); the master moves ~0.1 m at 1 rad/s, so
    # lagging it by 50 ms is an error of ~5e-3 m, while tracking the delayed signal leaves only
    # the zero-order-hold error (measured 2e-6 m against 2.8e-3 m, with exact models
    # and f_e = 0, where eq. (6) makes e_s decay to zero).
    assert against_delayed < 0.01 * against_now
