"""The human-arm operator: minimum-jerk reaches and recorded paths, following its intended
motion in free space, feeling the wall in contact, bad settings and files named."""

from __future__ import annotations

import numpy as np
import pytest

import bilateral
from bilateral.cli.main import main
from bilateral.errors import ParameterError, ScenarioError
from bilateral.interaction.human_arm import build_human_arm, intended, read_path

REACH = {"kind": "human-arm", "targets": [[0.05, 0.0], [0.0, 0.0]], "reach_time": 1.0,
         "dwell": 0.5}
FREE = {"environment": {"kind": "paper"}, "interaction.alpha_s": 0.0}   # no force at all


def _params(op):
    return build_human_arm(bilateral.load_scenario("contact-wall", {"operator": op}))


def test_a_reach_is_the_minimum_jerk_profile():
    p = _params(REACH)
    for t in np.linspace(0.0, 1.0, 11):
        s = t
        x, v, a = intended(t, p, 0)
        assert x[0] == pytest.approx(0.05 * (10 * s**3 - 15 * s**4 + 6 * s**5), abs=1e-15)
        assert v[0] == pytest.approx(0.05 * 30 * s**2 * (1 - s) ** 2, abs=1e-15)
        assert a[0] == pytest.approx(0.05 * 60 * s * (1 - s) * (1 - 2 * s), abs=1e-14)
        assert x[1] == 0.0 and v[1] == 0.0
    # held during the dwell, back home in the next reach, held after the last
    assert intended(1.3, p, 0)[0][0] == 0.05 and intended(1.3, p, 0)[1][0] == 0.0
    assert intended(2.0, p, 0)[0][0] == pytest.approx(0.025)
    assert intended(9.0, p, 0)[0] == (0.0, 0.0, 0.0)


def test_it_follows_its_intended_motion_in_free_space():
    # The master (proposed pair) renders M_dm xdd + B_dm xd + K_dm (x_m - x_s) = f_h - f_e with
    # the slave following within 0.1 mm, and f_h = M_h xdd_d + B_h (xd_d - xd_m) +
    # K_h (x_d - x_m). So e = x_d - x_m obeys M_dm e'' + (B_dm + B_h) e' + K_h e =
    # (M_dm - M_h) xdd_d + B_dm xd_d: for a reach slow against the hand's own dynamics
    # (sqrt(K_h / (M_dm)) = 17 rad/s, reach 1 s) the error is quasi-static,
    # |e| ~ B_dm max|xd_d| / K_h = 10 (1.875 * 0.05 / 1 s) / 300 = 3.1 mm at the reach's peak
    # speed; it vanishes during the dwell. Stated error: 4 mm during a reach, 0.1 mm after.
    tr = bilateral.simulate(bilateral.load_scenario(
        "contact-wall", {**FREE, "operator": REACH, "simulation.duration": 3.0}))
    p = build_human_arm(tr.scenario)
    xd = np.array([intended(t, p, 0)[0] for t in tr.t])
    e = np.abs(tr.xm[:, :2] - xd[:, :2])
    assert e.max() < 4e-3 and e.max() > 2e-3          # the stated lag, not zero
    settled = (tr.t > 1.4) & (tr.t < 1.5) | (tr.t > 2.9)
    assert e[settled].max() < 1e-4


# slow: the human arm on the contact wall is a loop that only this check compiles (20 s or
# more cold); the default suite runs the human arm in free space (above) and the wall with
# the paper's operator (tests/contact/test_environments.py)
@pytest.mark.slow
def test_it_feels_the_wall_in_contact():
    # reaching 3 cm through a wall at 5 cm: the slave stops at the wall, the environment force
    # reaches the master's impedance and slows it, so the hand pulls on its spring; in free
    # space the same reach ends with the hand's force back near zero
    op = {"kind": "human-arm", "targets": [[0.08, 0.0]], "reach_time": 1.0, "dwell": 2.0}
    base = {"operator": op, "simulation.duration": 3.0}
    wall = bilateral.simulate(bilateral.load_scenario("contact-wall", base))
    free = bilateral.simulate(bilateral.load_scenario("contact-wall", {**base, **FREE}))
    contact = wall.fe[:, 0] > 0.0
    assert contact.sum() > 500 and wall.xs[:, 0].max() < 0.051
    assert wall.fh[contact, 0].mean() > 0.5 > 0.05 > abs(free.fh[contact, 0].mean())
    assert wall.xm[-1, 0] < free.xm[-1, 0] - 1e-3   # the master is held back


