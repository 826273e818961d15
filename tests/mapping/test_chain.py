"""Workspace scaling and the clutch on the dimension-generic loop: the haptic3 stylus driving
the PUMA 560's wrist centre (``haptic3-puma560``, ``haptic3-puma560-scaled``)."""

from __future__ import annotations

import numpy as np
import pytest

import bilateral
from bilateral.cli.main import main
from bilateral.errors import ParameterError
from bilateral.mapping.replay import mapped_reference

SHORT = {"simulation.duration": 2.0}


# compiles a loop of its own (minutes cold on 2 cores); CI runs it with the slow checks
@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
def test_an_identity_mapping_through_the_wrapper_is_bit_identical_on_chain_arms():
    base = bilateral.load_scenario("haptic3-puma560", SHORT)
    wrapped = base.replace(**{"mapping.clutch": [[50.0, 60.0]]})
    assert np.array_equal(bilateral.simulate(base).data, bilateral.simulate(wrapped).data)


# slow, as the next: the mapped chain loop is their own (minutes cold on 2 cores); the
# default suite checks the mapping on the planar loop (tests/mapping/test_planar.py)
@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
def test_workspace_scale_three_on_the_puma():
    # the proposed slave on the PUMA's wrist centre (gains of paper-fig4, k_g = 2 m/s^2), in
    # free space (alpha_s = 0: no environment force to deflect its impedance): its sliding band
    # K_g dt = 2 mm/s through the target impedance bounds the error by 0.089 s * 2 mm/s =
    # 0.18 mm (tests/mapping/test_planar.py: the same impedance); the exact models compensate
    # gravity; the run starts on the reference (both homes)
    sc = bilateral.load_scenario("haptic3-puma560", {**SHORT, "mapping.position_scale": 3.0,
                                                     "mapping.force_scale": 1.0 / 3.0,
                                                     "interaction.alpha_s": 0.0})
    tr = bilateral.simulate(sc)
    assert tr.status == "ok", tr.cause
    e = tr.xs - 3.0 * tr.xm
    assert np.abs(e).max() < 0.089 * 2.0 * 1e-3
    assert np.abs(tr.xm).max() > 0.01            # the stylus moved a centimetre or more
    ref = mapped_reference(tr)
    assert np.array_equal(ref.x_ref, 3.0 * tr.xm)


@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
def test_the_chain_master_is_given_the_scaled_force():
    # the proposed master (gravity compensated by its exact model) renders
    # M_dm a_m = f_h - s_f f_e - B_dm xd_m - K_dm (x_m - x_s / s_p), to rounding
    sc = bilateral.load_scenario("haptic3-puma560", {**SHORT, "mapping.position_scale": 3.0,
                                                     "mapping.force_scale": 0.2})
    tr = bilateral.simulate(sc)
    m = sc.controllers.master
    lhs = m.M_d * tr.am
    rhs = tr.fh - 0.2 * tr.fe - m.B_d * tr.vm - m.K_d * (tr.xm - tr.xs / 3.0)
    assert np.abs(tr.fe).max() > 0.01
    assert np.abs(lhs - rhs).max() < 1e-12


@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
def test_the_scaled_builtin_reindexes_with_the_clutch():
    sc = bilateral.load_scenario("haptic3-puma560-scaled")
    tr = bilateral.simulate(sc)
    assert tr.status == "ok", tr.cause
    ref = mapped_reference(tr)
    eng = ref.engaged
    k0 = int(np.flatnonzero(eng)[0])
    k1 = int(np.flatnonzero(eng)[-1]) + 1
    # engaged: the stylus travels back while the wrist centre holds (within its tracking error
    # at engagement and its sliding band, 0.18 mm)
    travel = np.abs(tr.xm[k1] - tr.xm[k0]).max()
    held = np.abs(tr.xs[eng] - tr.xs[k0]).max()
    e0 = np.abs(tr.xs[k0] - ref.x_ref[k0]).max()
    assert travel > 0.01
    assert held <= e0 + 0.089 * 2.0 * 1e-3
    # before the clutch and after the release the slave tracks its (re-indexed) reference
    # within one bound: its error is the soft environment's force through the slave's
    # impedance, |f_e| / K_ds = 0.05 N / 20 N/m = 2.5 mm at most; it ends 2 x 3 x 3 cm out
    # while the stylus is 3 cm
    before = np.abs(tr.xs[:k0] - ref.x_ref[:k0]).max()
    assert before < 2.5e-3
    assert np.abs(tr.xs[k1:] - ref.x_ref[k1:]).max() < 2.5e-3
    assert tr.xm[-1, 0] == pytest.approx(0.03, abs=1e-3)
    assert tr.xs[-1, 0] == pytest.approx(0.18, abs=5e-3)


def test_chain_vectors_of_the_wrong_length_are_named(tmp_path, capsys):
    sc = bilateral.load_scenario("haptic3-puma560", {"mapping.position_scale": [1.0, 2.0]})
    with pytest.raises(ParameterError, match=r"mapping\.position_scale: expected a number or a "
                                             r"list of 3"):
        bilateral.simulate(sc)
    status = main(["run", "haptic3-puma560", "--out", str(tmp_path / "o"), "--no-figures",
                   "--set", "simulation.duration=0.01",
                   "--set", "mapping.slave_origin=[0, 0, 0, 0, 0, 0]"])
    err = capsys.readouterr().err
    assert status == 2 and len(err.strip().splitlines()) == 1
    assert "mapping.slave_origin" in err and "list of 3" in err


@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
@pytest.mark.parametrize("kind", ["proposed", "model-based", "position-position"])
def test_every_chain_pair_settles_on_the_scaled_reference(kind):
    # the scaled built-in without its clutch, in free space: after the last reach and its
    # dwell the stylus is at rest 3 cm out and every pair settles the wrist centre 9 cm out.
    # Tolerance 1 mm: the P-P slave's gravity-compensated settling leaves less (measured)
    from bilateral.compare import with_controller

    sc = bilateral.load_scenario("haptic3-puma560-scaled", {
        "mapping.clutch": [], "interaction.alpha_s": 0.0,
        "operator.targets": [[0.03, 0.0, 0.0]], "simulation.duration": 4.0})
    tr = bilateral.simulate(with_controller(sc, kind))
    assert tr.status == "ok", tr.cause
    end = tr.t > 3.8
    assert np.abs(tr.xs[end] - 3.0 * tr.xm[end]).max() < 1e-3
    assert tr.xs[-1, 0] == pytest.approx(0.09, abs=2e-3)


@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
def test_the_scaled_builtin_runs_from_the_cli(tmp_path, capsys):
    status = main(["run", "haptic3-puma560-scaled", "--out", str(tmp_path / "r")])
    out = capsys.readouterr().out
    assert status == 0, out
    assert "haptic3-puma560-scaled: ok" in out
    assert (tmp_path / "r" / "metrics.json").is_file()
    assert "[mapping]" in (tmp_path / "r" / "scenario.toml").read_text()
