"""Build a scenario's plants and controllers, run the compiled loop, return a :class:`Trace`."""

from __future__ import annotations

import time
from typing import NamedTuple

import numpy as np

from .channels import ChannelSetup, build_channel
from .controllers.build import build_controllers
from .errors import SimulationDiverged, SimulationInterrupted
from .interrupts import catch_interrupt
from .interaction import ENVIRONMENTS, OPERATORS
from .interaction.registry import built_params
from .loop import STATUS_MESSAGES, STATUS_OK
from .loop.assembly import loop_for, part_modes_of
from .mapping.channel import channel_of as mapped_channel_of, setup_of as mapping_setup
from .loop.spans import STATUS_INTERRUPTED, run_in_spans
from .plants import Arms, build_arm, build_interaction, initial_joint_state
from .robots.planar3r import SINGULARITY_TOL
from .robots.registry import is_closed_form
from .scenario import Scenario, load_scenario
from .trace import Trace
from .trace_channel import log_width, trace_columns
from .trace_layout import N_COLUMNS

__all__ = ["Arms", "PackedRun", "build_arm", "build_interaction", "make_trace", "pack_scenario",
           "simulate"]


class PackedRun(NamedTuple):
    """Everything the compiled loop needs for one scenario, as plain arrays.

    Built by :func:`pack_scenario`; the single run and the batch path
    (:func:`bilateral.simulate_batch`) both start from it, so they feed the loop the same
    numbers (the log is allocated by the caller). ``modes`` are the controller pair's
    (:attr:`~bilateral.controllers.registry.BuiltControllers.modes`), ``part_modes`` the
    operator's and environment's (:func:`~bilateral.loop.assembly.part_modes_of`): they select
    the compiled loop, not an argument of it.
    """

    pair: str
    channel: str
    operator: str
    environment: str
    n_steps: int
    dt: float
    substeps: int
    log_every: int
    max_speed: float
    y0: np.ndarray
    kin_m: np.ndarray
    theta_m: np.ndarray
    xhome_m: np.ndarray
    kin_s: np.ndarray
    theta_s: np.ndarray
    xhome_s: np.ndarray
    op_params: np.ndarray
    env_params: np.ndarray
    master_params: np.ndarray
    master_state0: np.ndarray
    slave_params: np.ndarray
    slave_state0: np.ndarray
    chan: ChannelSetup
    modes: tuple = ((), ())
    part_modes: tuple = ((), ())

    @property
    def n_rows(self) -> int:
        """Rows of a complete log: every ``log_every``-th tick from 0 to ``n_steps`` inclusive,
        ``n_steps // log_every + 1``."""
        return self.n_steps // self.log_every + 1

    @property
    def grid(self) -> tuple:
        """The loop's ``grid`` argument (see :mod:`bilateral.loop.run`)."""
        return (self.n_steps, self.dt, self.substeps, self.log_every, self.max_speed,
                SINGULARITY_TOL)

    @property
    def plant(self) -> tuple:
        """The loop's ``plant`` argument."""
        return (self.kin_m, self.theta_m, self.xhome_m, self.kin_s, self.theta_s, self.xhome_s)

    def loop_args(self, log: np.ndarray) -> tuple:
        """Arguments of the compiled loop, with fresh copies of the controller states."""
        ctrl = (self.master_params, self.master_state0.copy(), self.slave_params,
                self.slave_state0.copy())
        ms, sm = self.chan
        chan = (ms.rows, ms.int_state, ms.ip, ms.fp, sm.rows, sm.int_state, sm.ip, sm.fp)
        forces = (self.op_params, self.env_params)
        return (self.grid, self.y0, self.plant, forces, ctrl, chan, log)


