"""Build a scenario's plants and controllers, run the compiled loop, return a :class:`Trace`."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .controllers.build import build_controllers
from .errors import SimulationDiverged
from .interaction.models import Interaction
from .loop import STATUS_MESSAGES, STATUS_OK, run_loop
from .robots.planar3r import SINGULARITY_TOL, Planar3R
from .scenario import ArmSpec, Scenario, load_scenario
from .trace import Trace
from .trace_layout import N_COLUMNS


@dataclass(frozen=True)
class Arms:
    """The nominal model (what the controllers know) and the true plant of one arm."""

    nominal: Planar3R
    true: Planar3R


def build_arm(spec: ArmSpec) -> Arms:
    """Nominal and true :class:`Planar3R` of an arm specification."""
    nominal = Planar3R(spec.masses, spec.lengths, spec.link_model, spec.home)
    masses = (spec.true_masses if spec.true_masses is not None
              else tuple(m * (1.0 + spec.mass_error) for m in spec.masses))
    true = Planar3R(masses, spec.lengths, spec.true_link_model or spec.link_model, spec.home)
    return Arms(nominal, true)


def build_interaction(scenario: Scenario) -> Interaction:
    """The operator and environment of a scenario."""
    spec = scenario.interaction
    a0 = spec.alpha_0
    return Interaction(spec.lam, spec.alpha_m, spec.alpha_s, a0.amplitude, a0.frequency,
                       a0.phase, a0.bias)


def _initial_state(spec: ArmSpec) -> tuple[np.ndarray, np.ndarray]:
    q0 = np.array(spec.q0 if spec.q0 is not None else spec.home, dtype=float)
    return q0, np.array(spec.qd0, dtype=float)


def simulate(scenario, *, raise_on_divergence: bool = False) -> Trace:
    """Simulate a scenario (a :class:`Scenario`, a built-in name or a TOML path).

    Parameters
    ----------
    scenario : Scenario or str or Path
        What to run.
    raise_on_divergence : bool
        Raise :class:`SimulationDiverged` (carrying the partial trace) instead of returning a
        trace marked ``status = "diverged"``.

    Returns
    -------
    Trace
        One row per logged control tick (every ``simulation.log_every`` ticks).
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    sim = scenario.simulation
    master, slave = build_arm(scenario.master), build_arm(scenario.slave)
    inter = build_interaction(scenario)
    ctrl = build_controllers(scenario, master, slave, inter)
    qm0, qdm0 = _initial_state(scenario.master)
    qs0, qds0 = _initial_state(scenario.slave)
    y0 = np.concatenate([qm0, qdm0, qs0, qds0])
    n = sim.n_steps
    log = np.full(((n + sim.log_every - 1) // sim.log_every, N_COLUMNS), np.nan)
    delay_steps = int(round(scenario.channel.delay / sim.dt))
    t0 = time.perf_counter()
    rows, status, t_fail, y_last = run_loop(
        n, sim.dt, sim.substeps, sim.log_every, sim.max_joint_speed, SINGULARITY_TOL, y0,
        master.true.kin, master.true.theta, master.true.x_home,
        slave.true.kin, slave.true.theta, slave.true.x_home, inter.packed,
        ctrl.master_kind, ctrl.master_params, ctrl.master_state0.copy(),
        ctrl.slave_kind, ctrl.slave_params, ctrl.slave_state0.copy(), delay_steps, log)
    wall = time.perf_counter() - t0
    if status == STATUS_OK:
        return Trace(log, "ok", "", float("nan"), y_last, scenario, wall)
    cause = STATUS_MESSAGES[status]
    trace = Trace(log[:rows], "diverged", cause, float(t_fail), y_last, scenario, wall)
    if raise_on_divergence:
        raise SimulationDiverged(
            f"simulation diverged at t = {t_fail:.6g} s: {cause}; last good state "
            f"q_m = {np.round(y_last[0:3], 6).tolist()}, q_s = {np.round(y_last[6:9], 6).tolist()}",
            trace, float(t_fail), cause)
    return trace
