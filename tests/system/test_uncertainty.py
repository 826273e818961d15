"""Uncertainty: the true plants differ from the nominal model the controllers know."""

import numpy as np
import pytest

from bilateral import ScenarioError, load_scenario
from bilateral.simulate import build_arm


def test_scalar_mass_error_scales_every_link():
    s = load_scenario("paper-fig4", {"slave.mass_error": 0.3})
    arms = build_arm(s.slave)
    np.testing.assert_allclose(arms.true.masses, 1.3 * np.array(arms.nominal.masses), rtol=1e-15)
    # the base parameters are linear in the masses for a fixed geometry
    np.testing.assert_allclose(arms.true.theta, 1.3 * arms.nominal.theta, rtol=1e-14)


def test_per_link_mass_error():
    s = load_scenario("paper-fig4", {"master.mass_error": [0.3, -0.3, 0.1]})
    arms = build_arm(s.master)
    np.testing.assert_allclose(arms.true.masses, [1.3, 0.7, 1.1], rtol=1e-15)
    assert arms.nominal.masses == (1.0, 1.0, 1.0)


def test_true_masses_replace_the_error():
    s = load_scenario("paper-fig4", {"master.true_masses": [2, 2, 2], "master.mass_error": 0.0})
    assert build_arm(s.master).true.masses == (2.0, 2.0, 2.0)
    # given with a mass_error, one of the two would be ignored: refused (docs/cli.md)
    with pytest.raises(ScenarioError, match=r"^master\.true_masses: given together with "
                                            r"mass_error = 0\.5"):
        load_scenario("paper-fig4", {"master.true_masses": [2, 2, 2], "master.mass_error": 0.5})


@pytest.mark.parametrize("bad", [-1.0, [0.1, -1.2, 0.0], [0.1, 0.2]])
def test_bad_mass_error(bad):
    with pytest.raises(ScenarioError, match=r"^master\.mass_error: expected"):
        load_scenario("paper-fig4", {"master.mass_error": bad})
