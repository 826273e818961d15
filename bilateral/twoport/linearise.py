"""Linearisation of a scenario's sampled closed loop about an operating point, as python-control
discrete-time state-space models.

**Operating point.** Both arms at rest at a pose (joint angles ``q_m``, ``q_s`` [rad]; by
default the scenario's initial angles), the operator's drive ``alpha_0`` at zero, the
controllers' states where one tick at that point leaves them (their differentiators started,
``theta_hat`` at its value). Velocity products (Coriolis terms, ``Jdot qd``) vanish there; the
dependence of the mass matrix and the Jacobian on the pose under the static forces is kept.

**Method.** One control tick of the loop (``docs/analysis.md``) is split in two:

1. the *plant* over the tick, with the commanded joint torques ``tau = J(q_k)^T f`` held: the
   arms' joint-space dynamics (:func:`bilateral.loop.planar_plant._qdd`) are differentiated
   at the operating point, ``ydot = A y + B_tau tau + B_f (f_h, f_e)``, and discretised as the
   loop integrates them: RK4 with the scenario's substeps, the torques and the port forces
   held (zero-order hold). A plant too stiff for RK4 at that step is thus predicted unstable,
   as the simulator finds it; the exact exponential is the limit of many substeps. In the *terminated* model the operator's and the
   environment's kernels close the ports inside the integration, as they do in the loop (their
   forces are evaluated at every RK4 stage), and the operator's drive ``alpha_0`` is the input.
2. the *controllers* at the tick: the compiled step functions of the pair
   (``(t, state, inputs, params, dt, out, meas)``), fed as the loop feeds them, are
   differentiated by central differences (relative step 1e-6: truncation about 1e-12 of the
   second derivative, rounding about 1e-10) with respect to the plant state, their own states,
   the measured forces and the packets received.

The channel's constant delay of ``d`` ticks in a direction is a shift register of ``d``
packets: ``z^-d``, exact (``d = 0`` closes the packet within the tick, as the loop does).
States that a tick never changes (unused slots, the frozen ``theta_hat``) are left out.

Two models result (:class:`LinearLoop`):

``two_port``
    inputs ``f_h``, ``f_e`` (held over each tick) [N, N, N m]; outputs ``v_m``, ``v_s``
    (task velocities at the tick) [m/s, m/s, rad/s], ``x_m``, ``x_s`` [m, m, rad]: the
    admittance from which :mod:`.hybrid` gets ``H(e^{jw dt})``;
``closed_loop``
    input ``alpha_0`` (the operator's drive) [N, N, N m]; outputs ``x_m``, ``x_s``, ``v_m``,
    ``v_s``, ``f_h``, ``f_e``: the scenario's loop, whose eigenvalues say whether it is stable.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.linalg

from ..controllers import CONTROLLER_PAIRS
from ..controllers.layout import (
    MASTER_IN, MASTER_OUT, N_MASTER_IN, N_MASTER_OUT, N_MASTER_STATE, N_SLAVE_IN, N_SLAVE_OUT,
    N_SLAVE_STATE, SLAVE_IN, SLAVE_OUT,
)
from ..errors import ParameterError, SingularConfigurationError
from ..interaction import ENVIRONMENTS, OPERATORS
from ..robots.planar3r import SINGULARITY_TOL
from .parts import check_linearisable, frozen_master_states, smooth_modes, smooth_params

_REL_STEP = 1e-6


def _jacobian(f, x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``f(x0)`` and its Jacobian by central differences of relative step 1e-6."""
    f0 = np.asarray(f(x0), dtype=float)
    J = np.empty((f0.size, x0.size))
    for i in range(x0.size):
        h = _REL_STEP * (1.0 + abs(x0[i]))
        xp, xm = x0.copy(), x0.copy()
        xp[i] += h
        xm[i] -= h
        J[:, i] = (np.asarray(f(xp)) - np.asarray(f(xm))) / (2.0 * h)
    return f0, J


