"""Every mistake in defining a part is refused at registration, in one line naming the part."""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest
from numba import njit

from bilateral.channels import (
    CHANNELS, Channel, ChannelSetup, ChannelSpec, DirectionSetup, build_channel, register_channel)
from bilateral.controllers import (
    CONTROLLER_PAIRS, CONTROLLER_TABLES, BuiltControllers, ControllerPair, ControllerTable,
    register_controller_pair)
from bilateral.controllers.registry import check_built
from bilateral.errors import ParameterError, ParameterTypeError
from bilateral.interaction import (
    ENVIRONMENTS, OPERATORS, Environment, EnvironmentSpec, Operator, OperatorSpec,
    register_environment, register_operator)
from bilateral.registry import Registry
from bilateral.specs import Spec


@pytest.fixture(autouse=True)
def restored():
    registries = (CONTROLLER_PAIRS, CONTROLLER_TABLES, CHANNELS, OPERATORS, ENVIRONMENTS)
    saved = [r.snapshot() for r in registries]
    yield
    for r, s in zip(registries, saved):
        r.restore(s)


@njit
def step(t, state, inputs, params, dt, out, meas):
    out[0] = 0.0


@njit
def short_step(t, state, inputs, params, dt, out):
    out[0] = 0.0


def py_step(t, state, inputs, params, dt, out, meas):
    pass


class Table(Spec):
    gain: float = 1.0


def pair(**changes):
    fields = dict(name="test-pair", summary="s", reads={"test_table": None},
                  build=lambda *a: None, master_step=step, slave_step=step,
                  tables=(ControllerTable("test_table", Table),))
    fields.update(changes)
    return ControllerPair(**fields)


def test_registry_names_and_lookups():
    reg = Registry("thing", "things.kind")

    class R:
        def __init__(self, name):
            self.name = name

    reg.register(R("a-b"))
    with pytest.raises(ParameterError, match="thing 'a-b': is registered already"):
        reg.register(R("a-b"))
    with pytest.raises(ParameterError, match="thing name: expected a non-empty word"):
        reg.register(R("two words"))
    with pytest.raises(ParameterTypeError, match="expected a record with a string name"):
        reg.register(object())
    with pytest.raises(ParameterError, match=r"things.kind: unknown thing 'a-c' \(did you mean "
                                             r"'a-b'\?\); expected one of a-b"):
        reg.get("a-c")


def test_a_controller_pair_is_checked_at_registration():
    with pytest.raises(ParameterTypeError, match="expected a ControllerPair"):
        register_controller_pair("proposed")
    with pytest.raises(ParameterTypeError, match="master_step must be a numba-compiled"):
        register_controller_pair(pair(master_step=py_step))
    with pytest.raises(ParameterError, match=r"slave_step takes \(t, state, inputs, params, "
                                             r"dt, out\); expected 7 parameters"):
        register_controller_pair(pair(slave_step=short_step))
    with pytest.raises(ParameterTypeError, match="build must be callable"):
        register_controller_pair(pair(build=3))
    with pytest.raises(ParameterTypeError, match="spec must be a subclass of bilateral.specs"):
        register_controller_pair(pair(tables=(ControllerTable("test_table", dict),)))
    with pytest.raises(ParameterError, match="'kind' is the pair's selector"):
        register_controller_pair(pair(tables=(ControllerTable("kind", Table),),
                                      reads={"kind": None}))
    with pytest.raises(ParameterError, match="is registered already with another spec"):
        register_controller_pair(pair(tables=(ControllerTable("master", Table),),
                                      reads={"master": None}))
    with pytest.raises(ParameterError, match=r"reads \[controllers.nowhere\], which no pair "
                                             "registers"):
        register_controller_pair(pair(reads={"nowhere": None}))
    with pytest.raises(ParameterError, match="reads 'K' of \\[controllers.master\\], which has "
                                             "no such key"):
        register_controller_pair(pair(reads={"master": ("K",)}, tables=()))
    with pytest.raises(ParameterError, match="controller pair 'proposed': is registered already"):
        register_controller_pair(pair(name="proposed"))


def test_a_builder_that_returns_the_wrong_shapes_is_named():
    p = pair()
    bad = BuiltControllers(np.zeros(1), np.zeros(3), np.zeros(1), np.zeros(8))
    with pytest.raises(ParameterError, match="'test-pair': build returned master_state0 of "
                                             "shape"):
        check_built(p, bad)
    bad = BuiltControllers(np.array([np.nan]), np.zeros(16), np.zeros(1), np.zeros(8))
    with pytest.raises(ParameterError, match="master_params that is not a finite 1-D array"):
        check_built(p, bad)


@njit
def send(k, buf, cs, packet, ip, fp):
    buf[0, 0] = packet[0]


@njit
def receive(k, buf, cs, ip, fp):
    return 0


class DemoChannelSpec(ChannelSpec):
    kind: Literal["test-channel"] = "test-channel"


def channel(**changes):
    fields = dict(name="test-channel", summary="s", spec=DemoChannelSpec,
                  build=lambda spec, sim: None, send=send, receive=receive)
    fields.update(changes)
    return Channel(**fields)


