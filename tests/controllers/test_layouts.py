"""The declared layouts of the controllers' vectors: generated offsets, packing, documentation."""

import importlib

import numpy as np
import pytest

import bilateral
from bilateral.compare import with_controller
from bilateral.controllers import common, layout
from bilateral.controllers.layout import Layout, with_layouts
from bilateral.controllers.slave_sliding_mode import _switch, switch_function
from bilateral.errors import ParameterError
from bilateral.simulate import pack_scenario

# every pair, with the module(s) that declare its parameter layouts (master's, slave's)
PAIRS = {
    "proposed": ("master_impedance", "PARAMS", "slave_sliding_mode", "PARAMS"),
    "model-based": ("model_based", "PARAMS", "model_based", "PARAMS"),
    "position-position": ("position_position", "PARAMS", "position_position", "PARAMS"),
    "position-force": ("position_force", "MASTER_PARAMS", "position_force", "SLAVE_PARAMS"),
    "four-channel": ("four_channel", "PARAMS", "four_channel", "PARAMS"),
}

SMALL = Layout("test vector", (("a", 1, "a scalar [m]"), ("M", 9, "a 3x3 matrix [kg]"),
                               ("v", 3, "a vector [m/s]")))


def _module(name):
    return importlib.import_module(f"bilateral.controllers.{name}")


def test_offsets_and_slices_follow_the_declaration():
    assert SMALL.offset == {"a": 0, "M": 1, "v": 10} and SMALL.size == 13
    assert SMALL.slice("v") == slice(10, 13)
    inner = Layout("inner", (("b", 2, "two [-]"),), base=5)
    assert inner.offset == {"b": 5} and inner.slice("b") == slice(5, 7) and inner.size == 2


def test_pack_places_each_group_row_major():
    m = np.arange(9.0).reshape(3, 3)
    p = SMALL.pack(v=[7.0, 8.0, 9.0], a=2, M=m)
    assert p.dtype == np.float64 and p.shape == (13,)
    assert p[SMALL.slice("a")].tolist() == [2.0]
    assert np.array_equal(p[SMALL.slice("M")].reshape(3, 3), m)
    assert p[SMALL.slice("v")].tolist() == [7.0, 8.0, 9.0]


def test_pack_rejects_a_wrong_width():
    with pytest.raises(ParameterError, match=r"test vector: M has 3 values \(shape \(3,\)\); "
                                             r"expected 9"):
        SMALL.pack(a=1.0, M=[1.0, 2.0, 3.0], v=[0.0, 0.0, 0.0])


def test_pack_rejects_an_unknown_or_missing_group():
    with pytest.raises(ParameterError, match=r"test vector: 'w' is not a group; expected one "
                                             r"of a, M, v"):
        SMALL.pack(a=1.0, M=np.eye(3), v=np.zeros(3), w=1.0)
    with pytest.raises(ParameterError, match=r"test vector: no value for 'v'; expected a value "
                                             r"for every group"):
        SMALL.pack(a=1.0, M=np.eye(3))


def test_group_names_must_not_repeat():
    with pytest.raises(ParameterError, match=r"twice: group names repeat in \['a', 'a'\]; "
                                             r"expected each name once"):
        Layout("twice", (("a", 1, ""), ("a", 2, "")))


def test_a_sub_layout_lives_inside_its_group():
    state = layout.MASTER_STATE_LAYOUT
    rx = common.RECEIVED
    assert rx.base == layout.MASTER_STATE_OWN
    assert rx.offset["x"] == layout.MASTER_STATE_OWN
    assert rx.offset["started"] + 1 <= state.size
    with pytest.raises(ParameterError, match=r"too big: needs 8 entries; expected at most 7 "
                                             r"\(the master controller state's 'own'\)"):
        state.sub("own", "too big", (("z", 8, ""),))


def test_controller_state_slots_stay_out_of_the_logged_groups():
    from bilateral.controllers import master_impedance, slave_sliding_mode

    for sub in (common.RECEIVED, master_impedance.STATE):
        lo = min(sub.offset.values())
        hi = max(sub.offset[k] + sub.width[k] for k in sub.offset)
        assert layout.MASTER_STATE_OWN <= lo and hi <= layout.N_MASTER_STATE
    sub = slave_sliding_mode.STATE
    assert layout.SLAVE_STATE_OWN <= sub.offset["integral"]
    assert sub.offset["integral"] + 3 <= layout.N_SLAVE_STATE


