"""One verdict for everything ``bilateral check`` prints, its JSON, and what it does not cover."""

import json
import re

import numpy as np
import pytest

from bilateral import load_scenario, simulate
from bilateral.cli.main import main
from bilateral.errors import ParameterError
from bilateral.simulate import build_arm
from bilateral.stability import check_report, sliding_along_trace
from bilateral.stability.conditions import check_delta
from bilateral.stability.simulated import COUNTED
from bilateral.stability.sliding import check_factor, check_uncertainty

# paper-fig4 driven at 40 rad/s over a 5 ms channel: every condition holds a priori (sliding
# margin 0.36 m/s^2), but along the trace the printed adaptation drags the master's estimate of
# link 3 by a third, its prediction error a_m - xdd_m reaches 2 m/s^2 on the rotational axis, and
# K_g = 2 no longer dominates it (margin -0.49 m/s^2).
FAST_DELAYED = ["--set", "channel.kind='delay'", "--set", "channel.delay=0.005",
                "--set", "interaction.alpha_0.frequency=40"]
# every condition holds, but sign switching every 5 ms with k_g = 20 is unstable: a joint speed
# exceeds max_joint_speed at t = 0.105 s, ||x_bar|| having reached 108
DIVERGING = ["--set", "simulation.dt=0.005", "--set", "controllers.slave.k_g=20",
             "--set", "interaction.alpha_s=20"]


def _run(capsys, argv):
    status = main(argv)
    out = capsys.readouterr()
    return status, out.out, out.err


def test_a_failing_trace_check_fails_the_verdict(capsys):
    status, out, err = _run(capsys, ["check", "paper-fig4", "--simulate", *FAST_DELAYED])
    assert err == ""
    lines = out.splitlines()
    sliding = next(line for line in lines if line.startswith("sliding "))
    assert sliding.endswith("holds")  # the a priori row holds ...
    row = next(line for line in lines if line.startswith("  sliding_trace "))
    assert row.endswith("FAILS")  # ... the exact evaluation along the trace does not
    assert status == 1
    assert lines[-1] == ("FAILS: sliding_trace (A_ii k_i - sum_(j!=i) |A_ij| k_j > |d_i(t)| "
                         "along the trace)")
    assert not any(line.startswith("All ") for line in lines)


def test_a_diverging_simulation_fails_the_verdict(capsys):
    status, out, _ = _run(capsys, ["check", "paper-fig4", "--simulate", *DIVERGING])
    assert status == 1
    assert "diverged at t = 0.105 s" in out
    last = out.splitlines()[-1]
    assert last.startswith("FAILS: sim_status (the run reaches simulation.duration [s]); "
                           "ultimate_trace (")
    assert "; sliding_trace (" in last
    # ||x_bar|| reached 108 (the ideal loop, from rest at home, stays within 8.4)
    row = next(line for line in out.splitlines() if line.startswith("  ultimate_trace "))
    assert "107.7" in row and "<= 8.433" in row and row.endswith("FAILS")


def test_an_empty_trace_is_not_evaluated():
    sc = load_scenario("paper-fig4", {"simulation.duration": 0.01})
    tr = simulate(sc)
    empty = type(tr)(tr.data[:0], status="diverged", cause="a joint speed exceeded "
                     "max_joint_speed", t_fail=0.0, scenario=sc)
    r = check_report(sc, trace=empty)
    status = {i.key: (i.counted, i.holds, i.reason) for i in r.simulation.items}
    assert status["sim_status"][:2] == (True, False)
    assert status["ultimate_trace"] == (False, None, "not evaluated: the trace is empty")
    assert status["sliding_trace"] == (False, None, "not evaluated: the trace is empty")
    assert [i.key for i in r.failing] == ["sim_status"]
    text = r.to_text()
    assert re.search(r"^  ultimate_trace .*not evaluated$", text, re.M)
    assert re.search(r"^  paper_trace .*info \(not evaluated\)$", text, re.M)


def test_informational_checks_do_not_fail_the_verdict(capsys):
    """paper-fig4 --simulate: the trajectory exceeds no bound, but if it exceeded the printed
    one (informational) the verdict would stand; only counted items decide."""
    r = check_report(load_scenario("paper-fig4"), simulate=True)
    keys = [i.key for i in r.simulation.items]
    assert keys == ["sim_status", "ultimate_trace", "sliding_trace", "paper_trace",
                    "decrease_radius_trace", "radius_trace", "vdot_trace", "signals_trace"]
    assert [i.key for i in r.simulation.items if i.counted] == list(COUNTED)
    assert all(i.reason for i in r.items if not i.counted)
    assert r.holds and r.verdict_line() == ("All 13 counted checks hold (10 conditions, 3 along "
                                            "the simulated trace).")