def operating_scenario(scenario, pose=None):
    """The scenario with both arms at rest at ``pose`` (joint angles [rad], shape (3,); the
    scenario's initial angles of each arm if None).

    Raises
    ------
    SingularConfigurationError
        ``pose`` is a kinematic singularity (``|sin q2| < SINGULARITY_TOL``; the scenario's own
        initial angles are checked when it is validated).
    ParameterError
        ``pose`` is not 3 finite numbers.
    """
    over = {"master.qd0": [0.0, 0.0, 0.0], "slave.qd0": [0.0, 0.0, 0.0]}
    if pose is not None:
        q = np.asarray(pose, dtype=float)
        if q.shape != (3,) or not np.all(np.isfinite(q)):
            raise ParameterError(f"pose: expected 3 finite joint angles [rad], got "
                                 f"{np.asarray(pose).tolist()}")
        if abs(np.sin(q[1])) < SINGULARITY_TOL:
            raise SingularConfigurationError(
                f"pose: the arms are singular at q = {np.round(q, 6).tolist()} "
                f"(|sin q2| = {abs(np.sin(q[1])):.3g} < {SINGULARITY_TOL}); expected an "
                "operating point away from q2 = 0, pi")
        over["master.q0"] = over["slave.q0"] = [float(v) for v in q]
    sc = scenario.replace(**over)
    return sc


@dataclass(frozen=True)
class CoreLinearisation:
    """Everything a delay needs to assemble the models: plant and controller Jacobians at the
    operating point (see the module doc). Build with :func:`linearise_core`."""

    scenario: object
    dt: float
    substeps: int
    A_open: np.ndarray        # (12, 12) joint-space plant, port forces held
    B_tau: np.ndarray         # (12, 6) joint torques (tau_m, tau_s)
    B_f: np.ndarray           # (12, 6) port forces (f_h, f_e)
    op_y: np.ndarray          # (3, 12) d f_h / d y
    op_a: np.ndarray          # (3, 3) d f_h / d alpha_0
    env_y: np.ndarray         # (3, 12) d f_e / d y
    core: np.ndarray          # controller tick Jacobian, rows OUT_*, cols IN_*
    kept_m: np.ndarray        # master-state entries kept
    kept_s: np.ndarray        # slave-state entries kept
    out_y: np.ndarray         # (12, 12) d (x_m, x_s, v_m, v_s) / d y
    Z_h: tuple                # operator (K_h, B_h): f_h = alpha_0 - K_h x_m - B_h v_m
    Z_e: tuple                # environment (K_e, B_e): f_e = K_e x_s + B_e v_s
    pose: tuple               # (q_m, q_s) [rad]
    notes: tuple = field(default=())


# core input and output vectors: named slices
_NM, _NS = N_MASTER_STATE, N_SLAVE_STATE
IN = {"y": slice(0, 12), "ms": slice(12, 12 + _NM), "ss": slice(12 + _NM, 12 + _NM + _NS)}
_o = 12 + _NM + _NS
IN.update(fh=slice(_o, _o + 3), fe=slice(_o + 3, _o + 6), rsm=slice(_o + 6, _o + 12),
          rms=slice(_o + 12, _o + 21))
N_IN = _o + 21
OUT = {"tau": slice(0, 6), "ms": slice(6, 6 + _NM), "ss": slice(6 + _NM, 6 + _NM + _NS)}
_p = 6 + _NM + _NS
OUT.update(psm=slice(_p, _p + 6), pms=slice(_p + 6, _p + 15))
N_OUT = _p + 15


