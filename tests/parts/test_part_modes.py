"""Operators' and environments' modes (bilateral.modes), never packed as floats: declared by
their records, checked where they register and are built, bound per scenario, one compiled
specialisation per choice (the human-arm operator's motion, the example operator's wave)."""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest

import bilateral
from bilateral.cli.main import main
from bilateral.errors import ParameterError, ParameterTypeError
from bilateral.interaction import (
    ENVIRONMENTS, OPERATORS, Environment, EnvironmentSpec, Operator, OperatorSpec,
    register_environment, register_operator,
)
from bilateral.interaction import human_arm as ha
from bilateral.interaction.registry import built_modes
from bilateral.loop import compiled_loop, parts_of
from bilateral.loop.assembly import specialisation_name
from bilateral.modes import Mode
from bilateral.simulate import pack_scenario

from .conftest import EXAMPLES

PROFILE = next(p for p in EXAMPLES if p.name == "profile_operator.py")
FREE = {"environment": {"kind": "paper"}, "interaction.alpha_s": 0.0}


def _path_csv(tmp_path) -> str:
    t = np.linspace(0.0, 1.0, 11)
    csv = tmp_path / "path.csv"
    csv.write_text("t,x,y\n" + "\n".join(f"{a},{0.02 * a},0.0" for a in t) + "\n")
    return str(csv)


def _scenario(operator=None, environment=None, **more):
    over = {"simulation.duration": 0.2, **more}
    if operator is not None:
        over["operator"] = operator
    if environment is not None:
        over["environment"] = environment
    return bilateral.load_scenario("contact-wall", over)


# ------------------------------------------------------------------ the human-arm operator

def test_the_human_arm_motion_is_a_mode_and_no_longer_a_parameter(tmp_path):
    assert "mode" not in {name for name, _, _ in ha.PARAMS}
    reaches = _scenario({"kind": "human-arm"})
    path = _scenario({"kind": "human-arm", "path": _path_csv(tmp_path)})
    assert pack_scenario(reaches).part_modes == ((("MOTION", 0),), ())
    assert pack_scenario(path).part_modes == ((("MOTION", 1),), ())
    a = parts_of(reaches, pack_scenario(reaches).modes)
    b = parts_of(path, pack_scenario(path).modes)
    assert a[:5] == b[:5] and a.part_modes != b.part_modes
    assert specialisation_name(a).endswith("__o_MOTION0")
    assert specialisation_name(b).endswith("__o_MOTION1")
    assert compiled_loop(a) is not compiled_loop(b)
    assert compiled_loop(a) is compiled_loop(parts_of(reaches, pack_scenario(reaches).modes))


def test_the_human_arm_drive_is_a_template_until_its_motion_is_bound():
    p = ha.build_human_arm(_scenario({"kind": "human-arm"}))
    with pytest.raises(ValueError, match="human_arm_drive is a template: bind its mode MOTION"):
        ha.human_arm_drive(0.5, p)
    drive, force = OPERATORS.get("human-arm").kernels((("MOTION", 0),))
    assert force is ha.human_arm_force  # the mode is the drive's alone
    x, v, a = ha.intended(0.5, p, 0)
    m, b, k = p[ha.P_M:ha.P_M + 3], p[ha.P_B:ha.P_B + 3], p[ha.P_K:ha.P_K + 3]
    # u = M_h xdd_d + B_h xd_d + K_h x_d, evaluated in the same order: equal to the bit
    assert drive(0.5, p) == tuple(m[i] * a[i] + b[i] * v[i] + k[i] * x[i] for i in range(3))


TWO_KV = {"kind": "surfaces", "surfaces": [
    {"point": [0.05, 0.0], "normal": [-1.0, 0.0]},
    {"point": [0.0, 0.05], "normal": [0.0, -1.0], "stiffness": 2000.0}]}


# ------------------------------------------------------------------ registration and build

class _MotionSpec(OperatorSpec):
    kind: Literal["moded"] = "moded"


class _LawSpec(EnvironmentSpec):
    kind: Literal["moded"] = "moded"


def _operator(**kw):
    fields = dict(name="moded", summary="test operator", spec=_MotionSpec,
                  build=lambda sc: np.zeros(1), drive=ha.human_arm_drive,
                  force=ha.human_arm_force, modes=(ha.MOTION_MODE,),
                  modes_of=lambda sc: {"MOTION": 0})
    fields.update(kw)
    return Operator(**fields)


@pytest.mark.parametrize("kw, error, words", [
    (dict(modes=(Mode("NOPE", "operator.nope", ("a", "b")),)), ParameterError,
     "operator 'moded': no kernel reads the global 'NOPE'; expected each declared mode"),
    (dict(modes=("MOTION",)), ParameterTypeError,
     "operator 'moded': modes must be bilateral.modes.Mode, got str"),
    (dict(modes_of=None), ParameterTypeError,
     "operator 'moded': declares modes, so modes_of must be a function of the scenario"),
])
def test_an_operator_must_read_the_modes_it_declares_and_say_how_to_choose(kw, error, words):
    with pytest.raises(error, match=words):
        register_operator(_operator(**kw))
    assert "moded" not in OPERATORS


