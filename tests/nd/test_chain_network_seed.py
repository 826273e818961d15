"""A network channel between chain arms draws its packets from the scenario's seed, as it does
between the planar arms: the same seed gives the same bits, another seed another run, and each
run of a batch its own stream."""

import numpy as np
import pytest

from bilateral import load_scenario, simulate, simulate_batch
from bilateral.loop.nd.packing import pack_nd

# compiles the chain loop with a network channel (minutes cold on a loaded 2-core machine)
pytestmark = [pytest.mark.slow, pytest.mark.timeout(1200)]

# a lossy, jittered link: with 20 % loss and 5 ms jitter two seeds cannot draw the same
# schedule over 500 packets
LOSSY = {"simulation.duration": 0.5, "channel.kind": "network", "channel.delay": 0.01,
         "channel.jitter": "normal", "channel.jitter_scale": 0.005,
         "channel.loss": "bernoulli", "channel.loss_probability": 0.2}


def _scenario(seed):
    return load_scenario("mass-damper-pp", {**LOSSY, "seed": seed})


def test_the_chain_loop_runs_the_1dof_pair():
    assert pack_nd(_scenario(1)).dims.d == 1


def test_same_seed_same_bits_other_seed_other_run_on_chain_arms():
    a, b, c = simulate(_scenario(11)), simulate(_scenario(11)), simulate(_scenario(12))
    assert a.status == "ok" and np.array_equal(a.data, b.data)
    assert not np.array_equal(a.data, c.data)


def test_each_run_of_a_chain_batch_has_its_own_stream():
    runs = [_scenario(s) for s in (1, 2, 1)]
    traces = simulate_batch(runs, workers=2)
    for run, trace in zip(runs, traces):
        assert np.array_equal(trace.data, simulate(run).data)
    assert np.array_equal(traces[0].data, traces[2].data)
    assert not np.array_equal(traces[0].data, traces[1].data)