# slow: the recorded motion is a mode of its own, a loop only this check compiles; the
# default suite checks the mode's binding in tests/parts/test_part_modes.py
@pytest.mark.slow
def test_a_recorded_path_is_interpolated_and_tracked(tmp_path):
    t = np.linspace(0.0, 2.5, 251)
    p_reach = _params(REACH)
    x = np.array([intended(s, p_reach, 0)[0] for s in t])
    csv = tmp_path / "path.csv"
    csv.write_text("t,x,y,phi\n" + "\n".join(f"{a:.6f},{b:.9f},{c:.9f},{d:.9f}"
                                             for a, (b, c, d) in zip(t, x)) + "\n")
    p = _params({"kind": "human-arm", "path": str(csv)})
    for s in (0.25, 0.5, 1.7):
        path, reach = intended(s, p, 1), intended(s, p_reach, 0)
        # linear interpolation of a 10 ms sampling: error <= h^2 max|x''| / 8 = 7e-6 m
        assert path[0][0] == pytest.approx(reach[0][0], abs=1e-5)
        # central differences: error O(h^2 x''') ~ 1e-4 m/s
        assert path[1][0] == pytest.approx(reach[1][0], abs=5e-4)
    held = intended(9.0, p, 1)
    assert held[0][0] == pytest.approx(x[-1, 0]) and held[1][0] == 0.0
    tr = bilateral.simulate(bilateral.load_scenario(
        "contact-wall", {**FREE, "operator": {"kind": "human-arm", "path": str(csv)},
                         "simulation.duration": 2.5}))
    assert tr.status == "ok" and np.abs(tr.xm[:, 0] - np.interp(tr.t, t, x[:, 0])).max() < 4e-3


@pytest.mark.parametrize("text, words", [
    (None, "does not exist"),
    ("time,x,y\n0,0,0\n1,0,0\n", "expected a header line t,x,y"),
    ("", "expected a header line"),
    ("t,x,y\n0,0,0\n1,abc,0\n", "line 3: expected 3 finite numbers"),
    ("t,x,y\n0,0,0\n1,0\n", "line 3: expected 3 finite numbers"),
    ("t,x,y\n0,0,nan\n1,0,0\n", "line 2: expected 3 finite numbers"),
    ("t,x,y\n0,0,0\n", "expected at least 2 rows"),
    ("t,x,y\n0,0,0\n1,0,0\n1,0,0\n", "line 4: expected times increasing"),
])
def test_a_missing_or_malformed_path_is_named(text, words, tmp_path):
    path = tmp_path / "p.csv"
    if text is not None:
        path.write_text(text)
    with pytest.raises(ParameterError, match=f"operator.path: '{path}'.*{words}"):
        read_path(str(path))


def test_cli_a_bad_path_ends_with_status_2_naming_the_file(tmp_path, capsys):
    missing = tmp_path / "nope.csv"
    args = ["run", "contact-wall", "--out", str(tmp_path / "r"), "--no-figures",
            "--set", "operator.kind=human-arm", "--set", f"operator.path={missing}"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and f"operator.path: '{missing}' does not exist" in err


@pytest.mark.parametrize("op, key", [
    ({"stiffness": -1.0}, "operator.stiffness: expected values > 0"),
    ({"damping": [1.0, -1.0, 0.0]}, "operator.damping: expected values >= 0"),
    ({"mass": [1, 2]}, "operator.mass: expected a number or a list of 3"),
    ({"reach_time": 0.0}, "operator.reach_time: expected a finite duration > 0"),
    ({"dwell": -1.0}, "operator.dwell: expected a finite duration >= 0"),
    ({"targets": []}, "operator.targets: expected 1 to 1000 targets"),
    ({"targets": [[0.1]]}, "operator.targets: expected each target"),
])
def test_bad_operator_settings_are_named(op, key):
    with pytest.raises(ScenarioError, match=key.replace(".", r"\.")):
        bilateral.load_scenario("contact-wall", {"operator": {"kind": "human-arm", **op}})
