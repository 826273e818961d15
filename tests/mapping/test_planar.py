"""Position and force scaling and the clutch on the paper's planar loop.

The scenarios: the human-arm operator reaching in free space (``interaction.alpha_s = 0``: no
environment force, so the slave's error is the controllers' alone), the paper's controllers.
"""

from __future__ import annotations

import numpy as np
import pytest

import bilateral
from bilateral.compare import with_controller
from bilateral.mapping.replay import mapped_reference

FREE = {"environment": {"kind": "paper"}, "interaction.alpha_s": 0.0}
REACH = {"kind": "human-arm", "targets": [[0.04, 0.02]], "reach_time": 1.0, "dwell": 0.5}
THERE_AND_BACK = {"kind": "human-arm", "targets": [[0.03, 0.0], [0.0, 0.0], [0.03, 0.0]],
                  "reach_time": 1.0, "dwell": 0.5}
CLUTCH = [[1.4, 2.8]]   # engaged after the first reach's dwell, over the reach back home

# The slave of the proposed pair keeps its sliding variable S in a band of about K_g dt
# (docs/paper-notes.md: `sign` switching at 1 kHz) = 2 m/s^2 * 1 ms = 2 mm/s per axis. Its
# position error is S through the target impedance, e = s / (s^2 + (B_ds/M_ds) s + K_ds/M_ds)
# S (from S = ed + M_ds^-1 (B_ds e + K_ds int e) with f_e = 0), whose impulse response has an
# L1 norm of 2 max g(t) = 0.089 s for g = 1/(s^2 + 20 s + 20) (overdamped, roots -1.05 and
# -18.9: g peaks at 0.0445 s at t = 0.16 s). So |x_s - x_ref| <= 0.089 s * 2 mm/s = 0.18 mm.
SLAVE_BAND = 0.089 * 2.0 * 1e-3


def _free(operator, **overrides):
    return bilateral.load_scenario("contact-wall", {**FREE, "operator": operator, **overrides})


# slow: the delayed channel through the mapping is a loop that only this check compiles (20 s
# or more cold); the default suite runs the mapping wrapper in the checks below
@pytest.mark.slow
def test_an_identity_mapping_through_the_wrapper_is_bit_identical():
    # a clutch interval after the end of the run composes the channel with the mapping (unit
    # scales, zero origins) without ever engaging it: every number passes through unchanged
    base = bilateral.load_scenario("paper-fig4", {"simulation.duration": 1.0,
                                                  "channel.kind": "delay",
                                                  "channel.delay": 0.005})
    wrapped = base.replace(**{"mapping.clutch": [[50.0, 60.0]]})
    a, b = bilateral.simulate(base), bilateral.simulate(wrapped)
    assert np.array_equal(a.data, b.data)
    assert "mapping" not in base.resolved() and "mapping" in wrapped.resolved()


def test_position_scale_two_gives_twice_the_master_motion():
    tr = bilateral.simulate(_free(REACH, **{"simulation.duration": 3.0,
                                            "mapping.position_scale": 2.0}))
    assert tr.status == "ok"
    e = tr.xs - 2.0 * tr.xm
    assert np.abs(e).max() < SLAVE_BAND            # measured 0.031 mm
    assert np.abs(tr.xm[-1, :2] - [0.04, 0.02]).max() < 1e-4   # the master reached its target
    # and the slave went twice as far (not a trivially small error: x_s - x_m = 4 cm here)
    assert tr.xs[-1, 0] == pytest.approx(0.08, abs=2e-4)
    ref = mapped_reference(tr)
    assert np.array_equal(ref.x_ref, 2.0 * tr.xm)


def test_origins_and_per_axis_scales_map_each_axis():
    # origins that correspond to the arms' homes (o_s = s_p o_m): the slave starts on its
    # reference (a slave started off it closes the gap on its slow impedance pole, 1.05 rad/s)
    sp, om = np.array([2.0, 0.5, 1.0]), np.array([0.01, -0.01, 0.0])
    os_ = sp * om
    tr = bilateral.simulate(_free(REACH, **{
        "simulation.duration": 3.0, "mapping.position_scale": sp.tolist(),
        "mapping.master_origin": om.tolist(), "mapping.slave_origin": os_.tolist()}))
    want = sp * (tr.xm - om) + os_
    assert np.abs(tr.xs - want).max() < SLAVE_BAND
    assert tr.xs[-1, 1] == pytest.approx(0.5 * 0.02, abs=2e-4)   # y: half the master's 2 cm