# --- the JSON document agrees with the text and the exit status ---------------------------

_VERDICT = re.compile(r"(holds|FAILS|n/a \((?:holds|fails)\)|info \([a-z ]+\)|not evaluated)$")


def _text_rows(text):
    """``key -> (line, verdict)`` for every table row of the text output."""
    rows = {}
    for line in text.splitlines():
        m = _VERDICT.search(line.rstrip())
        words = line.split()
        if m and words and not words[0].endswith(":") and not line.startswith("FAILS"):
            rows[words[0]] = (line, m.group(1))
    return rows


def _expected_verdict(item):
    if item["counted"]:
        return "holds" if item["holds"] else "FAILS"
    if item["section"] == "conditions":
        return f"n/a ({'holds' if item['holds'] else 'fails'})"
    if item["holds"] is None:
        return None  # "not evaluated" / "info (not exercised)": checked below
    return f"info ({'holds' if item['holds'] else 'fails'})"


@pytest.mark.parametrize("argv", [
    ["paper-fig4"],
    ["paper-fig4", "--uncertainty", "0.3"],
    ["paper-fig4", "--simulate", *FAST_DELAYED],
    ["paper-fig7", "--simulate", "--set", "interaction.alpha_s=-4"],
    ["paper-fig4", "--set", "interaction.alpha_s=-30"],  # unbounded: infinite bounds
], ids=["fig4", "box", "fast-delayed", "fig7-diverging", "unbounded"])
def test_json_agrees_with_the_text_and_the_exit_status(argv, capsys):
    status, text, _ = _run(capsys, ["check", *argv])
    status_json, out, err = _run(capsys, ["check", *argv, "--json"])
    assert err == "" and status_json == status
    doc = json.loads(out)  # one document, strict JSON (non-finite numbers are null)
    json.dumps(doc, allow_nan=False)
    v = doc["verdict"]
    assert v["exit_status"] == status == (0 if v["holds"] else 1)
    assert text.splitlines()[-1] == v["line"]
    for key in v["failing"]:
        assert f"{key} (" in v["line"]
    rows = _text_rows(text)
    items = doc["analysis"]["conditions"] + (doc["simulation"] or {"checks": []})["checks"]
    assert [i["key"] for i in items if i["counted"]] == v["counted"]
    assert [i["key"] for i in items if not i["counted"]] == v["informational"]
    assert sorted(k for k, (_, word) in rows.items() if word == "FAILS") == sorted(v["failing"])
    for item in items:
        line, word = rows[item["key"]]
        expected = _expected_verdict(item)
        if expected is None:
            assert word in ("not evaluated", "info (not exercised)", "info (not evaluated)")
        else:
            assert word == expected, (item["key"], line)
        if item["value"] is not None:
            assert f"{item['value']:.4g}" in line, (item["key"], line)
        if not item["counted"]:
            assert item["reason"]
            if item["section"] == "simulation":
                assert f"{item['key']}: {item['reason']}" in text
    flat = " ".join(text.split())
    for gap in doc["not_covered"]:
        assert gap["text"] in flat
    b = doc["analysis"]["bounds"]
    ult = b["ultimate"]["value"]
    assert (f"= {ult:.4g}" if ult is not None else "= inf") in text
    if doc["simulation"] is not None and doc["simulation"]["max_xbar"] is not None:
        assert f"max ||x_bar|| = {doc['simulation']['max_xbar']:.4g}" in text


def test_json_fields(capsys):
    status, out, _ = _run(capsys, ["check", "paper-fig4", "--json", "--simulate"])
    doc = json.loads(out)
    assert status == 0
    assert set(doc) == {"format", "scenario", "case", "delta", "uncertainty", "analysis",
                        "simulation", "not_covered", "verdict"}
    assert doc["format"] == 1 and doc["scenario"] == "paper-fig4" and doc["delta"] == 0.5
    a = doc["analysis"]
    assert set(a) == {"case", "gains", "conditions", "constants", "bounds", "sliding", "holds",
                      "failing"}
    assert a["gains"]["K_dm"] == [[4.0, 0.0, 0.0], [0.0, 4.0, 0.0], [0.0, 0.0, 4.0]]
    b1 = next(c for c in a["conditions"] if c["key"] == "B1")
    assert b1 == {"key": "B1", "section": "conditions", "group": "non-passive",
                  "text": "l_max(K_dm) <= 2 alpha_m", "value": 4.0, "relation": "<=",
                  "bound": 4.0, "margin": 0.0, "holds": True, "counted": True, "reason": "",
                  "note": "printed '='"}
    a2 = next(c for c in a["conditions"] if c["key"] == "A2")
    assert not a2["counted"] and "passive operator's case" in a2["reason"]
    assert a["bounds"]["ultimate"]["value"] == pytest.approx(56.517, rel=1e-4)
    assert a["sliding"]["holds"] and len(a["sliding"]["k_g"]) == 3
    s = doc["simulation"]
    assert s["status"] == "ok" and s["t_after"] == 10.0 and s["sliding"]["holds"]
    assert s["max_xbar"] == pytest.approx(0.1962, abs=5e-5)
    assert [c["key"] for c in s["checks"] if c["counted"]] == list(COUNTED)
    assert [g["key"] for g in doc["not_covered"]] == [
        "adaptation", "estimate", "switching", "mass_errors", "sliding_assumptions", "reach"]