def test_an_environment_must_read_the_modes_it_declares():
    env = Environment(name="moded", summary="test", spec=_LawSpec, build=lambda sc: np.zeros(1),
                      force=ENVIRONMENTS.get("plane").force, modes=(ha.MOTION_MODE,),
                      modes_of=lambda sc: {"MOTION": 0})
    with pytest.raises(ParameterError, match="environment 'moded': no kernel reads the global "
                                             "'MOTION'"):
        register_environment(env)
    assert "moded" not in ENVIRONMENTS


@pytest.mark.parametrize("codes, error, words", [
    ({"MOTION": 2}, ParameterError,
     r"operator 'moded': mode MOTION = 2; expected a code from 0 to 1 \(reaches, path\)"),
    ({}, ParameterError, "operator 'moded': mode MOTION has no code"),
    ({"MOTION": 1.0}, ParameterTypeError, "operator 'moded': mode MOTION = 1.0; expected an int"),
    ({"MOTION": 0, "LAW": 0}, ParameterError, "operator 'moded': mode 'LAW' is not declared"),
])
def test_the_codes_a_part_chooses_are_checked(codes, error, words):
    with pytest.raises(error, match=words):
        built_modes(_operator(modes_of=lambda sc: codes), _scenario())


def test_a_choice_a_part_refuses_is_named_by_its_key():
    choose = (lambda sc: {"MOTION": ha.MOTION_MODE.code("spline")})
    with pytest.raises(ParameterError, match="operator.path: expected one of reaches, path; "
                                             "got 'spline'"):
        built_modes(_operator(modes_of=choose), _scenario())


def test_list_parts_shows_an_operators_modes(capsys):
    assert main(["list", "--parts"]) == 0
    out = capsys.readouterr().out
    assert "modes (compiled in, docs/modes.md): operator.path (reaches|path)" in out


# ------------------------------------------------------------------ the worked example

@pytest.mark.parametrize("profile", ["sine", "square"])
def test_the_example_operator_applies_the_wave_of_its_mode(profile, examples):
    sc = bilateral.load_scenario("paper-fig4", {"simulation.duration": 2.0, "operator": {
        "kind": "profile", "profile": profile}})
    trace = bilateral.simulate(sc)
    assert trace.status == "ok"
    s = np.sin(2.0 * trace.t)
    wave = s if profile == "sine" else np.sign(s)
    # sin from numpy against numba's libm call: equal to an ulp (the square wave's sign is
    # exact: sin(2 t) on the 1 ms grid is never within an ulp of 0 but at t = 0); forces of
    # a few N
    np.testing.assert_allclose(trace.fh, np.outer(2.0 * wave, [1.0, 0.0, 0.0]) - 5.0 * trace.vm,
                               rtol=0, atol=1e-12)
    name = specialisation_name(parts_of(sc, pack_scenario(sc).modes))
    assert f"__o_PROFILE{int(profile == 'square')}_" in name  # then the plug-in's source tag


def _profile_scenario(tmp_path):
    scenario = tmp_path / "profile.toml"
    scenario.write_text('name = "profile"\n[simulation]\nduration = 0.5\n[operator]\n'
                        'kind = "profile"\n')
    return scenario


# slow: the sweep compiles a batch kernel per choice that nothing else in the default suite
# uses (half a minute cold; a warm run was measured compiling them again); the default suite
# sweeps a pair's mode from the CLI (tests/parts/test_modes.py) and runs each of this
# operator's choices above
@pytest.mark.slow
def test_the_example_operator_sweeps_its_mode_from_the_cli(tmp_path, examples):
    scenario = _profile_scenario(tmp_path)
    assert main(["--plugin", str(PROFILE), "batch", str(scenario), "--sweep",
                 "operator.profile=sine,square", "--out", str(tmp_path / "batch")]) == 0
    lines = (tmp_path / "batch" / "batch.csv").read_text().splitlines()
    assert len(lines) == 3 and "sine" in lines[1] and "square" in lines[2]


def test_an_unknown_choice_of_the_example_operator_is_one_line_from_the_cli(tmp_path, capsys,
                                                                            examples):
    scenario = _profile_scenario(tmp_path)
    assert main(["--plugin", str(PROFILE), "run", str(scenario), "--out", str(tmp_path / "r"),
                 "--no-figures", "--set", "operator.profile=triangle"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "operator.profile" in err[0] and "triangle" in err[0]


@pytest.mark.slow
def test_a_batch_over_part_modes_gives_the_bits_of_each_run_alone(tmp_path):
    # one compiled kernel per combination of modes; each run equals its own simulate, bit for
    # bit, and the choices differ
    path = _path_csv(tmp_path)
    runs = [_scenario({"kind": "human-arm"}), _scenario({"kind": "human-arm", "path": path}),
            _scenario(environment={"kind": "surfaces"}), _scenario(environment=TWO_KV)]
    traces = bilateral.simulate_batch(runs, workers=2)
    for scenario, trace in zip(runs, traces):
        assert np.array_equal(trace.data, bilateral.simulate(scenario).data)
    assert not np.array_equal(traces[0].data, traces[1].data)