def linearise_core(scenario, pose=None) -> CoreLinearisation:
    """Linearise a validated scenario's plants and controllers at rest at ``pose``.

    Raises
    ------
    ParameterError
        A part has no linearisation (:func:`.parts.check_linearisable`), or ``pose`` is bad.
    SingularConfigurationError
        The operating point is singular.
    """
    from ..loop.planar_plant import _qdd, arm_task, joint_torque
    from ..simulate import pack_scenario

    check_linearisable(scenario)
    sc = operating_scenario(scenario, pose)
    run = pack_scenario(sc)
    dt = run.dt
    pair = CONTROLLER_PAIRS.get(sc.controllers.kind)
    op = OPERATORS.get(sc.operator.kind)
    env = ENVIRONMENTS.get(sc.environment.kind)
    mp, sp, notes = smooth_params(sc, dt, run.master_params, run.slave_params)
    master_step, slave_step = pair.steps(smooth_modes(sc, run.modes))
    kin_m, xh_m, th_m = tuple(run.kin_m), tuple(run.xhome_m), tuple(run.theta_m)
    kin_s, xh_s, th_s = tuple(run.kin_s), tuple(run.xhome_s), tuple(run.theta_s)
    zero3 = (0.0, 0.0, 0.0)

    def task(y):
        m = arm_task(y[0], y[1], y[2], y[3], y[4], y[5], kin_m, xh_m)
        s = arm_task(y[6], y[7], y[8], y[9], y[10], y[11], kin_s, xh_s)
        return m, s

    def plant(u):   # u = (y, tau_m, tau_s, f_h, f_e) -> ydot
        y = u[:12]
        (tr_m, jac_m, _, _), (tr_s, jac_s, _, _) = task(y)
        tf_m = joint_torque(jac_m, tuple(u[18:21]))
        tf_s = joint_torque(jac_s, tuple(u[21:24]))
        qm = _qdd(th_m, tr_m, y[3], y[4], y[5], (u[12] + tf_m[0], u[13] + tf_m[1],
                                                  u[14] + tf_m[2]))
        qs = _qdd(th_s, tr_s, y[9], y[10], y[11], (u[15] - tf_s[0], u[16] - tf_s[1],
                                                    u[17] - tf_s[2]))
        return np.concatenate([y[3:6], qm, y[9:12], qs])

    def forces(u):  # u = (y, alpha_0) -> (f_h, f_e)
        (_, _, xm, xdm), (_, _, xs, xds) = task(u[:12])
        fh = op.force(tuple(u[12:15]), xm, xdm, run.op_params)
        fe = env.force(0.0, xs, xds, run.env_params)
        return np.array(fh + fe)

    def outputs(y):
        (_, _, xm, xdm), (_, _, xs, xds) = task(y)
        return np.array(xm + xs + xdm + xds)

    min_, mout = np.zeros(N_MASTER_IN), np.zeros(N_MASTER_OUT)
    sin_, sout = np.zeros(N_SLAVE_IN), np.zeros(N_SLAVE_OUT)

    def core(c):
        y = c[IN["y"]]
        (tr_m, jac_m, xm, xdm), (tr_s, jac_s, xs, xds) = task(y)
        ms, ss = c[IN["ms"]].copy(), c[IN["ss"]].copy()
        fh, fe, rsm, rms = c[IN["fh"]], c[IN["fe"]], c[IN["rsm"]], c[IN["rms"]]
        for lay, vec, name, val in ((MASTER_IN, min_, "x", xm), (MASTER_IN, min_, "xd", xdm),
                                    (MASTER_IN, min_, "q", y[0:3]),
                                    (MASTER_IN, min_, "qd", y[3:6]),
                                    (MASTER_IN, min_, "fh", fh), (MASTER_IN, min_, "xs", rsm[:3]),
                                    (MASTER_IN, min_, "fe", rsm[3:])):
            vec[lay.slice(name)] = val
        master_step(0.0, ms, min_, mp, dt, mout, tr_m)
        am = mout[MASTER_OUT.slice("am")].copy()
        for name, val in (("x", xs), ("xd", xds), ("q", y[6:9]), ("qd", y[9:12]), ("fe", fe),
                          ("xm", rms[0:3]), ("xdm", rms[3:6]), ("am", rms[6:9])):
            sin_[SLAVE_IN.slice(name)] = val
        slave_step(0.0, ss, sin_, sp, dt, sout, tr_s)
        tau_m = joint_torque(jac_m, tuple(mout[MASTER_OUT.slice("fm")]))
        tau_s = joint_torque(jac_s, tuple(sout[SLAVE_OUT.slice("fs")]))
        return np.concatenate([tau_m, tau_s, ms, ss, xs, fe, xm, xdm, am])

    y0 = run.y0.copy()
    f0 = forces(np.concatenate([y0, zero3]))
    fh0, fe0 = f0[:3], f0[3:]
    c0 = np.zeros(N_IN)
    c0[IN["y"]], c0[IN["ms"]], c0[IN["ss"]] = y0, run.master_state0, run.slave_state0
    c0[IN["fh"]], c0[IN["fe"]] = fh0, fe0
    # the operating point of the controllers: their states and packets after settling ticks
    for _ in range(3):
        o = core(c0)
        c0[IN["rsm"]], c0[IN["rms"]] = o[OUT["psm"]], o[OUT["pms"]]
        c0[IN["ms"]], c0[IN["ss"]] = o[OUT["ms"]], o[OUT["ss"]]
    o0, Jc = _jacobian(core, c0)
    if not np.all(np.isfinite(Jc)):
        raise ParameterError(f"controllers.kind = {sc.controllers.kind!r}: a controller is not "
                             "differentiable at the operating point; expected finite slopes")
    tau0 = o0[OUT["tau"]]
    _, Jp = _jacobian(plant, np.concatenate([y0, tau0, fh0, fe0]))
    _, Jf = _jacobian(forces, np.concatenate([y0, zero3]))
    _, Jo = _jacobian(outputs, y0)
    frozen = set(frozen_master_states(sc)) if sc.controllers.kind == "proposed" else set()
    kept_m = _kept(Jc, OUT["ms"], IN["ms"], c0[IN["ms"]], o0[OUT["ms"]], frozen)
    kept_s = _kept(Jc, OUT["ss"], IN["ss"], c0[IN["ss"]], o0[OUT["ss"]], set())
    (_, _, xm0, _), (_, _, xs0, _) = task(y0)

    def op_task(u):
        return np.array(op.force(zero3, tuple(u[:3]), tuple(u[3:]), run.op_params))

    def env_task(u):
        return np.array(env.force(0.0, tuple(u[:3]), tuple(u[3:]), run.env_params))

    _, Jh = _jacobian(op_task, np.concatenate([xm0, zero3]))
    _, Je = _jacobian(env_task, np.concatenate([xs0, zero3]))
    return CoreLinearisation(
        scenario=sc, dt=dt, substeps=int(run.substeps), A_open=Jp[:, :12], B_tau=Jp[:, 12:18], B_f=Jp[:, 18:24],
        op_y=Jf[:3, :12], op_a=Jf[:3, 12:15], env_y=Jf[3:, :12], core=Jc,
        kept_m=kept_m, kept_s=kept_s, out_y=Jo,
        Z_h=(-Jh[:, :3], -Jh[:, 3:]), Z_e=(Je[:, :3], Je[:, 3:]),
        pose=(tuple(float(v) for v in y0[0:3]), tuple(float(v) for v in y0[6:9])),
        notes=tuple(notes))