# --- not covered --------------------------------------------------------------------------

def _gaps(scenario, **kw):
    return {g.key: g.text for g in check_report(scenario, **kw).not_covered}


def test_not_covered_names_the_delay_only_when_there_is_one():
    sc = load_scenario("paper-fig4")
    assert "channel_delay" not in _gaps(sc)
    delayed = sc.replace(**{"channel.kind": "delay", "channel.delay": 0.005})
    text = _gaps(delayed)["channel_delay"]
    assert text.startswith("channel.delay = 0.005 s each way: Section IV assumes no delay")
    assert "only --simulate does" in text


def test_not_covered_follows_the_scenario():
    sc = load_scenario("paper-fig4")
    off = _gaps(sc.replace(**{"controllers.master.adaptation": "off",
                              "controllers.slave.switching": "saturation"}))
    assert off["adaptation"].startswith("adaptation = 'off'")
    assert "estimate" not in off  # the estimate never moves
    assert off["switching"].startswith("switching = 'saturation' (phi = 0.05 m/s)")
    ref = _gaps(sc.replace(**{"controllers.master.adaptation": "reference"}))
    assert "x_m - x_r is not part of x_bar" in ref["adaptation"]
    assert "k_g dt = 0.002 m/s" in _gaps(sc)["switching"]


def test_not_covered_compares_the_true_plant_with_the_mass_box():
    sc = load_scenario("paper-fig4")  # every true mass 30 % heavier
    assert "true plants only" in _gaps(sc)["mass_errors"]
    assert "lie inside it" in _gaps(sc, uncertainty=0.3)["mass_errors"]
    outside = _gaps(sc, uncertainty=0.1)["mass_errors"]
    assert "Outside the box: the true master masses [1.3, 1.3, 1.3] kg; the true slave" in outside
    point = sc.replace(**{"slave.true_link_model": "point"})
    assert "the true slave's link model 'point' (nominal 'rod')" in \
        _gaps(point, uncertainty=0.3)["mass_errors"]


def test_not_covered_measures_the_estimate_drift():
    sc = load_scenario("paper-fig4", {"channel.kind": "delay", "channel.delay": 0.005,
                                      "interaction.alpha_0.frequency": 40.0})
    r = check_report(sc, simulate=True)
    # link 3's inertia parameter, 0.03 kg m^2 nominal, falls to about 0.02
    assert r.simulation.estimate_index == 2 and 0.3 < r.simulation.estimate_drift < 0.4
    assert "on this run it moved by up to 32.9 % (theta_2)" in _gaps(sc, simulate=True)["estimate"]


def test_other_controller_kinds_are_refused_with_what_to_do(tmp_path, capsys):
    f = tmp_path / "pp.toml"
    f.write_text('name = "pp"\n[controllers]\nkind = "position-position"\n', encoding="utf-8")
    status, out, err = _run(capsys, ["check", str(f), "--json"])
    assert status == 2 and out == ""
    assert "controllers.kind: expected 'proposed'" in err
    assert "simulate it (bilateral run) instead" in err


# --- options are named as typed -----------------------------------------------------------

@pytest.mark.parametrize("argv, words", [
    (["--delta", "1.5"], "bilateral: error: argument --delta: expected 0 < delta < 1, got 1.5"),
    (["--delta", "0"], "argument --delta: expected 0 < delta < 1, got 0.0"),
    (["--uncertainty", "1.2"], "argument --uncertainty: expected a relative mass error "
                               "0 <= uncertainty < 1, got 1.2"),
    (["--uncertainty", "-0.1"], "argument --uncertainty: expected a relative mass error"),
    (["--motion-factor", "0.5"], "argument --motion-factor: expected a value >= 1, got 0.5"),
    (["--accel-factor", "0.9"], "argument --accel-factor: expected a value >= 1, got 0.9"),
    (["--accel-factor", "nan"], "argument --accel-factor: expected a finite number, got 'nan'"),
])
def test_option_errors_name_the_option_as_typed(argv, words, capsys):
    status, out, err = _run(capsys, ["check", "paper-fig4", *argv])
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err, err


