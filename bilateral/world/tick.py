"""One control tick of a run whose slave lives in MuJoCo: the compiled part (templates).

The run is Python-driven per tick (:mod:`bilateral.world.driver`): MuJoCo steps the slave
through its Python API, which a compiled loop cannot call. Between two of MuJoCo's steps,
:func:`world_tick` does everything else, compiled: it reads the slave's joints and the
force/torque sensor straight from MuJoCo's ``MjData`` arrays (``mj``, numpy views of MuJoCo's
own memory, no copy), measures both arms, runs the channel and both controllers exactly as the
dimension-generic loop does (its compiled ``exchange`` and ``log_row``), integrates the
master's compiled plant over the tick (the same ``substeps`` RK4 steps, the same arithmetic as
:func:`bilateral.loop.nd.run.integrate_tick` for the master's half), and writes the slave's
joint torques ``J^T f_s`` into MuJoCo's ``qfrc_applied``, held over the tick.

The templates read the globals of :mod:`bilateral.loop.nd.run` (``D``, ``NM``, ``NS``, the
layout offsets and the parts' kernels), bound per combination by
:mod:`bilateral.world.assembly`.

Arguments of :func:`world_tick`: ``k`` the tick, ``grid``, ``plant``, ``forces``, ``ctrl``,
``chan``, ``log`` and ``work`` as for :func:`bilateral.loop.nd.run.run_nd_loop`; ``mj = (qpos,
qvel, sensordata, site_xmat, qfrc_applied)``, MuJoCo's arrays; ``adr = (qadr, vadr, sens)``
with ``sens = (force address, torque address or -1, site id, task code)``; ``rows`` the rows
logged so far. It returns ``(rows, status)``.
"""

from __future__ import annotations

from ..loop.nd.status import STATUS_SINGULAR_TASK_MASTER, STATUS_SINGULAR_TASK_SLAVE
from ..loop.nd.status import check_nd_state
from ..loop.status import STATUS_OK
from ..controllers.nd.arm import kinematics_into, measure_into
from ..loop.nd.rk4 import rk4_stages  # noqa: F401  (rebound to a copy bound to master_deriv)

TASK_POSITION, TASK_PLANAR, TASK_POSE = 0, 1, 2
"""Task codes (:data:`bilateral.robots.chain.tasks.TASKS`)."""


def sensor_wrench_into(sensordata, xmat, sens, out):
    """The environment force ``f_e`` in task coordinates from the sensors, into ``out``.

    The sensors report in the site's frame ``R`` (``xmat``, row-major 3x3): ``F = R f``,
    ``tau = R t`` in the world frame; the task's wrench is ``F`` (position), ``(F_x, F_y,
    tau_z)`` (planar) or ``(F, tau)`` (pose), at the tool point. MuJoCo's force sensor on the
    tool reports the force the tool's subtree exerts beyond it, i.e. the force of the slave on
    its surroundings (``f_e``'s sign) when the tool is massless.
    """
    fa, ta, site, task = sens[0], sens[1], sens[2], sens[3]
    for i in range(3):
        s = 0.0
        for j in range(3):
            s += xmat[site, 3 * i + j] * sensordata[fa + j]
        if task == TASK_PLANAR:
            if i < 2:
                out[i] = s
        else:
            out[i] = s
    if ta >= 0:
        for i in range(3):
            s = 0.0
            for j in range(3):
                s += xmat[site, 3 * i + j] * sensordata[ta + j]
            if task == TASK_PLANAR:
                if i == 2:
                    out[2] = s
            elif task == TASK_POSE:
                out[3 + i] = s


def master_deriv(t, y, arm_m, op, w, dy):
    """``d/dt (q_m, qd_m)`` with ``w.tau_m`` held and the operator's force at ``(t, y)``
    (:func:`bilateral.loop.nd.run.plant_deriv`'s master half)."""
    qm, qdm = y[0:NM], y[NM:2 * NM]
    kinematics_into(qm, qdm, arm_m)
    nd_operator_force(t, arm_m.x, arm_m.xd, op, w.f_stage)
    _arm_qdd(qm, qdm, w.tau_m, w.f_stage, 1.0, arm_m, dy[NM:2 * NM])
    for i in range(NM):
        dy[i] = qdm[i]


