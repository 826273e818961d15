"""The chain loop's pairs take their modes compiled in (bilateral.modes), as the planar pairs
do: declared on the record, coded by the builder, bound by the assembly with the dimensions,
one compiled loop per choice, and never packed into the parameter arrays."""

from __future__ import annotations

import numpy as np
import pytest

import bilateral
from bilateral.compare import with_controller
from bilateral.controllers.nd import ND_PAIRS, NdBuilt, NdControllerPair, register_nd_pair
from bilateral.controllers.nd import position_force as nd_pf
from bilateral.controllers.nd import position_position as nd_pp
from bilateral.controllers.nd import proposed as nd_proposed
from bilateral.controllers.nd.registry import check_nd_built
from bilateral.errors import ParameterError, ParameterTypeError
from bilateral.loop.nd import loop_of, pack_nd
from bilateral.loop.nd.assembly import modes_tag
from bilateral.modes import Mode

SHORT = {"simulation.duration": 0.05}


def _puma(**overrides):
    return bilateral.load_scenario("puma560-fig4", {**SHORT, **overrides})


@pytest.mark.parametrize("scenario, master, slave", [
    (lambda: _puma(), (("ADAPTATION", 1), ("PROJECTION", 1)), (("SWITCHING", 0),)),
    (lambda: _puma(**{"controllers.master.adaptation": "off",
                      "controllers.master.projection": False,
                      "controllers.slave.switching": "saturation"}),
     (("ADAPTATION", 0), ("PROJECTION", 0)), (("SWITCHING", 1),)),
    (lambda: with_controller(_puma(), "model-based"),
     (("ADAPTATION", 0), ("PROJECTION", 0)), (("SWITCHING", 0),)),
    (lambda: with_controller(_puma(), "position-position", overrides={
        "controllers.position_position.compensation": "coriolis"}),
     (("COMPENSATION", 1),), (("COMPENSATION", 1),)),
    (lambda: with_controller(_puma(), "position-force"), (("GRAVITY", 0),),
     (("COMPENSATION", 2),)),
    (lambda: with_controller(_puma(**{"master.gravity": True}), "position-force"),
     (("GRAVITY", 1),), (("COMPENSATION", 2),)),
    (lambda: with_controller(_puma(), "four-channel"), (), ()),
])
def test_the_scenario_codes_the_modes_and_the_modes_name_the_loop(scenario, master, slave):
    run = pack_nd(scenario())
    assert (run.built.master_modes, run.built.slave_modes) == (master, slave)
    tag = modes_tag(run.built)
    assert tag == (f"__m_{'_'.join(f'{k}{v}' for k, v in master)}"
                   f"__s_{'_'.join(f'{k}{v}' for k, v in slave)}" if master or slave else "")
    assert tag in loop_of(run).py_func.__name__


def test_no_mode_travels_in_the_parameter_arrays():
    for layout in (nd_proposed.master_params(3, 6), nd_proposed.slave_params(3, 6),
                   nd_pp.params(3, 6), nd_pf.master_params(3, 6), nd_pf.slave_params(3, 6)):
        assert not {"adaptation", "projection", "switching", "compensation", "gravity"} & set(
            layout.offset)


# slow: simulates the adaptation-off chain loop, which only the slow checks of
# tests/nd/test_closed_loop.py share (a minute of compilation on a cold cache); the default
# suite checks that each choice names its own loop below, without compiling one
@pytest.mark.slow
@pytest.mark.timeout(1200)  # compiles chain loops: ~2 CPU min each from an empty cache
def test_each_choice_is_its_own_loop_and_changes_what_the_step_does():
    paper, off = _puma(), _puma(**{"controllers.master.adaptation": "off"})
    a, b = pack_nd(paper), pack_nd(off)
    assert loop_of(a).py_func.__name__ != loop_of(b).py_func.__name__
    # with the adaptation off the estimate stays at the nominal base parameters, bit for bit
    # (exact: no update runs); with the printed law it moves
    theta_off = bilateral.simulate(off)["theta"]
    theta_paper = bilateral.simulate(paper)["theta"]
    assert np.array_equal(theta_off, np.broadcast_to(theta_off[0], theta_off.shape))
    assert not np.array_equal(theta_paper[-1], theta_paper[0])


def test_the_step_templates_refuse_to_run_unbound():
    z = np.zeros(64)
    with pytest.raises(ValueError, match="nd_master_impedance_step is a template: bind its "
                                         "modes"):
        nd_proposed.nd_master_impedance_step(0.0, z, z, z, 1e-3, z, None)
    with pytest.raises(ValueError, match="nd_sliding_mode_step is a template: bind its mode"):
        nd_proposed.nd_sliding_mode_step(0.0, z, z, z, 1e-3, z, None)
    with pytest.raises(ValueError, match="position-position steps are templates: bind their "
                                         "mode COMPENSATION"):
        nd_pp._command_into(z, z, z, z, None, z)
    with pytest.raises(ValueError, match="nd_pf_master_step is a template: bind its mode "
                                         "GRAVITY"):
        nd_pf.nd_pf_master_step(0.0, z, z, z, 1e-3, z, None)


def test_the_operators_mode_names_the_chain_loop(tmp_path):
    csv = tmp_path / "path.csv"
    csv.write_text("t,x,y\n0.0,0.0,0.0\n1.0,0.02,0.0\n")
    runs = [pack_nd(bilateral.load_scenario("contact-wall", {
        **SHORT, "master.robot": "planar3r-chain", "slave.robot": "planar3r-chain",
        "environment": {"kind": "paper"}, "operator": op}))
        for op in ({"kind": "human-arm"}, {"kind": "human-arm", "path": str(csv)})]
    assert [r.force_parts["operator"][3] for r in runs] == [(("MOTION", 0),), (("MOTION", 1),)]
    names = [loop_of(r).py_func.__name__ for r in runs]
    assert "__human_arm__o_MOTION0__paper__" in names[0]
    assert "__human_arm__o_MOTION1__paper__" in names[1]


def _pair(**kw):
    base = dict(name="nd-modes-test", summary="s", build=lambda *a: None,
                master_step=nd_pp.nd_pp_master_step, slave_step=nd_pp.nd_pp_slave_step,
                helpers={"_command": nd_pp._command_into})
    return NdControllerPair(**{**base, **kw})


def test_registration_checks_the_declared_modes():
    with pytest.raises(ParameterError, match="chain controller pair 'nd-modes-test': "
                                             "master_step reads no global 'TOGGLE'"):
        register_nd_pair(_pair(master_modes=(Mode("TOGGLE", "toggle", ("a", "b")),)))
    with pytest.raises(ParameterTypeError, match="slave_step's modes must be "
                                                 "bilateral.modes.Mode, got str"):
        register_nd_pair(_pair(slave_modes=("COMPENSATION",)))
    assert "nd-modes-test" not in ND_PAIRS


def test_a_builder_must_code_every_declared_mode():
    pair = ND_PAIRS.get("position-position")
    z = np.zeros(1)
    with pytest.raises(ParameterError, match="chain controller pair 'position-position' "
                                             "master: mode COMPENSATION has no code"):
        check_nd_built(pair, NdBuilt(z, z, z, z))
    with pytest.raises(ParameterError, match="slave: mode COMPENSATION = 3; expected a code "
                                             "from 0 to 2"):
        check_nd_built(pair, NdBuilt(z, z, z, z, master_modes={"COMPENSATION": 0},
                                     slave_modes={"COMPENSATION": 3}))