def _kept(Jc, rows, cols, before, after, frozen) -> np.ndarray:
    """Entries of a controller state that a tick can change (others are constants)."""
    keep = []
    sub = Jc[rows]
    for j in range(rows.stop - rows.start):
        if j in frozen:
            continue
        row = sub[j].copy()
        own = row[cols.start + j]
        row[cols.start + j] = 0.0
        constant = (after[j] == before[j] and np.all(np.abs(row) < 1e-8)
                    and (abs(own - 1.0) < 1e-8 or abs(own) < 1e-8))
        if not constant:
            keep.append(j)
    return np.array(keep, dtype=int)


def rk4_map(A, B, dt, substeps):
    """``(Phi, Gamma)`` of ``substeps`` RK4 steps of ``xdot = A x + B u`` over ``dt`` with ``u``
    held: the loop's integrator applied to the linear plant, so that a stiff plant that RK4
    cannot follow is predicted as the simulator meets it (the exact exponential,
    :func:`_zoh`, is the limit of many substeps)."""
    n = A.shape[0]
    h = dt / substeps
    hA = h * A
    I = np.eye(n)
    P = I + hA @ (I + hA @ (I / 2 + hA @ (I / 6 + hA / 24)))
    G = h * (I + hA @ (I / 2 + hA @ (I / 6 + hA / 24))) @ B
    Phi, Gam = I, np.zeros_like(G)
    for _ in range(substeps):
        Phi, Gam = P @ Phi, P @ Gam + G
    return Phi, Gam


