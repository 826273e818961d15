"""The built-in paper scenarios: they run, the slave tracks, errors stay bounded, and the
adaptation laws do what the report says."""

import numpy as np
import pytest

from bilateral import builtin_names, compute_metrics, load_scenario, simulate
from bilateral.adaptation_study import master_impedance_error

PAPER = ["paper-fig4", "paper-fig5", "paper-fig6", "paper-fig7"]


def test_builtins_are_listed():
    assert set(PAPER) <= set(builtin_names())


@pytest.mark.parametrize("name", PAPER)
def test_paper_scenario_runs_and_slave_tracks(name):
    tr = simulate(load_scenario(name))
    assert tr.status == "ok", tr.cause
    assert tr.n_rows == 20001  # 20,000 ticks and the state at the end
    m = compute_metrics(tr)
    amplitude = np.abs(tr["xm"]).max(axis=0)
    # "the slave tracks the master": RMS error under 5 % of the motion's amplitude per axis
    # (measured about 2.5 % for figs. 4-6 and 1.3 % for fig. 7)
    assert np.all(np.array(m["rms_position_error"]) < 0.05 * amplitude)
    e = np.linalg.norm(tr["xs"] - tr["xm"], axis=1)
    # bounded: the second half's peak error is no larger than the first half's
    assert e[10000:].max() <= e[:10000].max()


def test_non_passive_environment_strong_enough_diverges_and_says_so():
    tr = simulate(load_scenario("paper-fig7", {"interaction.alpha_s": -4.0}))
    assert tr.status == "diverged"
    assert "singularity" in tr.cause
    assert 0 < tr.t_fail < 20
    assert np.all(np.isfinite(tr.data))


def _impedance_error(law, **extra):
    s = load_scenario("paper-fig4", {"controllers.master.adaptation": law, **extra})
    return np.linalg.norm(master_impedance_error(simulate(s)))


def test_reference_adaptation_beats_no_adaptation_under_30_percent_uncertainty():
    off = _impedance_error("off")
    ref = _impedance_error("reference")
    # measured: off 0.0241 N, reference 0.0038 N (the feedback K_D does most of it)
    assert ref < 0.5 * off
    # the adaptation itself helps: frozen estimates leave a larger error than adapted ones,
    # at a faster adaptation rate (Gamma^-1 = 100)
    frozen = _impedance_error("reference", **{"controllers.master.gamma": 1e12})
    adapted = _impedance_error("reference", **{"controllers.master.gamma": 0.01})
    assert adapted < frozen


def test_printed_law_drifts():
    """What the printed law does: driven by r_m = xd_m + lambda x_m, which never vanishes under
    a sinusoidal operator, its estimates drift and the master's impedance error grows past that
    of no adaptation (measured 0.060 vs 0.024 N at gamma = 10, 1.20 N at gamma = 0.01)."""
    off = _impedance_error("off")
    assert _impedance_error("paper") > 1.5 * off
    assert _impedance_error("paper", **{"controllers.master.gamma": 0.01}) > 10 * off