@pytest.mark.parametrize("kind", sorted(PAIRS))
def test_every_pair_packs_its_declared_layouts(kind):
    mod_m, name_m, mod_s, name_s = PAIRS[kind]
    lay_m, lay_s = getattr(_module(mod_m), name_m), getattr(_module(mod_s), name_s)
    scenario = with_controller(bilateral.load_scenario("paper-fig4"), kind)
    run = pack_scenario(scenario)
    assert run.master_params.shape == (lay_m.size,)
    assert run.slave_params.shape == (lay_s.size,)
    for lay, p in ((lay_m, run.master_params), (lay_s, run.slave_params)):
        # the groups tile the vector: nothing is left between or after them
        ends = sorted((lay.offset[k], lay.offset[k] + lay.width[k]) for k in lay.offset)
        assert ends[0][0] == 0 and ends[-1][1] == lay.size
        assert all(a[1] == b[0] for a, b in zip(ends, ends[1:]))
        if "M_d" in lay.offset:  # M_d_inv is the inverse of M_d (to rounding)
            md = p[lay.slice("M_d")].reshape(3, 3)
            mdi = p[lay.slice("M_d_inv")].reshape(3, 3)
            assert np.allclose(md @ mdi, np.eye(3), atol=1e-12)
        if "theta" in lay.offset:
            assert np.all(p[lay.slice("theta")] > 0)  # base parameters of a real arm
        for code in ("adaptation", "switching", "compensation"):
            if code in lay.offset:  # an option's index, an exact small integer
                value = p[lay.offset[code]]
                assert value == int(value) and 0 <= value <= 2


DOCUMENTED = {
    "master_impedance": ("PARAMS", "STATE"),
    "slave_sliding_mode": ("PARAMS", "STATE"),
    "model_based": ("PARAMS",),
    "position_position": ("PARAMS",),
    "position_force": ("MASTER_PARAMS", "SLAVE_PARAMS"),
    "four_channel": ("PARAMS",),
    "common": ("RECEIVED",),
    "layout": ("MASTER_IN", "MASTER_OUT", "SLAVE_IN", "SLAVE_OUT", "MASTER_STATE_LAYOUT",
               "SLAVE_STATE_LAYOUT"),
}


@pytest.mark.parametrize("module", sorted(DOCUMENTED))
def test_module_docstrings_list_their_layouts(module):
    mod = _module(module)
    for name in DOCUMENTED[module]:
        assert getattr(mod, name).describe() in mod.__doc__, name


def test_described_entries_carry_offsets_and_meaning():
    text = SMALL.describe()
    assert text.startswith("Test vector (float64, 13 entries):")
    assert "- ``[1:10]`` ``M``: a 3x3 matrix [kg]" in text
    assert with_layouts(None, SMALL) is None


def test_generated_offsets_are_plain_ints():
    # numba freezes module-level ints as compile-time constants; anything else would be read
    # at run time
    from bilateral.controllers import master_impedance as mi, slave_sliding_mode as sm

    for mod in (mi, sm):
        for name in ("_MD", "_BD", "_KD", "_MDI", "_KIN", "N_PARAMS"):
            assert type(getattr(mod, name)) is int
    for name in ("MASTER_IN_X", "SLAVE_IN_AM", "MASTER_OUT_AM", "SLAVE_OUT_S", "MASTER_STATE_OWN",
                 "SLAVE_STATE_OWN"):
        assert type(getattr(layout, name)) is int


def test_the_switch_function_is_the_steps_and_cannot_raise():
    # one body, compiled with error_model="numpy" so that the step needs no reference counting
    for switching in (0, 1):
        for s in (-1.0, -0.01, 0.0, 0.004, 2.0):
            assert switch_function(s, switching, 0.05) == _switch(s, switching, 0.05)
    assert switch_function(0.5, 1, 0.0) == 1.0  # no ZeroDivisionError (phi > 0 is validated)
