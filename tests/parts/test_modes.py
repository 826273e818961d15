"""Modes are compiled into the steps (bilateral.modes), never packed as floats: declared once,
checked where a pair registers and builds, bound per scenario, one specialisation per choice."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

import bilateral
from bilateral.cli.main import main
from bilateral.controllers import BuiltControllers, ControllerPair, register_controller_pair
from bilateral.controllers import master_impedance as mi
from bilateral.controllers import position_force as pf
from bilateral.controllers import position_position as pp
from bilateral.controllers import slave_sliding_mode as sm
from bilateral.controllers.layout import N_MASTER_STATE, N_SLAVE_STATE
from bilateral.controllers.registry import CONTROLLER_PAIRS, check_built, controller_pair
from bilateral.errors import ParameterError, ParameterTypeError
from bilateral.loop import compiled_loop, parts_of
from bilateral.loop.assembly import specialisation_name
from bilateral.modes import UNSET, Mode, bind_modes, check_modes, mode_tag, mode_values
from bilateral.scenario import validate_scenario
from bilateral.simulate import pack_scenario

from .conftest import EXAMPLES

EXAMPLE = next(p for p in EXAMPLES if p.name == "damping_mode_pair.py")
TOGGLE = Mode("TOGGLE", "toggle", ("a", "b"))
TOGGLE_CODE = UNSET


@njit(cache=True)
def _toggled(t, state, inputs, params, dt, out, meas):
    out[0] = 1.0 if TOGGLE_CODE == 1 else 0.0


@njit(cache=True)
def _plain(t, state, inputs, params, dt, out, meas):
    out[0] = 2.0


# ------------------------------------------------------------------ declarations and checks

@pytest.mark.parametrize("name, choices, words", [
    ("toggle", ("a", "b"), "mode name: expected an upper-case identifier, got 'toggle'"),
    ("A B", ("a",), "expected an upper-case identifier"),
    ("TOGGLE", (), r"mode TOGGLE: choices \[\]; expected one or more distinct names"),
    ("TOGGLE", ("a", "a"), "expected one or more distinct names"),
])
def test_a_mode_is_declared_with_a_global_name_and_distinct_choices(name, choices, words):
    with pytest.raises(ParameterError, match=words):
        Mode(name, "toggle", choices)


def test_a_mode_codes_its_choices_in_order_and_names_its_key_when_refusing():
    assert [TOGGLE.code(c) for c in ("a", "b")] == [0, 1]
    assert TOGGLE.choice(1) == "b"
    with pytest.raises(ParameterError, match="toggle: expected one of a, b; got 'c'"):
        TOGGLE.code("c")
    with pytest.raises(ParameterTypeError, match="toggle: expected one of a, b"):
        TOGGLE.code(1)


@pytest.mark.parametrize("values, error, words", [
    ({}, ParameterError, "owner: mode TOGGLE has no code; expected a code for each of TOGGLE"),
    ({"TOGGLE": 0, "OTHER": 1}, ParameterError,
     "owner: mode 'OTHER' is not declared; expected one of TOGGLE"),
    ({"TOGGLE": 2}, ParameterError, r"owner: mode TOGGLE = 2; expected a code from 0 to 1 \(a, b\)"),
    ({"TOGGLE": -1}, ParameterError, "expected a code from 0 to 1"),
    ({"TOGGLE": 1.0}, ParameterTypeError, r"owner: mode TOGGLE = 1.0; expected an int code"),
    ({"TOGGLE": True}, ParameterTypeError, "expected an int code"),
])
def test_check_modes_wants_exactly_the_declared_modes_in_range(values, error, words):
    with pytest.raises(error, match=words):
        check_modes("owner", (TOGGLE,), values)


def test_mode_values_are_canonical_and_tagged():
    assert mode_values({"B": 1, "A": 0}) == (("A", 0), ("B", 1)) == mode_values([("B", 1),
                                                                                ("A", 0)])
    assert check_modes("owner", (TOGGLE,), {"TOGGLE": 1}) == (("TOGGLE", 1),)
    assert mode_tag((("ADAPTATION", 2), ("PROJECTION", 0))) == "ADAPTATION2_PROJECTION0"
    assert mode_tag(()) == ""


# ------------------------------------------------------------------ binding

def test_binding_compiles_one_copy_per_choice_and_the_template_refuses_to_run():
    out = np.zeros(1)
    a, b = bind_modes(_toggled, (("TOGGLE_CODE", 0),)), bind_modes(_toggled, {"TOGGLE_CODE": 1})
    assert a is bind_modes(_toggled, {"TOGGLE_CODE": 0}) and a is not b
    b(0.0, out, out, out, 1e-3, out, out)
    assert out[0] == 1.0
    a(0.0, out, out, out, 1e-3, out, out)
    assert out[0] == 0.0
    assert bind_modes(_plain, ()) is _plain
    trig = np.ones(6)
    run = pack_scenario(bilateral.load_scenario("paper-fig4"))
    state, inputs, o = run.master_state0.copy(), np.zeros(21), np.zeros(6)
    with pytest.raises(ValueError, match="master_impedance_step_trig is a template: bind"):
        mi.master_impedance_step_trig(0.0, state, inputs, run.master_params, 1e-3, o, trig)
    with pytest.raises(ValueError, match="sliding_mode_step_trig is a template: bind its mode"):
        sm.sliding_mode_step_trig(0.0, np.zeros(8), np.zeros(24), run.slave_params, 1e-3, o,
                                  trig)


def test_binding_refuses_what_is_not_a_compiled_step_reading_the_mode():
    with pytest.raises(ParameterTypeError, match="bind_modes: expected a numba-compiled step"):
        bind_modes(lambda: None, {"TOGGLE_CODE": 0})
    with pytest.raises(ParameterError, match="_plain reads no global 'TOGGLE_CODE'"):
        bind_modes(_plain, {"TOGGLE_CODE": 0})


# ------------------------------------------------------------------ registration and build

def _record(name, **kw):
    fields = dict(name=name, summary="test pair", reads={}, build=lambda *a: None,
                  master_step=_toggled, slave_step=_plain)
    fields.update(kw)
    return ControllerPair(**fields)


def test_a_pair_must_read_the_modes_it_declares():
    with pytest.raises(ParameterError, match="'toggle-test': slave_step reads no global "
                                             "'TOGGLE'; expected each declared mode"):
        register_controller_pair(_record("toggle-test", slave_modes=(TOGGLE,)))
    with pytest.raises(ParameterTypeError, match="master_step's modes must be "
                                                 "bilateral.modes.Mode, got str"):
        register_controller_pair(_record("toggle-test", master_modes=("TOGGLE",)))
    assert "toggle-test" not in CONTROLLER_PAIRS


def test_check_built_wants_the_pairs_modes():
    pair = _record("toggle-test", master_modes=(Mode("TOGGLE_CODE", "toggle", ("a", "b")),))
    built = BuiltControllers(np.zeros(1), np.zeros(N_MASTER_STATE), np.zeros(1),
                             np.zeros(N_SLAVE_STATE))
    with pytest.raises(ParameterError, match="'toggle-test' master: mode TOGGLE_CODE has no"):
        check_built(pair, built)
    ok = check_built(pair, BuiltControllers(np.zeros(1), np.zeros(N_MASTER_STATE), np.zeros(1),
                                            np.zeros(N_SLAVE_STATE),
                                            master_modes={"TOGGLE_CODE": 1}))
    assert ok.modes == ((("TOGGLE_CODE", 1),), ())
    with pytest.raises(ParameterError, match="'toggle-test' slave: mode 'X' is not declared"):
        check_built(pair, BuiltControllers(np.zeros(1), np.zeros(N_MASTER_STATE), np.zeros(1),
                                           np.zeros(N_SLAVE_STATE),
                                           master_modes={"TOGGLE_CODE": 0},
                                           slave_modes={"X": 0}))


# ------------------------------------------------------------------ the built-in pairs

def test_no_mode_is_left_in_a_parameter_array():
    for layout in (mi.PARAMS, sm.PARAMS, pp.PARAMS, pf.SLAVE_PARAMS):
        names = {g[0] for g in layout.groups}
        assert not names & {"adaptation", "projection", "switching", "compensation"}


@pytest.mark.parametrize("overrides, master, slave", [
    ({}, (("ADAPTATION", 1), ("PROJECTION", 1)), (("SWITCHING", 0),)),
    ({"controllers.master.adaptation": "reference", "controllers.master.projection": False,
      "controllers.slave.switching": "saturation"},
     (("ADAPTATION", 2), ("PROJECTION", 0)), (("SWITCHING", 1),)),
    ({"kind": "position-position", "position_position": {"compensation": "coriolis"}},
     (("COMPENSATION", 1),), (("COMPENSATION", 1),)),
    ({"kind": "position-force"}, (), (("COMPENSATION", 2),)),
    ({"kind": "model-based"}, (), ()),
])
def test_the_scenario_names_the_modes_and_the_modes_name_the_loop(overrides, master, slave):
    sc = (validate_scenario({"name": "m", "controllers": overrides}) if "kind" in overrides
          else bilateral.load_scenario("paper-fig4", overrides))
    run = pack_scenario(sc)
    assert run.modes == (master, slave)
    name = specialisation_name(parts_of(sc, run.modes))
    tag = f"__m_{mode_tag(master)}__s_{mode_tag(slave)}" if master or slave else ""
    assert name.endswith(f"__paper__paper{tag}")


def test_each_choice_of_a_mode_is_its_own_loop():
    off = bilateral.load_scenario("paper-fig4", {"controllers.master.adaptation": "off"})
    paper = bilateral.load_scenario("paper-fig4")
    a = parts_of(off, pack_scenario(off).modes)
    b = parts_of(paper, pack_scenario(paper).modes)
    assert a[:4] == b[:4] and a.modes != b.modes
    assert compiled_loop(a) is not compiled_loop(b)
    assert compiled_loop(a) is compiled_loop(parts_of(off, pack_scenario(off).modes))


def test_a_batch_over_modes_gives_the_bits_of_each_run_alone():
    # one group (one compiled kernel) per choice; each run equals its own simulate, bit for bit
    runs = [bilateral.load_scenario("paper-fig4", {"simulation.duration": 0.5,
                                                   "controllers.slave.switching": sw,
                                                   "controllers.master.adaptation": ad})
            for sw, ad in (("sign", "paper"), ("saturation", "paper"), ("sign", "off"),
                           ("sign", "paper"))]
    traces = bilateral.simulate_batch(runs, workers=2)
    for scenario, trace in zip(runs, traces):
        assert np.array_equal(trace.data, bilateral.simulate(scenario).data)
    assert np.array_equal(traces[0].data, traces[3].data)
    assert not np.array_equal(traces[0].data, traces[1].data)
    assert not np.array_equal(traces[0].data, traces[2].data)


def test_the_paper_controllers_give_their_bound_step():
    run = pack_scenario(bilateral.load_scenario(
        "paper-fig4", {"controllers.master.adaptation": "reference"}))
    steps = controller_pair("proposed").steps(run.modes)
    m = mi.MasterImpedance(M_d=1.0, B_d=10.0, K_d=4.0, theta0=np.ones(6), lengths=np.ones(3),
                           adaptation="reference")
    s = sm.SlidingModeImpedance(M_d=1.0, B_d=20.0, K_d=20.0, theta=np.ones(6),
                                lengths=np.ones(3), switching="sign")
    assert m.modes == {"ADAPTATION": 2, "PROJECTION": 1} and s.modes == {"SWITCHING": 0}
    assert m.step is steps[0] and s.step is steps[1]
    with pytest.raises(ParameterError, match="adaptation: expected one of off, paper, "
                                             "reference; got 'fast'"):
        mi.MasterImpedance(M_d=1.0, B_d=10.0, K_d=4.0, theta0=np.ones(6), lengths=np.ones(3),
                           adaptation="fast")
    with pytest.raises(ParameterError, match="switching: expected one of sign, saturation"):
        sm.SlidingModeImpedance(M_d=1.0, B_d=20.0, K_d=20.0, theta=np.ones(6),
                                lengths=np.ones(3), switching="tanh")


# ------------------------------------------------------------------ the worked example

DS = {"name": "ds", "simulation": {"duration": 1.0},
      "controllers": {"kind": "damped-spring", "damped_spring": {"k": 200.0, "b": 30.0}}}


@pytest.mark.parametrize("damping", ["relative", "absolute"])
def test_the_example_pair_applies_the_law_of_its_mode(damping, examples):
    sc = validate_scenario({**DS, "controllers": {"kind": "damped-spring", "damped_spring": {
        "k": 200.0, "b": 30.0, "damping": damping}}})
    trace = bilateral.simulate(sc)
    assert trace.status == "ok"
    # ideal channel: the slave receives the master's signals of the same tick; forces of a
    # few N to rounding (a few ulps)
    v = trace.vm - trace.vs if damping == "relative" else -trace.vs
    np.testing.assert_allclose(trace.fs, 200.0 * (trace.xm - trace.xs) + 30.0 * v, rtol=0,
                               atol=1e-12)


def test_the_example_pair_sweeps_its_mode_from_the_cli(tmp_path, examples):
    scenario = tmp_path / "ds.toml"
    scenario.write_text('name = "ds"\n[simulation]\nduration = 1.0\n[controllers]\n'
                        'kind = "damped-spring"\n')
    plugin = ["--plugin", str(EXAMPLE)]
    assert main([*plugin, "run", str(scenario), "--out", str(tmp_path / "run"),
                 "--no-figures", "--set", "controllers.damped_spring.damping=absolute"]) == 0
    assert main([*plugin, "batch", str(scenario), "--sweep",
                 "controllers.damped_spring.damping=relative,absolute",
                 "--out", str(tmp_path / "batch")]) == 0
    lines = (tmp_path / "batch" / "batch.csv").read_text().splitlines()
    assert len(lines) == 3 and "relative" in lines[1] and "absolute" in lines[2]


def test_the_cli_names_a_bad_mode_by_its_key(tmp_path, capsys, examples):
    scenario = tmp_path / "ds.toml"
    scenario.write_text('name = "ds"\n[controllers]\nkind = "damped-spring"\n')
    assert main(["--plugin", str(EXAMPLE), "run", str(scenario), "--out", str(tmp_path / "r"),
                 "--no-figures", "--set", "controllers.damped_spring.damping=viscous"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "controllers.damped_spring.damping" in err[0]
    assert "viscous" in err[0] and "relative" in err[0]


def test_list_parts_shows_each_pairs_modes(capsys):
    assert main(["list", "--parts"]) == 0
    out = capsys.readouterr().out
    assert ("modes (compiled in, docs/modes.md): master adaptation (off|paper|reference), "
            "master projection (off|on), slave switching (sign|saturation)") in out
    assert "slave compensation (none|coriolis|inverse-dynamics)" in out