def rk4_sine_input(A, B, dt, substeps, w):
    """The input matrix of :func:`rk4_map` for ``u(t) = exp(j w t)`` over the tick from ``t =
    0`` (RK4 evaluates it at each stage's time, as the loop evaluates the operator's drive)."""
    n = A.shape[0]
    h = dt / substeps
    e0, eh, e1 = 1.0, np.exp(0.5j * w * h), np.exp(1j * w * h)
    k1 = B * e0
    k2 = (h / 2) * A @ k1 + B * eh
    k3 = (h / 2) * A @ k2 + B * eh
    k4 = h * A @ k3 + B * e1
    G = (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)
    P = rk4_map(A, np.zeros((n, 1)), dt, 1)[0] if substeps == 1 else rk4_map(
        A, np.zeros((n, 1)), h, 1)[0]
    Gam = np.zeros_like(G, dtype=complex)
    for i in range(substeps):
        Gam = P @ Gam + G * np.exp(1j * w * h * i)
    return Gam


def _zoh(A, B, dt):
    """Exact zero-order-hold discretisation ``(Phi, Gamma)`` of ``xdot = A x + B u``."""
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A * dt, B * dt
    E = scipy.linalg.expm(M)
    return E[:n, :n], E[:n, n:]


def port_outputs(lin: CoreLinearisation, Cz, Cu, iy: int, n: int, terminated: bool):
    """``(C, D, outputs, inputs)`` of an assembled model with ``n`` states (the plant's 12 at
    ``iy``) and inputs read by ``Cz`` (state) and ``Cu`` (input): outputs ``x_m, x_s, v_m,
    v_s`` from the plant state, and ``f_h, f_e`` too in the ``terminated`` model, whose
    inputs are ``alpha_0`` (else ``f_h, f_e``); their labels."""
    C = np.zeros((12, n))
    C[:, iy:iy + 12] = lin.out_y
    D = np.zeros((12, Cu.shape[1]))
    outs = [f"{g}[{i}]" for g in ("x_m", "x_s", "v_m", "v_s") for i in range(3)]
    if terminated:
        C = np.vstack([C, Cz[IN["fh"]], Cz[IN["fe"]]])
        D = np.vstack([D, Cu[IN["fh"]], Cu[IN["fe"]]])
        outs += [f"{g}[{i}]" for g in ("f_h", "f_e") for i in range(3)]
        ins = [f"alpha_0[{i}]" for i in range(3)]
    else:
        ins = [f"{g}[{i}]" for g in ("f_h", "f_e") for i in range(3)]
    return C, D, outs, ins


def check_wave_delays(delay_ms: int, delay_sm: int) -> None:
    """Refuse delays [ticks] a wave channel cannot have: one delay >= 1 tick, the same each
    way."""
    if delay_ms != delay_sm or delay_ms < 1:
        raise ParameterError(f"delay_ms, delay_sm: the wave channel has one delay >= 1 "
                             f"tick each way, got {delay_ms} and {delay_sm}")


