"""Run a scenario whose slave lives in a MuJoCo world: Python-driven per tick.

Every control tick: the compiled :func:`~bilateral.world.tick.world_tick` (both arms measured,
the slave from MuJoCo's joints, ``f_e`` from the scene's force/torque sensor, the channel,
both controllers, one logged row, the master's compiled plant over the tick, the slave's
torques into ``qfrc_applied``), then ``mj_step`` with ``nstep = substeps`` (MuJoCo's step is
``simulation.dt / simulation.substeps``, the compiled loop's RK4 step), then ``mj_forward`` so
that the sensors and the state of the next tick agree. The sensor at ``t_k`` therefore reads
the world under the torques held over the tick before, as a sensor sampled at ``t_k`` would.

MuJoCo's Python API cannot be called from compiled code, so the loop over ticks is Python; its
cost per tick is in ``docs/performance.md`` (``bench/world_tick.py``).
"""

from __future__ import annotations

import time
import warnings
from typing import NamedTuple

import numpy as np
from numba.core.errors import NumbaError

from ..errors import BilateralWarning, ParameterError, SimulationDiverged, SimulationInterrupted
from ..interrupts import catch_interrupt
from ..loop.nd import ND_STATUS_MESSAGES, pack_nd
from ..loop.nd.packing import loop_args
from ..loop.spans import STATUS_INTERRUPTED, compile_failure
from ..loop.status import STATUS_NONFINITE, STATUS_OK
from ..trace import Trace
from .assembly import compiled_world_tick
from .scene import Scene, load_scene

PROGRESS_TICKS = 250
"""Ticks between two progress reports and interrupt checks (about a tenth of a second)."""


class World(NamedTuple):
    """A packed world run: the compiled loop's pieces and the MuJoCo scene.

    Attributes
    ----------
    run : NdRun
        The scenario packed for the dimension-generic loop (arms, controllers, channel).
    scene : Scene
        The checked scene (``model.opt.timestep = dt / substeps``).
    tick : numba dispatcher
        The compiled :func:`~bilateral.world.tick.world_ticks` (a generator, one tick per
        resumption).
    """

    run: object
    scene: Scene
    tick: object


def check_world_scenario(scenario) -> None:
    """The settings a world run refuses or doubts (raises :class:`ParameterError`, warns)."""
    env = scenario.environment
    if env.kind != "paper":
        raise ParameterError(
            f"environment.kind: {env.kind!r} with a slave world; expected the [environment] "
            "table left out (the scene's contacts are the slave's environment)")
    if scenario.interaction.alpha_s != 0.0:
        warnings.warn(f"interaction.alpha_s = {scenario.interaction.alpha_s:g} is not used with "
                      "a slave world (the scene's contacts are the slave's environment); set it "
                      "to 0 to say so", BilateralWarning, stacklevel=3)


def pack_world(scenario) -> World:
    """Pack a scenario with ``[slave.world]``: the loop's parts, the scene, the compiled tick.

    Raises
    ------
    ParameterError
        As :func:`~bilateral.loop.nd.pack_nd`, and for the world's own settings
        (:func:`check_world_scenario`, :func:`~bilateral.world.scene.load_scene`).
    """
    spec = scenario.slave.world
    check_world_scenario(scenario)
    run = pack_nd(scenario)
    sim = scenario.simulation
    scene = load_scene(spec, run.slave.nominal, scenario.slave.robot,
                       timestep=float(sim.dt) / int(sim.substeps))
    try:
        tick = compiled_world_tick(run)
    except NumbaError as exc:
        raise compile_failure(run.names, exc) from None
    return World(run, scene, tick)


class WorldState(NamedTuple):
    """MuJoCo's data and the arrays the compiled tick reads and writes."""

    data: object
    mj: tuple
    adr: tuple