def pack_scenario(scenario: Scenario) -> PackedRun:
    """Build a scenario's plants, operator, environment and controllers as packed arrays."""
    sim = scenario.simulation
    master, slave = build_arm(scenario.master), build_arm(scenario.slave)
    inter = build_interaction(scenario)
    ctrl = build_controllers(scenario, master, slave, inter)
    qm0, qdm0 = initial_joint_state(scenario.master)
    qs0, qds0 = initial_joint_state(scenario.slave)
    return PackedRun(
        pair=scenario.controllers.kind, channel=mapped_channel_of(scenario).name,
        operator=scenario.operator.kind, environment=scenario.environment.kind,
        n_steps=sim.n_steps, dt=float(sim.dt), substeps=int(sim.substeps),
        log_every=int(sim.log_every), max_speed=float(sim.max_joint_speed),
        y0=np.concatenate([qm0, qdm0, qs0, qds0]),
        kin_m=master.true.kin, theta_m=master.true.theta, xhome_m=master.true.x_home,
        kin_s=slave.true.kin, theta_s=slave.true.theta, xhome_s=slave.true.x_home,
        op_params=built_params(OPERATORS.get(scenario.operator.kind), scenario),
        env_params=built_params(ENVIRONMENTS.get(scenario.environment.kind), scenario),
        master_params=ctrl.master_params, master_state0=ctrl.master_state0,
        slave_params=ctrl.slave_params, slave_state0=ctrl.slave_state0,
        chan=mapping_setup(scenario, build_channel(scenario.channel, sim, seed=scenario.seed),
                           3), modes=ctrl.modes, part_modes=part_modes_of(scenario))


def make_trace(scenario: Scenario, log: np.ndarray, rows: int, status: int, t_fail: float,
               y_last: np.ndarray, wall: float, *, raise_on_divergence: bool = False) -> Trace:
    """The :class:`Trace` of a finished loop (``status`` a ``STATUS_*`` code of the loop, or
    :data:`~bilateral.loop.spans.STATUS_INTERRUPTED`, whose ``t_fail`` is the time reached)."""
    named = {"columns": trace_columns(scenario)} if log.shape[1] != N_COLUMNS else {}
    if status == STATUS_OK:
        return Trace(log, "ok", "", float("nan"), y_last, scenario, wall, **named)
    if status == STATUS_INTERRUPTED:
        return Trace(log[:rows], "interrupted", f"interrupted by the user at t = {t_fail:.6g} s",
                     float(t_fail), y_last, scenario, wall, **named)
    cause = STATUS_MESSAGES[status]
    trace = Trace(log[:rows], "diverged", cause, float(t_fail), y_last, scenario, wall, **named)
    if raise_on_divergence:
        raise SimulationDiverged(
            f"simulation diverged at t = {t_fail:.6g} s: {cause}; last good state "
            f"q_m = {np.round(y_last[0:3], 6).tolist()}, q_s = {np.round(y_last[6:9], 6).tolist()}",
            trace, float(t_fail), cause)
    return trace


def simulate(scenario, *, raise_on_divergence: bool = False, progress=None) -> Trace:
    """Simulate a scenario (a :class:`Scenario`, a built-in name or a TOML path).

    Parameters
    ----------
    scenario : Scenario or str or Path
        What to run.
    raise_on_divergence : bool
        Raise :class:`SimulationDiverged` (carrying the partial trace) instead of returning a
        trace marked ``status = "diverged"``.
    progress : callable, optional
        ``progress(ticks_done, ticks_total)``, called about four times a second.

    Returns
    -------
    Trace
        One row per logged control tick (every ``simulation.log_every`` ticks).

    Raises
    ------
    SimulationInterrupted
        Ctrl-C (SIGINT) while it ran: it stops within about a second, and the exception
        carries the rows computed so far (``trace``, marked ``status = "interrupted"``).
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if getattr(scenario.slave, "world", None) is not None:  # the slave in a MuJoCo scene
        from .world.driver import simulate_world

        return simulate_world(scenario, raise_on_divergence=raise_on_divergence,
                              progress=progress)
    if not is_closed_form(scenario):  # chain arms: the dimension-generic loop
        from .simulate_nd import simulate_nd

        return simulate_nd(scenario, raise_on_divergence=raise_on_divergence,
                           progress=progress)
    run = pack_scenario(scenario)
    # every row up to ``rows`` is written by the loop; a diverged run is cut to ``rows``
    log = np.empty((run.n_rows, log_width(scenario)))
    run_loop = loop_for(scenario, run.modes)
    t0 = time.perf_counter()
    with catch_interrupt() as flag:
        rows, status, t_fail, y_last = run_in_spans(run_loop, run, log, flag=flag,
                                                    progress=progress)
    wall = time.perf_counter() - t0
    trace = make_trace(scenario, log, rows, status, t_fail, y_last, wall,
                       raise_on_divergence=raise_on_divergence)
    if status == STATUS_INTERRUPTED:
        raise SimulationInterrupted(f"simulation interrupted at t = {t_fail:.6g} s; "
                                    f"{trace.n_rows} rows kept", trace=trace, time=t_fail)
    return trace