def assemble(lin: CoreLinearisation, delay_ms: int, delay_sm: int, terminated: bool):
    """The discrete-time model for constant delays of ``delay_ms`` (master to slave) and
    ``delay_sm`` ticks, with the ports open (``terminated=False``: inputs ``f_h``, ``f_e``) or
    closed by the scenario's operator and environment (input ``alpha_0``).

    Returns
    -------
    control.StateSpace
        Discrete time, ``dt`` of the scenario, with named inputs, outputs and states.
    """
    import control as ct

    for name, d in (("delay_ms", delay_ms), ("delay_sm", delay_sm)):
        if int(d) != d or d < 0:
            raise ParameterError(f"{name}: expected a whole number of ticks >= 0, got {d}")
    delay_ms, delay_sm = int(delay_ms), int(delay_sm)
    decoders = None
    if lin.scenario.channel.kind == "wave":   # scattering, linear (:mod:`.wave_channel`)
        from .wave_channel import wave_decoders

        check_wave_delays(delay_ms, delay_sm)
        decoders = wave_decoders(lin.scenario.replace(
            **{"channel.delay": delay_ms * lin.dt}))[:2]
    km, ks = lin.kept_m, lin.kept_s
    nm, ns = len(km), len(ks)
    iy, im, is_ = 0, 12, 12 + nm
    ib_sm = is_ + ns
    ib_ms = ib_sm + 6 * delay_sm
    iw_sm = ib_ms + 9 * delay_ms
    nwv = 0 if decoders is None else decoders[0].A.shape[0]
    iw_ms = iw_sm + nwv
    n = iw_ms + nwv
    nw = 3 if terminated else 6
    # the core's inputs as c = Cz z + Cw w
    Cz, Cw = np.zeros((N_IN, n)), np.zeros((N_IN, nw))
    Cz[IN["y"], iy:iy + 12] = np.eye(12)
    Cz[IN["ms"].start + km, im + np.arange(nm)] = 1.0
    Cz[IN["ss"].start + ks, is_ + np.arange(ns)] = 1.0
    if terminated:
        Cz[IN["fh"], iy:iy + 12] = lin.op_y
        Cw[IN["fh"], :] = lin.op_a
        Cz[IN["fe"], iy:iy + 12] = lin.env_y
        A_c = lin.A_open + lin.B_f[:, :3] @ lin.op_y + lin.B_f[:, 3:] @ lin.env_y
        Bw_c = lin.B_f[:, :3] @ lin.op_a
    else:
        Cw[IN["fh"], 0:3] = np.eye(3)
        Cw[IN["fe"], 3:6] = np.eye(3)
        A_c, Bw_c = lin.A_open, lin.B_f
    J = lin.core
    base = [IN["y"], IN["ms"], IN["ss"], IN["fh"], IN["fe"]]

    def through(rows, Cz_, Cw_):   # the linear map of core outputs ``rows`` given c's parts
        return J[rows] @ Cz_, J[rows] @ Cw_

    if delay_sm > 0:
        Cz[IN["rsm"], ib_sm + 6 * (delay_sm - 1):ib_sm + 6 * delay_sm] = np.eye(6)
    else:
        pz, pw = through(OUT["psm"], Cz, Cw)   # p_sm reads no received packet
        Cz[IN["rsm"]], Cw[IN["rsm"]] = pz, pw
    if delay_ms > 0:
        Cz[IN["rms"], ib_ms + 9 * (delay_ms - 1):ib_ms + 9 * delay_ms] = np.eye(9)
    else:
        pz, pw = through(OUT["pms"], Cz, Cw)   # p_ms reads r_sm, set above, not r_ms
        Cz[IN["rms"]], Cw[IN["rms"]] = pz, pw
    del base
    wave_rows = []
    if decoders is not None:
        # each side's decoder reads the raw packet (set above: the shift register's oldest)
        # and its own measurements (x, xd, f) at the tick
        Y = Cz[IN["y"]]
        for dec, key, iw, (rx, rv), fkey in ((decoders[0], "rsm", iw_sm, (0, 6), "fh"),
                                             (decoders[1], "rms", iw_ms, (3, 9), "fe")):
            raw_z, raw_w = Cz[IN[key]].copy(), Cw[IN[key]].copy()
            loc_z = np.vstack([lin.out_y[rx:rx + 3] @ Y, lin.out_y[rv:rv + 3] @ Y,
                               Cz[IN[fkey]]])
            loc_w = np.vstack([np.zeros((6, nw)), Cw[IN[fkey]]])
            w = dec.width
            sel = np.zeros((nwv, n))
            sel[:, iw:iw + nwv] = np.eye(nwv)
            Cz[IN[key]] = dec.C @ sel + dec.D[:, :w] @ raw_z + dec.D[:, w:] @ loc_z
            Cw[IN[key]] = dec.D[:, :w] @ raw_w + dec.D[:, w:] @ loc_w
            wave_rows.append((iw, dec.A @ sel + dec.B[:, :w] @ raw_z + dec.B[:, w:] @ loc_z,
                              dec.B[:, :w] @ raw_w + dec.B[:, w:] @ loc_w))
    Oz, Ow = J @ Cz, J @ Cw
    Phi, G = rk4_map(A_c, np.hstack([lin.B_tau, Bw_c]), lin.dt, lin.substeps)
    G_tau, G_w = G[:, :6], G[:, 6:]
    A, B = np.zeros((n, n)), np.zeros((n, nw))
    A[iy:iy + 12] = Phi @ Cz[IN["y"]] + G_tau @ Oz[OUT["tau"]]
    B[iy:iy + 12] = G_tau @ Ow[OUT["tau"]] + G_w
    A[im:im + nm], B[im:im + nm] = Oz[OUT["ms"].start + km], Ow[OUT["ms"].start + km]
    A[is_:is_ + ns], B[is_:is_ + ns] = Oz[OUT["ss"].start + ks], Ow[OUT["ss"].start + ks]
    for start, d, width, key in ((ib_sm, delay_sm, 6, "psm"), (ib_ms, delay_ms, 9, "pms")):
        if d == 0:
            continue
        A[start:start + width], B[start:start + width] = Oz[OUT[key]], Ow[OUT[key]]
        for i in range(1, d):
            A[start + width * i:start + width * (i + 1),
              start + width * (i - 1):start + width * i] = np.eye(width)
    for iw, Az, Aw in wave_rows:
        A[iw:iw + nwv], B[iw:iw + nwv] = Az, Aw
    C, D, outs, ins = port_outputs(lin, Cz, Cw, iy, n, terminated)
    states = ([f"q_m[{i}]" for i in range(3)] + [f"qd_m[{i}]" for i in range(3)]
              + [f"q_s[{i}]" for i in range(3)] + [f"qd_s[{i}]" for i in range(3)]
              + [f"master_state[{j}]" for j in km] + [f"slave_state[{j}]" for j in ks]
              + [f"packet_sm[{k}][{i}]" for k in range(delay_sm) for i in range(6)]
              + [f"packet_ms[{k}][{i}]" for k in range(delay_ms) for i in range(9)]
              + [f"wave_{side}[{j}]" for side in ("sm", "ms") for j in range(nwv)])
    name = f"{lin.scenario.name} {'closed loop' if terminated else 'two-port'}"
    return ct.ss(A, B, C, D, lin.dt, inputs=ins, outputs=outs, states=states, name=name)