def test_validators_name_what_the_caller_calls_them():
    with pytest.raises(ParameterError, match=r"^delta: expected 0 < delta < 1, got 1.0$"):
        check_delta(1.0)
    with pytest.raises(ParameterError, match=r"^--delta: expected 0 < delta < 1, got -1.0$"):
        check_delta(-1.0, "--delta")
    with pytest.raises(ParameterError, match=r"^--motion-factor: expected a value >= 1"):
        check_factor(0.5, "--motion-factor")
    with pytest.raises(ParameterError, match=r"^uncertainty: expected a relative mass error"):
        check_uncertainty(1.0)
    with pytest.raises(ParameterError, match=r"^--uncertainty: expected a relative mass error"):
        check_uncertainty(-0.5, "--uncertainty")
    assert check_delta(0.25) == 0.25 and check_factor(1, "f") == 1.0
    assert check_uncertainty(0) == 0.0


# --- the sliding condition along a delayed trace ------------------------------------------

def test_sliding_along_a_delayed_trace_is_what_S_does():
    """Over a 50 ms channel the slave builds S from what it received. Measure d(t) from S
    itself: S_(k+1) - S_k = dt (-A K_g sign(S_k) + d_k) up to the change of d over a tick, so
    ``(S_(k+1) - S_k) / dt + A K_g sign(S_k)`` estimates d_k. The delayed evaluation agrees
    with it to the O(dt) of that estimate (measured at dt = 2.5e-4 s: 0.050 m/s^2, and 0.063
    on the same run without a delay; hence the tolerance 0.1); the undelayed formula misses by
    4.3 m/s^2 while the slave still holds the master's first packet (the master starts at
    0.3 rad/s)."""
    sc = load_scenario("paper-fig4", {"simulation.duration": 1.0, "simulation.dt": 2.5e-4,
                                      "channel.kind": "delay", "channel.delay": 0.05,
                                      "master.qd0": [0.3, 0.0, 0.0]})
    tr = simulate(sc)
    exact = sliding_along_trace(tr, sc, every=1)
    undelayed = sliding_along_trace(tr, sc.replace(**{"channel.kind": "ideal",
                                                      "channel.delay": 0.0}), every=1)
    slave = build_arm(sc.slave)
    s, dt, k_g = tr["S"], sc.simulation.dt, 2.0
    est = np.empty((tr.n_rows - 1, 3))
    for k in range(tr.n_rows - 1):
        q = tr["qs"][k]
        a = np.linalg.solve(slave.true.task_mass_matrix(q), slave.nominal.task_mass_matrix(q))
        est[k] = (s[k + 1] - s[k]) / dt + a @ (k_g * np.sign(s[k]))
    assert np.abs(est - exact.d[:-1]).max() < 0.1
    assert np.abs(est - undelayed.d[:-1]).max() > 3.0


def test_sliding_along_trace_needs_the_received_rows():
    sc = load_scenario("paper-fig4", {"simulation.duration": 0.1, "channel.kind": "delay",
                                      "channel.delay": 0.005, "simulation.log_every": 2})
    with pytest.raises(ParameterError, match=r"trace: the channel delay is 5 control periods "
                                             r"and the trace keeps every 2-th"):
        sliding_along_trace(simulate(sc), sc)
    # check_report logs often enough itself (every tick here: gcd(5, 2) = 1)
    r = check_report(sc, simulate=True)
    assert r.simulation.n_rows == 101 and r.simulation.sliding is not None


# --- the Python API -----------------------------------------------------------------------

def test_python_api_gives_the_structured_result():
    sc = load_scenario("paper-fig4", {"interaction.alpha_s": -30.0})  # unbounded ideal loop
    r = check_report(sc)
    assert not r.holds and r.simulation is None
    doc = r.to_dict()
    json.dumps(doc, allow_nan=False)  # infinite bounds are None, not Infinity
    assert doc["analysis"]["bounds"]["ultimate"]["value"] is None
    assert doc["analysis"]["sliding"]["margin"] is None  # -inf
    assert doc["verdict"]["failing"] == [c.key for c in r.failing]
    assert r.analysis.to_dict()["failing"] == [c.key for c in r.analysis.failing]
    assert r.to_text().splitlines()[-1] == r.verdict_line()
    given = check_report(load_scenario("paper-fig4", {"simulation.duration": 1.0}),
                         trace=simulate(load_scenario("paper-fig4",
                                                      {"simulation.duration": 1.0})))
    assert given.simulation is not None and given.simulation.status == "ok"
