"""The loop assembled per combination of parts: one compiled, cached specialisation each.

:func:`compiled_loop` returns :func:`bilateral.loop.run.run_loop` compiled with a controller
pair's steps, a channel's kernels and an operator's and environment's force kernels bound in
(see :mod:`bilateral._specialise`): the plant kernels that evaluate the forces at every RK4
stage are specialised first, then the tick's integration, then the loop. :func:`compiled_batch`
is the batch kernel calling that loop. A pair's steps, and the operator's and environment's
kernels, are bound to the scenario's modes first (:mod:`bilateral.modes`), so each
combination of modes is a specialisation too. Everything is built on first use and kept for the
process; numba's disk cache keeps the machine code between processes, under names that
identify the parts and, for a part defined outside the package, a hash of its source file
(numba's cache checks only the file that defines a function).
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import re
from pathlib import Path
from typing import NamedTuple

from numba import njit

from .._specialise import respecialise
from ..code_digest import code_digest
from ..modes import ModeValues, mode_tag
from ..channels import CHANNELS
from ..controllers import CONTROLLER_PAIRS
from ..interaction import ENVIRONMENTS, OPERATORS
from ..interaction.registry import built_modes
from . import planar_plant as _plant
from . import run as _run

_PACKAGE = Path(__file__).resolve().parent.parent
_CACHE: dict = {}


class Parts(NamedTuple):
    """The registry records one loop is compiled for, the modes of the pair's steps
    (``(master modes, slave modes)``, canonical :data:`~bilateral.modes.ModeValues`, as
    :func:`~bilateral.controllers.registry.check_built` returns them) and those of the
    operator's and environment's kernels (``(operator modes, environment modes)``, as
    :func:`~bilateral.interaction.registry.built_modes` returns them)."""

    pair: object
    channel: object
    operator: object
    environment: object
    modes: tuple[ModeValues, ModeValues] = ((), ())
    part_modes: tuple[ModeValues, ModeValues] = ((), ())

    def kernels(self) -> tuple:
        """Every compiled function the parts contribute (their identity keys the loop)."""
        return (self.pair.master_step, self.pair.slave_step, self.channel.send,
                self.channel.receive, self.operator.drive, self.operator.force,
                self.environment.force) + (
                    () if self.channel.decode is None else (self.channel.decode,)) + (
                    () if self.channel.end_tick is None else (self.channel.end_tick,))


def parts_of(scenario, modes: tuple[ModeValues, ModeValues] = ((), ())) -> Parts:
    """The registered parts a validated scenario names (its channel composed with its
    ``[mapping]``), with the pair's ``modes`` (those of its built controllers,
    :attr:`~bilateral.controllers.registry.BuiltControllers.modes`) and the operator's and
    environment's modes for the scenario (:func:`part_modes_of`)."""
    from ..mapping.channel import channel_of  # the channel, composed with [mapping]

    op = OPERATORS.get(scenario.operator.kind)
    env = ENVIRONMENTS.get(scenario.environment.kind)
    return Parts(CONTROLLER_PAIRS.get(scenario.controllers.kind), channel_of(scenario), op, env,
                 modes, part_modes_of(scenario))


def part_modes_of(scenario) -> tuple[ModeValues, ModeValues]:
    """``(operator modes, environment modes)`` of a validated scenario
    (:func:`~bilateral.interaction.registry.built_modes`)."""
    return (built_modes(OPERATORS.get(scenario.operator.kind), scenario),
            built_modes(ENVIRONMENTS.get(scenario.environment.kind), scenario))


@functools.lru_cache(maxsize=None)
def _outside_file(py) -> Path | None | bool:
    """``False`` for a function defined in this package, else the resolved path of its source
    file (``None`` if it has none). Kept per function: resolving paths is most of the cost of
    finding an already compiled loop."""
    source = inspect.getsourcefile(py)
    path = Path(source).resolve() if source else None
    if path is not None and _PACKAGE in path.parents:
        return False
    return path


def _source_tag(*funcs) -> str:
    """Empty for functions of this package (the package's source hash keys the cache folder),
    else a hash of the files that define them and of the functions' own code (so that a part
    redefined in the same file, or in a notebook, never picks up another's cached loop)."""
    h = hashlib.sha1()
    outside = False
    for f in funcs:
        py = getattr(f, "py_func", f)
        path = _outside_file(py)
        if path is False:
            continue
        outside = True
        if path is not None and path.is_file():
            h.update(path.read_bytes())
        h.update(code_digest(py.__code__).encode())  # nested code objects too
    return "_" + h.hexdigest()[:10] if outside else ""


def _ident(name: str) -> str:
    return re.sub(r"\W", "_", name)


def _tag(*records_and_funcs) -> str:
    names = [_ident(r.name) for r in records_and_funcs if hasattr(r, "name")]
    return "__".join(names)


