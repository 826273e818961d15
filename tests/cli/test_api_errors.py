"""The Python API raises the same one-line errors as the CLI prints, as exceptions from
``bilateral.errors``, and a diverged run can raise with its partial trace."""

import numpy as np
import pytest

from bilateral import ScenarioError, SimulationDiverged, load_scenario, simulate

from .test_bad_input import CASES, GOOD


@pytest.mark.parametrize("case, toml, overrides, words", CASES, ids=[c[0] for c in CASES])
def test_load_scenario_raises_the_same_message(case, toml, overrides, words, tmp_path):
    target = GOOD
    if toml is not None:
        target = tmp_path / "bad.toml"
        target.write_text(toml)
    with pytest.raises(ScenarioError) as info:
        load_scenario(target, overrides)
    message = str(info.value)
    assert isinstance(info.value, ValueError)
    assert "\n" not in message
    for word in words:
        assert word in message


def test_divergence_raises_with_the_partial_trace():
    s = load_scenario("paper-fig7", {"interaction.alpha_s": -4.0})
    with pytest.raises(SimulationDiverged, match=r"diverged at t = 2\.06\d* s: the slave arm "
                                                 r"reached its singularity.*last good state") as info:
        simulate(s, raise_on_divergence=True)
    exc = info.value
    assert exc.trace.status == "diverged" and exc.time == pytest.approx(2.061)
    assert exc.trace.n_rows == 2061 and np.all(np.isfinite(exc.trace.data))
    assert "singularity" in exc.cause