def test_a_channel_is_checked_at_registration():
    with pytest.raises(ParameterTypeError, match="expected a Channel"):
        register_channel("ideal")
    with pytest.raises(ParameterError, match="channel 'test-channel': receive takes"):
        register_channel(channel(receive=send))
    with pytest.raises(ParameterTypeError, match="spec must be a subclass of ChannelSpec"):
        register_channel(channel(spec=Table))
    with pytest.raises(ParameterError, match="its spec's kind must default to 'other'"):
        register_channel(channel(name="other"))


def test_a_channel_builder_with_no_rows_is_named():
    empty = DirectionSetup(rows=0, int_state=1, ip=np.zeros(0), fp=np.zeros(0))
    register_channel(channel(build=lambda spec, sim: ChannelSetup(empty, empty)))
    with pytest.raises(ParameterError, match="channel 'test-channel': build returned rows = 0"):
        build_channel(DemoChannelSpec(), None)


@njit
def drive(t, p):
    return 0.0, 0.0, 0.0


@njit
def force(a, x, xd, p):
    return 0.0, 0.0, 0.0


class DemoOperatorSpec(OperatorSpec):
    kind: Literal["test-op"] = "test-op"


class DemoEnvironmentSpec(EnvironmentSpec):
    kind: Literal["test-env"] = "test-env"


def test_operators_and_environments_are_checked_at_registration():
    op = dict(name="test-op", summary="s", spec=DemoOperatorSpec, build=lambda s: None,
              drive=drive, force=force)
    with pytest.raises(ParameterTypeError, match="expected an Operator"):
        register_operator("paper")
    with pytest.raises(ParameterError, match=r"operator 'test-op': drive takes \(a, x, xd, p\); "
                                             r"expected 2 parameters \(t, params\)"):
        register_operator(Operator(**{**op, "drive": force}))
    with pytest.raises(ParameterTypeError, match="spec must be a subclass of OperatorSpec"):
        register_operator(Operator(**{**op, "spec": DemoEnvironmentSpec}))
    register_operator(Operator(**op))
    assert "test-op" in OPERATORS
    env = dict(name="test-env", summary="s", spec=DemoEnvironmentSpec, build=lambda s: None,
               force=force)
    with pytest.raises(ParameterTypeError, match="expected an Environment"):
        register_environment("paper")
    with pytest.raises(ParameterTypeError, match="force must be a numba-compiled function"):
        register_environment(Environment(**{**env, "force": lambda t, x, xd, p: None}))
    with pytest.raises(ParameterError, match="its spec's kind must default to 'test-other'"):
        register_environment(Environment(**{**env, "name": "test-other"}))


def test_a_restored_registry_rebuilds_the_schema_it_was_derived_from():
    # restoring and registering something else must not reuse the schema of what was there
    from bilateral.scenario import controllers_model

    before = CONTROLLER_PAIRS.snapshot(), CONTROLLER_TABLES.snapshot()
    register_controller_pair(pair(name="pair-a", tables=(ControllerTable("ta", Table),),
                                  reads={"ta": None}))
    assert "ta" in controllers_model().model_fields
    CONTROLLER_PAIRS.restore(before[0])
    CONTROLLER_TABLES.restore(before[1])
    register_controller_pair(pair(name="pair-b", tables=(ControllerTable("tb", Table),),
                                  reads={"tb": None}))
    fields = controllers_model().model_fields
    assert "tb" in fields and "ta" not in fields


def test_a_refused_pair_leaves_no_table_behind():
    with pytest.raises(ParameterError, match="expected a non-empty word"):
        register_controller_pair(pair(name="two words", tables=(ControllerTable("tz", Table),),
                                      reads={"tz": None}))
    assert "tz" not in CONTROLLER_TABLES


def test_an_environment_whose_builder_returns_nothing_is_named():
    import bilateral
    from bilateral.errors import ScenarioError  # noqa: F401  (the same family of errors)

    register_environment(Environment(name="test-env", summary="s", spec=DemoEnvironmentSpec,
                                     build=lambda s: None, force=force))
    sc = bilateral.load_scenario("paper-fig4", {"simulation.duration": 0.01,
                                                "environment": {"kind": "test-env"}})
    with pytest.raises(ParameterError, match="environment 'test-env': build returned NoneType "
                                             "None; expected a finite 1-D array"):
        bilateral.simulate(sc)


def test_a_kernel_the_loop_cannot_compile_is_one_line_naming_the_parts():
    import bilateral

    @njit
    def two_components(t, x, xd, p):
        return 0.0, 0.0  # a wrench has three

    register_environment(Environment(name="test-env", summary="s", spec=DemoEnvironmentSpec,
                                     build=lambda s: np.zeros(1), force=two_components))
    sc = bilateral.load_scenario("paper-fig4", {"simulation.duration": 0.01,
                                                "environment": {"kind": "test-env"}})
    with pytest.raises(ParameterError, match="environment.kind = 'test-env': the loop could "
                                             "not be compiled with these parts") as err:
        bilateral.simulate(sc)
    assert "\n" not in str(err.value)