# compiles a loop of its own (minutes cold on 2 cores); CI runs it with the slow checks
@pytest.mark.slow
def test_force_scale_is_what_the_master_is_given():
    # the proposed master renders M_dm a_m = f_h - s_f f_e - B_dm xd_m - K_dm (x_m - x_s / s_p)
    # (an ideal channel: the packet of the tick); the logged a_m must satisfy it to rounding
    sc = bilateral.load_scenario("paper-fig4", {"simulation.duration": 2.0,
                                                "mapping.position_scale": 2.0,
                                                "mapping.force_scale": 0.25})
    tr = bilateral.simulate(sc)
    m = sc.controllers.master
    lhs = m.M_d * tr.am
    rhs = tr.fh - 0.25 * tr.fe - m.B_d * tr.vm - m.K_d * (tr.xm - tr.xs / 2.0)
    assert np.abs(tr.fe).max() > 0.1                      # there is a force to scale
    assert np.abs(lhs - rhs).max() < 1e-12 * max(1.0, np.abs(tr.fh).max())
    unscaled = tr.fh - tr.fe - m.B_d * tr.vm - m.K_d * (tr.xm - tr.xs / 2.0)
    assert np.abs(lhs - unscaled).max() > 0.05            # s_f = 1 would not fit


def test_the_clutch_moves_the_master_not_the_slave_and_reindexes():
    tr = bilateral.simulate(_free(THERE_AND_BACK, **{"simulation.duration": 5.0,
                                                     "mapping.clutch": CLUTCH}))
    ref = mapped_reference(tr)
    eng = ref.engaged
    k0 = int(np.flatnonzero(eng)[0])
    k1 = int(np.flatnonzero(eng)[-1]) + 1                  # the release tick
    assert tr.t[k0] == pytest.approx(1.4) and tr.t[k1] == pytest.approx(2.8)
    # engaged: the master goes back home (3 cm) while the slave holds its reference; it moves
    # by at most its tracking error at the engaging tick plus its band (SLAVE_BAND)
    assert np.ptp(tr.xm[eng, 0]) == pytest.approx(0.03, abs=2e-4)
    e0 = np.abs(tr.xs[k0] - ref.x_ref[k0])
    assert np.all(np.abs(tr.xs[eng] - tr.xs[k0]) <= e0 + SLAVE_BAND)   # measured 0.01 mm
    # the master moved freely, with no force fed back: M_dm a_m + B_dm xd_m = f_h
    m = tr.scenario.controllers.master
    free = m.M_d * tr.am[eng] + m.B_d * tr.vm[eng] - tr.fh[eng]
    assert np.abs(free).max() < 1e-12
    # release: the reference continues from the held one (a step of one tick of the master's
    # motion, no jump), and the slave with it
    step = np.abs(ref.x_ref[k1] - ref.x_ref[k1 - 1])
    assert np.all(step <= np.abs(tr.vm[k1 - 1:k1 + 1]).max(0) * tr.scenario.simulation.dt * 1.01
                  + 1e-15)
    window = (tr.t > 2.7) & (tr.t < 3.0)
    assert np.abs(tr.xs[window, 0] - tr.xs[k1, 0]).max() < 1e-4
    # re-indexed: after the third reach the slave is 3 cm further than the master
    assert tr.xs[-1, 0] - tr.xm[-1, 0] == pytest.approx(0.03, abs=2e-4)
    assert tr.xs[-1, 0] == pytest.approx(0.06, abs=3e-4)


def test_a_recorded_clutch_is_the_same_as_its_intervals(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "clutch.csv").write_text("# pedal\nt,clutch\n0,0\n0.3,1\n0.6,0\n")
    over = {"simulation.duration": 1.0}
    a = bilateral.simulate(_free(REACH, **over, **{"mapping.clutch_csv": "clutch.csv"}))
    b = bilateral.simulate(_free(REACH, **over, **{"mapping.clutch": [[0.3, 0.6]]}))
    assert np.array_equal(a.data, b.data)


# compiles a loop of its own (minutes cold on 2 cores); CI runs it with the slow checks
@pytest.mark.slow
def test_a_batch_runs_mapped_and_plain_scenarios_bit_for_bit():
    plain = bilateral.load_scenario("paper-fig4", {"simulation.duration": 0.5})
    mapped = plain.replace(**{"mapping.position_scale": 1.5, "mapping.clutch": [[0.2, 0.3]]})
    singles = [bilateral.simulate(s) for s in (plain, mapped)]
    batch = bilateral.simulate_batch([plain, mapped], workers=2)
    for one, many in zip(singles, batch):
        assert np.array_equal(one.data, many.data)
    assert not np.array_equal(singles[0].data, singles[1].data)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["proposed", "model-based", "position-position",
                                  "position-force", "four-channel"])
def test_every_pair_tracks_the_scaled_reference_at_rest(kind):
    # after the reach and its dwell the master is at rest; with no environment force every
    # pair settles its slave on s_p x_m. Tolerance: 1 mm, the P-P pair's slowest settling (its
    # K_p and B_p give a time constant of ~0.1 s, 2 s of dwell: settled far below that);
    # measured below 0.05 mm for every pair.
    reach = {**REACH, "dwell": 2.0}
    sc = with_controller(_free(reach, **{"simulation.duration": 3.0}), kind)
    tr = bilateral.simulate(sc.replace(**{"mapping.position_scale": 2.0,
                                          "mapping.force_scale": 0.5}))
    assert tr.status == "ok", tr.cause
    end = tr.t > 2.9
    assert np.abs(tr.xs[end] - 2.0 * tr.xm[end]).max() < 1e-3
    assert tr.xs[-1, 0] == pytest.approx(0.08, abs=2e-3)