def start(world: World) -> WorldState:
    """Fresh MuJoCo data at the scenario's initial slave state (the scene's ``qpos0`` for
    everything else), forward-evaluated."""
    import mujoco

    m, s = world.scene.model, world.scene
    data = mujoco.MjData(m)
    data.qpos[s.qadr] = world.run.slave.q0
    data.qvel[s.vadr] = world.run.slave.qd0
    mujoco.mj_forward(m, data)
    task = {"position": 0, "planar": 1, "pose": 2}[world.run.slave.nominal.task]
    sens = np.array([s.force_adr, s.torque_adr, s.site, task], dtype=np.int64)
    mj = (data.qpos, data.qvel, data.sensordata, data.site_xmat, data.qfrc_applied)
    return WorldState(data, mj, (s.qadr, s.vadr, sens))


def run_world(world: World, log, *, flag=None, progress=None, on_tick=None):
    """Run a packed world over every tick; rows into ``log``.

    Parameters
    ----------
    on_tick : callable, optional
        ``on_tick(k, model, data)`` after tick ``k``'s MuJoCo step (tests and studies read
        the scene's contacts there; it must not change ``data``).

    Returns
    -------
    rows, status, t_fail, y_last
        As :func:`bilateral.loop.nd.run_nd_in_spans`.
    """
    import mujoco

    run, model = world.run, world.scene.model
    grid, plant, forces, ctrl, chan, work = loop_args(run)
    state = start(world)
    data, mj, adr = state
    step, forward = mujoco.mj_step, mujoco.mj_forward
    bad_qacc = data.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)]
    n, substeps, rows = run.n_steps, run.substeps, 0
    for k, rows, status in world.tick(grid, plant, forces, ctrl, chan, log, work, mj, adr):
        if status != STATUS_OK:
            return rows, status, k * run.dt, work.y.copy()
        if k == n:
            break
        step(model, data, substeps)
        forward(model, data)
        if bad_qacc.number:  # MuJoCo resets a run whose accelerations blow up
            return rows, STATUS_NONFINITE, (k + 1) * run.dt, work.y.copy()
        if on_tick is not None:
            on_tick(k, model, data)
        if (k + 1) % PROGRESS_TICKS == 0:
            if progress is not None:
                progress(k + 1, n)
            if flag is not None and flag.raised:
                return rows, STATUS_INTERRUPTED, (k + 1) * run.dt, work.y.copy()
    return rows, STATUS_OK, np.nan, work.y.copy()


def simulate_world(scenario, *, raise_on_divergence: bool = False, progress=None,
                   on_tick=None) -> Trace:
    """:func:`bilateral.simulate` for a validated scenario with ``[slave.world]`` (same
    arguments, results and exceptions; ``on_tick`` as :func:`run_world`)."""
    world = pack_world(scenario)
    run = world.run
    cols = run.columns
    log = np.empty((run.n_rows, len(cols)))
    t0 = time.perf_counter()
    with catch_interrupt() as flag:
        rows, status, t_fail, y_last = run_world(world, log, flag=flag, progress=progress,
                                                 on_tick=on_tick)
    wall = time.perf_counter() - t0
    if status == STATUS_OK:
        return Trace(log[:rows], "ok", "", float("nan"), y_last, scenario, wall, cols)
    if status == STATUS_INTERRUPTED:
        trace = Trace(log[:rows], "interrupted", f"interrupted by the user at t = {t_fail:.6g} "
                      "s", float(t_fail), y_last, scenario, wall, cols)
        raise SimulationInterrupted(f"simulation interrupted at t = {t_fail:.6g} s; "
                                    f"{trace.n_rows} rows kept", trace=trace, time=t_fail)
    cause = ND_STATUS_MESSAGES[status]
    trace = Trace(log[:rows], "diverged", cause, float(t_fail), y_last, scenario, wall, cols)
    if raise_on_divergence:
        nm = run.dims.n_m
        raise SimulationDiverged(
            f"simulation diverged at t = {t_fail:.6g} s: {cause}; last good state q_m = "
            f"{np.round(y_last[:nm], 6).tolist()}, q_s = "
            f"{np.round(y_last[2 * nm:2 * nm + run.dims.n_s], 6).tolist()}",
            trace, float(t_fail), cause)
    return trace