def integrate_master(t, h, substeps, arm_m, op, w):
    """``substeps`` classical RK4 steps of the master's half of ``w.y`` over one tick, stage 1
    of the first from the tick's measurement (as
    :func:`bilateral.loop.nd.run.integrate_tick`; the other stages
    :func:`~bilateral.loop.nd.rk4.rk4_stages` of :func:`master_deriv`)."""
    y, k1 = w.y, w.k1
    for sub in range(substeps):
        ts = t + sub * h
        if sub == 0:
            _arm_qdd(y[0:NM], y[NM:2 * NM], w.tau_m, w.fh, 1.0, arm_m, k1[NM:2 * NM])
            for i in range(NM):
                k1[i] = y[NM + i]
        else:
            master_deriv(ts, y, arm_m, op, w, k1)
        rk4_stages(ts, h, 2 * NM, arm_m, op, w)


def world_tick(k, grid, plant, forces, ctrl, chan, log, work, mj, adr, rows):
    """Tick ``k`` (see the module doc); returns ``(rows, status)``."""
    n_steps, dt, substeps, log_every, max_speed, sing_tol = grid
    arm_m, arm_s = plant
    mstate = ctrl[1]
    op = forces[0]
    qpos, qvel, sensordata, xmat, qfrc = mj
    qadr, vadr, sens = adr
    w = work
    y = w.y
    t = k * dt
    for i in range(NS):
        y[2 * NM + i] = qpos[qadr[i]]
        y[2 * NM + NS + i] = qvel[vadr[i]]
    status = check_nd_state(y, NM, arm_m.lower, arm_m.upper, arm_s.lower, arm_s.upper,
                            max_speed)
    if status != STATUS_OK:
        return rows, status
    pm = measure_into(y[0:NM], y[NM:2 * NM], arm_m)
    ps = measure_into(y[2 * NM:2 * NM + NS], y[2 * NM + NS:2 * NM + 2 * NS], arm_s)
    if pm < sing_tol or ps < sing_tol:
        return rows, (STATUS_SINGULAR_TASK_MASTER if pm < sing_tol
                      else STATUS_SINGULAR_TASK_SLAVE)
    nd_operator_force(t, arm_m.x, arm_m.xd, op, w.fh)
    sensor_wrench_into(sensordata, xmat, sens, w.fe)
    logging = log_every > 0 and k % log_every == 0
    if logging:
        for i in range(BM):
            w.theta_log[i] = mstate[MS_THETA + i]
        for i in range(D):
            w.theta_log[BM + i] = mstate[MS_XR + i]
    exchange(k, t, dt, plant, ctrl, chan, w)
    if logging:
        flat = log.reshape(log.size)
        log_row(flat, rows * log.shape[1], t, plant, mstate, w)
        rows += 1
    if k == n_steps:
        return rows, STATUS_OK
    for i in range(NS):
        qfrc[vadr[i]] = w.tau_s[i]
    for i in range(y.shape[0]):
        w.y_prev[i] = y[i]
    integrate_master(t, dt / substeps, substeps, arm_m, op, w)
    return rows, STATUS_OK


def world_ticks(grid, plant, forces, ctrl, chan, log, work, mj, adr):
    """Every tick as a generator: yields ``(k, rows, status)`` after tick ``k``'s compiled part,
    for the driver to step MuJoCo before it resumes (a resumed generator keeps its arguments
    unboxed: a tick costs no conversion of the dozens of arrays it reads)."""
    n_steps = grid[0]
    rows = 0
    for k in range(n_steps + 1):
        rows, status = world_tick(k, grid, plant, forces, ctrl, chan, log, work, mj, adr, rows)
        yield k, rows, status
        if status != STATUS_OK:
            return
