"""Traces shared by the export tests: short simulated runs (with the storage columns a run
folder's trace carries) and a synthetic trace over columns of no fixed layout."""

import numpy as np
import pytest

from bilateral import Trace, load_scenario, simulate
from bilateral.run_outputs import trace_with_extras


@pytest.fixture(scope="session")
def run_trace():
    """paper-fig4, 0.2 s: 200 rows of the full layout plus V, V_s."""
    return trace_with_extras(simulate(load_scenario("paper-fig4", {"simulation.duration": 0.2})))


@pytest.fixture(scope="session")
def diverged_trace():
    """paper-fig7 with a strongly non-passive environment: diverges, partial rows kept."""
    tr = simulate(load_scenario("paper-fig7", {"interaction.alpha_s": -4.0}))
    assert tr.status == "diverged"
    return trace_with_extras(tr)


SPECIAL = np.array([0.0, -0.0, np.inf, -np.inf, np.nan, 5e-324, -5e-324, 2.2250738585072014e-308,
                    1.7976931348623157e308, -1.7976931348623157e308, 0.1, 1 / 3, np.pi, 1e-300])


@pytest.fixture()
def synthetic_trace():
    """Columns of an imagined 7-DOF layout and extra scalar columns; every special float."""
    rng = np.random.default_rng(7)
    columns = ["t"] + [f"qm_{i}" for i in range(7)] + ["V", "V_s", "w_0"]
    n = 40
    scale = 10.0 ** rng.integers(-300, 300, (n, len(columns)))  # every exponent range
    data = rng.standard_normal((n, len(columns))) * scale
    data[:, 0] = np.arange(n) * 1e-3
    data[:len(SPECIAL), 3] = SPECIAL
    data[:len(SPECIAL), -1] = SPECIAL[::-1]
    return Trace(data=data, status="diverged", cause="joint speed limit exceeded: |qd| > 50",
                 t_fail=0.0395, last_state=np.linspace(-1, 1, 12), wall_time_s=0.125,
                 columns=columns)


def bits(a) -> np.ndarray:
    """The IEEE-754 bit patterns of a float64 array: equal bits, not just equal values."""
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)