def _modes_tag(parts: Parts) -> str:
    """``__m_<master modes>__s_<slave modes>`` (:func:`~bilateral.modes.mode_tag`), empty
    without modes, then the operator's and environment's (:func:`part_modes_tag`)."""
    m, s = parts.modes
    return (f"__m_{mode_tag(m)}__s_{mode_tag(s)}" if m or s else "") + part_modes_tag(
        *parts.part_modes)


def part_modes_tag(operator_modes: ModeValues, environment_modes: ModeValues) -> str:
    """``__o_<operator modes>`` and ``__e_<environment modes>``, each empty without modes."""
    return ((f"__o_{mode_tag(operator_modes)}" if operator_modes else "")
            + (f"__e_{mode_tag(environment_modes)}" if environment_modes else ""))


def specialisation_name(parts: Parts) -> str:
    """Identifier of the loop compiled for ``parts``."""
    return (f"run_loop__{_tag(parts.pair, parts.channel, parts.operator, parts.environment)}"
            f"{_modes_tag(parts)}{_source_tag(*parts.kernels())}")


def _compile(template, name, options, **rebind):
    # keyed by the bound kernels themselves, which the key keeps alive: an ``id`` of a freed
    # object can be taken by another
    key = (name, template, tuple(sorted(rebind.items(), key=lambda kv: kv[0])))
    func = _CACHE.get(key)
    if func is None:
        func = njit(cache=True, **options)(respecialise(template, name, **rebind))
        _CACHE[key] = func
    return func


def _plant_kernels(operator, environment, part_modes=((), ())) -> dict:
    """The plant kernels of one operator and environment, their kernels bound to
    ``part_modes`` (``(operator modes, environment modes)``): stage accelerations (inlined
    into the RK4 step), the RK4 step, the plant's derivative and the drive's cache; and the
    bound kernels."""
    tag = (f"{_tag(operator, environment)}{part_modes_tag(*part_modes)}"
           f"{_source_tag(operator.drive, operator.force, environment.force)}")
    drive, op_force = operator.kernels(part_modes[0])
    (env_force,) = environment.kernels(part_modes[1])
    forces = {"operator_force": op_force, "environment_force": env_force}
    stage = _compile(_plant._stage_qdd, f"_stage_qdd__{tag}", {"inline": "always"}, **forces)
    rk4 = _compile(_plant.rk4_step, f"rk4_step__{tag}", {"inline": "always"}, _stage_qdd=stage)
    rhs = _compile(_plant.plant_rhs, f"plant_rhs__{tag}", {}, **forces)
    alpha_at = _compile(_run._alpha_at, f"_alpha_at__{tag}", {"inline": "always"},
                        operator_drive=drive)
    integrate = _compile(_run._integrate_tick, f"_integrate_tick__{tag}", {"inline": "always"},
                         rk4_step=rk4, plant_rhs=rhs, _alpha_at=alpha_at)
    return {"rhs": rhs, "alpha_at": alpha_at, "integrate": integrate, "tag": tag,
            "drive": drive, **forces}


def compiled_loop(parts: Parts):
    """:func:`~bilateral.loop.run.run_loop` compiled for ``parts``."""
    k = _plant_kernels(parts.operator, parts.environment, parts.part_modes)
    master_step, slave_step = parts.pair.steps(parts.modes)
    name = specialisation_name(parts)
    through = _compile(_run._through_channel,
                       name.replace("run_loop__", "_through_channel__", 1), {"inline": "always"},
                       channel_send=parts.channel.send, channel_receive=parts.channel.receive,
                       channel_decode=parts.channel.decoder)
    return _compile(_run.run_loop, name, {}, master_step=master_step, slave_step=slave_step,
                    _through_channel=through,
                    channel_end_tick=parts.channel.finisher,
                    operator_force=k["operator_force"],
                    environment_force=k["environment_force"],
                    _alpha_at=k["alpha_at"], _integrate_tick=k["integrate"])


def compiled_batch(parts: Parts):
    """:func:`~bilateral.loop.run.run_batch` calling :func:`compiled_loop` of ``parts``."""
    name = specialisation_name(parts).replace("run_loop__", "run_batch__", 1)
    return _compile(_run.run_batch, name, {"parallel": True}, run_loop=compiled_loop(parts))


def compiled_plant_rhs(operator, environment, part_modes=((), ())):
    """:func:`~bilateral.loop.planar_plant.plant_rhs_into` compiled for an operator and an
    environment (registry records) and their modes (``(operator modes, environment
    modes)``)."""
    k = _plant_kernels(operator, environment, part_modes)
    return _compile(_plant.plant_rhs_into, f"plant_rhs_into__{k['tag']}", {},
                    plant_rhs=k["rhs"], operator_drive=k["drive"])


def loop_for(scenario, modes: tuple[ModeValues, ModeValues]):
    """The compiled loop of a validated scenario's parts and its pair's ``modes``."""
    return compiled_loop(parts_of(scenario, modes))
