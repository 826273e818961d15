"""A scenario with chain arms packed for the dimension-generic loop, and run in spans."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba.core.errors import NumbaError

from ...channels import CHANNELS, ChannelSetup, build_channel
from ...controllers.nd import ND_PAIRS
from ...controllers.nd.registry import check_nd_built
from ...controllers.nd.arm import NdArm, make_nd_arm
from ...errors import ParameterError
from ...mapping.channel import channel_of as mapped_channel_of, setup_of as mapping_setup
from ...plants import build_arms
from ...robots.chain_arms import ChainArms
from ...trace_layout_nd import column_names_for
from ..spans import STATUS_INTERRUPTED, compile_failure, span_ticks
from ..status import STATUS_OK
from .assembly import Dims, compiled_nd_loop, nd_work
from .forces import nd_force_parts
from .status import SINGULAR_PIVOT


class NdRun(NamedTuple):
    """Everything the dimension-generic loop needs for one scenario."""

    names: tuple
    n_steps: int
    dt: float
    substeps: int
    log_every: int
    max_speed: float
    y0: np.ndarray
    master: ChainArms
    slave: ChainArms
    dims: Dims
    force_parts: dict
    built: object
    chan: ChannelSetup
    pair: object
    channel: object

    @property
    def n_rows(self) -> int:
        """Rows of a complete log (``n_steps // log_every + 1``)."""
        return self.n_steps // self.log_every + 1

    @property
    def columns(self) -> list[str]:
        """The trace's column names for these dimensions."""
        d, nm, ns, bm, _ = self.dims
        return column_names_for(nm, ns, d, bm)

    @property
    def grid(self) -> tuple:
        return (self.n_steps, self.dt, self.substeps, self.log_every, self.max_speed,
                SINGULAR_PIVOT)


def _chain(scenario, side) -> ChainArms:
    arms = build_arms(getattr(scenario, side))
    if not isinstance(arms, ChainArms):
        other = "slave" if side == "master" else "master"
        raise ParameterError(
            f"{side}.robot: 'planar3r' (the closed form) runs only with another 'planar3r'; the "
            f"{other} is a chain arm: expected robot = 'planar3r-chain' (the same arm through "
            "the generic kernels) or a chain arm")
    return arms


def pack_nd(scenario) -> NdRun:
    """Build the arms, the controllers, the operator, environment and channel of a scenario
    whose arms are chain arms.

    Raises
    ------
    ParameterError
        One line naming the key: a closed-form arm with a chain arm, tasks of different
        dimensions, a controller pair, operator or environment not available on chain arms or
        for this task dimension, or a controller setting the chain version refuses.
    """
    master, slave = _chain(scenario, "master"), _chain(scenario, "slave")
    if master.task_dim != slave.task_dim:
        raise ParameterError(
            f"slave.task: the slave's task {slave.nominal.task!r} has {slave.task_dim} "
            f"dimensions and the master's {master.nominal.task!r} {master.task_dim}; expected "
            "tasks of the same dimension")
    kind = scenario.controllers.kind
    if kind not in ND_PAIRS:
        raise ParameterError(
            f"controllers.kind: {kind!r} has no version for chain arms yet; expected one of "
            f"{', '.join(ND_PAIRS.names())}")
    pair = ND_PAIRS.get(kind)
    if CHANNELS.get(scenario.channel.kind).end_tick is not None:
        raise ParameterError(
            f"channel.kind: {scenario.channel.kind!r} exchanges state between the sides at the "
            "end of each tick, which the loop of chain arms does not do yet; expected a "
            "channel without it (ideal, delay, network) or planar3r arms")
    if CHANNELS.get(scenario.channel.kind).decode is not None:
        raise ParameterError(
            f"channel.kind: {scenario.channel.kind!r} decodes what each side receives with that "
            "side's own measurements, which the loop of chain arms does not do yet; expected "
            "a channel without it (ideal, delay, network) or planar3r arms")
    dims = Dims(master.task_dim, master.dof, slave.dof, master.nominal.base.count,
                slave.nominal.base.count)
    sim = scenario.simulation
    return NdRun(
        names=(kind, scenario.channel.kind, scenario.operator.kind, scenario.environment.kind),
        n_steps=sim.n_steps, dt=float(sim.dt), substeps=int(sim.substeps),
        log_every=int(sim.log_every), max_speed=float(sim.max_joint_speed),
        y0=np.concatenate([master.q0, master.qd0, slave.q0, slave.qd0]), master=master,
        slave=slave, dims=dims, force_parts=nd_force_parts(scenario, dims.d),
        built=check_nd_built(pair, pair.build(scenario, master, slave)),
        chan=mapping_setup(scenario, build_channel(scenario.channel, sim, seed=scenario.seed),
                           dims.d),
        pair=pair, channel=mapped_channel_of(scenario))


def loop_of(run: NdRun):
    """The compiled loop of a packed run."""
    return compiled_nd_loop(run.pair, run.channel, run.force_parts, run.dims, run.built)


def loop_args(run: NdRun) -> tuple:
    """``(grid, plant, forces, ctrl, chan, work)`` with fresh arms, states and buffers."""
    b = run.built
    ms, sm = run.chan
    plant = (make_nd_arm(run.master), make_nd_arm(run.slave))
    forces = (run.force_parts["operator"][2], run.force_parts["environment"][2])
    ctrl = (b.master_params, b.master_state0.copy(), b.slave_params, b.slave_state0.copy())
    chan = (ms.rows, ms.int_state, ms.ip, ms.fp, sm.rows, sm.int_state, sm.ip, sm.fp)
    return run.grid, plant, forces, ctrl, chan, nd_work(run.dims, run.y0, run.chan)


def run_nd_in_spans(loop, run: NdRun, log, *, flag=None, progress=None):
    """Run ``run`` with the compiled ``loop`` in spans (interrupts and progress between
    them, as :func:`bilateral.loop.spans.run_in_spans`); returns ``(rows, status, t_fail,
    y_last)``."""
    grid, plant, forces, ctrl, chan, work = loop_args(run)
    n = run.n_steps
    step = max(1, span_ticks(run.substeps) // 10)  # a chain tick costs about 10 paper ticks
    k, rows, status, t_fail = 0, 0, STATUS_OK, np.nan
    while k < n:
        stop = min(n, k + step)
        try:
            rows, status, t_fail = loop(grid, plant, forces, ctrl, chan, log, (k, stop), work)
        except NumbaError as exc:
            raise compile_failure(run.names, exc) from None
        if status != STATUS_OK:
            return rows, status, t_fail, work.y.copy()
        k = stop
        if progress is not None:
            progress(k, n)
        if flag is not None and flag.raised and k < n:
            return rows, STATUS_INTERRUPTED, k * run.dt, work.y.copy()
    return rows, status, t_fail, work.y.copy()


__all__ = ["NdArm", "NdRun", "loop_args", "loop_of", "pack_nd", "run_nd_in_spans"]