def channel_delays(scenario) -> tuple[int, int]:
    """The scenario's constant delay in ticks, master to slave and slave to master."""
    from ..channels import CHANNELS

    ms, sm = CHANNELS.get(scenario.channel.kind).build(scenario.channel, scenario.simulation)
    return int(ms.ip[0]), int(sm.ip[0])


@dataclass(frozen=True)
class LinearLoop:
    """A scenario's loop linearised at an operating point (see the module doc).

    The frequency responses and the stability tests use the delay-free models with the
    channel's ``z^-d`` (:mod:`.delay_free`, :class:`~.delayed.DelayedLTI`): a few tens of
    states whatever the delay. The state-space models with the delays as shift registers,
    :attr:`two_port` and :attr:`closed_loop`, are built only when asked for.

    Attributes
    ----------
    core : CoreLinearisation
    delays : tuple of int
        Ticks master to slave, slave to master.
    free_two_port, free_closed_loop : DelayedLTI
        The ports open (inputs ``f_h``, ``f_e``) and closed by the scenario's operator and
        environment (input ``alpha_0``); each ``.free`` is a discrete python-control model.
    """

    core: CoreLinearisation
    delays: tuple
    free_two_port: object
    free_closed_loop: object

    @property
    def dt(self) -> float:
        return self.core.dt

    @cached_property
    def two_port(self):
        """:func:`assemble` with the ports open: ``control.StateSpace``, discrete, the delays
        as shift registers (thousands of states for a long delay; built on first use)."""
        return assemble(self.core, self.delays[0], self.delays[1], False)

    @cached_property
    def closed_loop(self):
        """:func:`assemble` closed by the operator and the environment (built on first use)."""
        return assemble(self.core, self.delays[0], self.delays[1], True)

    def admittance(self, w) -> np.ndarray:
        """``[v_m; v_s] = Y [f_h; f_e]`` at ``z = exp(j w dt)``, shape (n, 6, 6) complex."""
        z = np.exp(1j * np.asarray(w, float) * self.dt)
        return self.free_two_port.response(z)[:, 6:12, :]

    def environment_impedance(self, w) -> np.ndarray:
        """The scenario's linearised environment ``Z_e(jw) = B_e + K_e / (jw)``, (n, 3, 3)."""
        K, B = self.core.Z_e
        s = 1j * np.asarray(w, float)[:, None, None]
        return B[None] + K[None] / s

    @cached_property
    def _rho(self) -> float:
        from .delayed import spectral_radius

        return spectral_radius(self.free_closed_loop.companion()[0])

    def spectral_radius(self) -> float:
        """Largest eigenvalue magnitude of the closed loop (< 1: stable): of its companion
        matrix (the delays as shift registers), densely up to
        :data:`~.delayed.DENSE_LIMIT` states, else by ARPACK on the sparse matrix."""
        return self._rho

    @cached_property
    def _port_poles(self) -> np.ndarray:
        from .delayed import DENSE_LIMIT
        from .ports import sparse_unstable_port_poles, unstable_port_poles

        if self.free_two_port.nstates <= DENSE_LIMIT:
            return unstable_port_poles(self.two_port)
        return sparse_unstable_port_poles(self.free_two_port)

    def unstable_port_poles(self) -> np.ndarray:
        """Poles of ``h11``, ``h22`` on or outside the unit circle (:mod:`.ports`): from the
        dense Rosenbrock pencil of :attr:`two_port` up to :data:`~.delayed.DENSE_LIMIT`
        states, else by ARPACK on the zero dynamics (:func:`.ports.sparse_unstable_port_poles`)."""
        return self._port_poles


def linearise(scenario, pose=None) -> LinearLoop:
    """Linearise a validated scenario (see the module doc); both models at its own delay."""
    from .delay_free import delayed_loop

    core = linearise_core(scenario, pose)
    d_ms, d_sm = channel_delays(core.scenario)
    return LinearLoop(core, (d_ms, d_sm), delayed_loop(core, d_ms, d_sm, False),
                      delayed_loop(core, d_ms, d_sm, True))
