"""The linearisation checked against the simulator: sine responses and stability boundaries.

**Sine responses.** The scenario's loop, at rest at its initial pose, is driven by a small
operator drive ``alpha_0 = a sin(w t)`` on one axis; after the transients have decayed (twenty
times the slowest time constant of the linear model: ``e^-20``, 2e-9 of them, remain) a sinusoid with offset is fitted by least
squares over whole periods, and its complex amplitude compared with the linear model's. The
prediction treats the drive as the loop does: sampled by the controllers at each tick and
evaluated at every RK4 stage inside the plant's integration (:func:`sine_prediction`, with
:func:`~.linearise.rk4_sine_input`).

**Stability boundaries.** The delay in ticks at which the linear closed loop first has an
eigenvalue outside the unit circle (:func:`predicted_delay_boundary`), and the delay at which
the simulated loop, started at rest with a small initial velocity, first grows
(:func:`simulated_delay_boundary`: the slope of the log of the response's envelope over the
second half of the run is positive, or the run diverges). Both search by bisection, which
assumes one boundary in the searched range (stated with the result).

**Gain boundaries.** The same two tests as a scenario value changes (:func:`predicted_gain_boundary`,
:func:`simulated_gain_boundary`): one or several dotted keys set to one value, bisected between
a stable and an unstable end (for example both arms' ``mass_error``, whose ratio to the model is
the gain of four-channel's acceleration loop).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..errors import ParameterError
from .linearise import assemble, linearise_core, rk4_map, rk4_sine_input


def _terminated_plant(lin):
    A = lin.A_open + lin.B_f[:, :3] @ lin.op_y + lin.B_f[:, 3:] @ lin.env_y
    return A, lin.B_f[:, :3] @ lin.op_a


def sine_prediction(lin, w: float, axis: int, delays=(0, 0)) -> np.ndarray:
    """Complex amplitudes of ``(x_m, x_s, v_m, v_s, f_h, f_e)`` (shape (18,)) of the linear
    closed loop in steady state under ``alpha_0 = Im(exp(j w t))`` on ``axis``: the response to
    ``sin(w t)`` is ``Im(amplitude exp(j w t))``."""
    sys = assemble(lin, delays[0], delays[1], True)
    A_c, Bw_c = _terminated_plant(lin)
    held = rk4_map(A_c, Bw_c, lin.dt, lin.substeps)[1]
    moving = rk4_sine_input(A_c, Bw_c, lin.dt, lin.substeps, w)
    B = np.array(sys.B, dtype=complex)
    B[:12] += moving - held
    dt = lin.dt
    z = np.exp(1j * w * dt)
    Z = np.linalg.solve(z * np.eye(sys.nstates) - sys.A, B[:, axis])
    return np.asarray(sys.C) @ Z + np.asarray(sys.D)[:, axis]


class SineCheck(NamedTuple):
    """One frequency of :func:`sine_check`: ``predicted`` and ``simulated`` complex amplitudes
    of ``x_m[axis]``, ``x_s[axis]`` [m or rad] per newton of drive, and the relative error."""

    w: float
    predicted: np.ndarray
    simulated: np.ndarray
    error: float


def _fit(t, y, w):
    """Least-squares ``y = Re(c) sin + Im(c) cos + b``: returns ``c`` (``Im(c e^{jwt})``)."""
    M = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(M, y, rcond=None)
    return coef[0] + 1j * coef[1]


def sine_check(scenario, w_list, axis: int = 0, amplitude: float = 1e-3,
               settle: float = 20.0) -> list[SineCheck]:
    """Simulate small sine drives and compare with the linearisation (see the module doc).

    Parameters
    ----------
    scenario : Scenario
        At rest at its initial pose (its ``qd0`` is set to zero).
    w_list : sequence of float
        Angular frequencies [rad/s], > 0.
    axis : int
        Task axis driven, 0, 1 or 2.
    amplitude : float
        Drive amplitude [N or N m], small enough for the response to stay linear.
    settle : float
        Time simulated before the fit, in slowest time constants of the linear model [-].
    """
    from ..simulate import simulate
    from .linearise import channel_delays

    if axis not in (0, 1, 2):
        raise ParameterError(f"axis: expected 0, 1 or 2, got {axis}")
    lin = linearise_core(scenario)
    delays = channel_delays(lin.scenario)
    rho = _loop_radius(lin, *delays)
    if rho >= 1.0:
        raise ParameterError(f"{scenario.name}: the linear closed loop is unstable (spectral "
                             f"radius {rho:.6g}); expected a stable loop for a sine response")
    tau = -lin.dt / math.log(rho)
    out = []
    for w in w_list:
        period = 2 * math.pi / w
        n_per = max(3, int(math.ceil(1.0 / period)))
        duration = settle * tau + n_per * period
        duration = math.ceil(duration / lin.dt) * lin.dt
        amp = [0.0, 0.0, 0.0]
        amp[axis] = float(amplitude)
        sc = lin.scenario.replace(**{
            "simulation.duration": duration, "simulation.log_every": 1,
            "interaction.alpha_0.amplitude": amp, "interaction.alpha_0.frequency": float(w),
            "interaction.alpha_0.phase": 0.0, "interaction.alpha_0.bias": 0.0})
        tr = simulate(sc, raise_on_divergence=True)
        t = tr.t
        sel = t >= duration - n_per * period - 1e-12
        sim = np.array([_fit(t[sel], tr["xm"][sel, axis], w),
                        _fit(t[sel], tr["xs"][sel, axis], w)]) / amplitude
        pred_all = sine_prediction(lin, w, axis, delays)
        pred = np.array([pred_all[axis], pred_all[3 + axis]])
        err = float(np.max(np.abs(sim - pred)) / np.max(np.abs(pred)))
        out.append(SineCheck(float(w), pred, sim, err))
    return out


def spectral_radius(lin, delay: int) -> float:
    """Spectral radius of the closed loop with ``delay`` ticks each way."""
    return _loop_radius(lin, delay, delay)


def _loop_radius(lin, delay_ms: int, delay_sm: int) -> float:
    """Spectral radius of the closed loop (its companion matrix, :mod:`.delay_free`: dense up
    to 600 states, ARPACK beyond)."""
    from .delay_free import delayed_loop
    from .delayed import spectral_radius as radius

    return radius(delayed_loop(lin, delay_ms, delay_sm, True).companion()[0])


def _bisect(unstable, lo: int, hi: int) -> int:
    """The smallest integer in ``(lo, hi]`` for which ``unstable`` holds, given
    ``unstable(hi)`` and not ``unstable(lo)``."""
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if unstable(mid):
            hi = mid
        else:
            lo = mid
    return hi


class Boundary(NamedTuple):
    """A stability boundary: the first unstable delay [ticks] (None: none up to the range)."""

    ticks: int | None
    seconds: float | None
    searched: int


def predicted_delay_boundary(lin, max_ticks: int) -> Boundary:
    """The first delay (the same each way) at which the linear closed loop is unstable."""
    if spectral_radius(lin, 0) >= 1.0:
        return Boundary(0, 0.0, max_ticks)
    if spectral_radius(lin, max_ticks) < 1.0:
        return Boundary(None, None, max_ticks)
    d = _bisect(lambda d: spectral_radius(lin, d) >= 1.0, 0, max_ticks)
    return Boundary(d, d * lin.dt, max_ticks)


def grows(scenario, delay_ticks: int, duration: float, kick: float = 1e-3) -> bool:
    """Whether the simulated loop with ``delay_ticks`` each way, started at rest with the
    master's joint velocities ``kick`` [rad/s], grows (see the module doc)."""
    from ..simulate import simulate

    dt = scenario.simulation.dt
    sc = scenario.replace(**{
        "channel": {"kind": "delay", "delay": delay_ticks * dt},
        "simulation.duration": duration, "simulation.log_every": 1,
        "interaction.alpha_0.amplitude": 0.0, "interaction.alpha_0.bias": 0.0,
        "master.qd0": [kick, kick, kick], "slave.qd0": [0.0, 0.0, 0.0]})
    tr = simulate(sc)
    if tr.status != "ok":
        return True
    size = (np.abs(tr["xm"]).sum(1) + np.abs(tr["xs"]).sum(1) + np.abs(tr["vm"]).sum(1)
            + np.abs(tr["vs"]).sum(1))
    windows = np.array_split(size, 20)[10:]
    env = np.log(np.array([max(w.max(), 1e-300) for w in windows]))
    slope = np.polyfit(np.arange(len(env)), env, 1)[0]
    return bool(slope > 0.0)


def simulated_delay_boundary(scenario, max_ticks: int, duration: float) -> Boundary:
    """The first delay (ticks, the same each way) at which the simulated loop grows."""
    dt = scenario.simulation.dt
    if grows(scenario, 0, duration):
        return Boundary(0, 0.0, max_ticks)
    if not grows(scenario, max_ticks, duration):
        return Boundary(None, None, max_ticks)
    d = _bisect(lambda d: grows(scenario, d, duration), 0, max_ticks)
    return Boundary(d, d * dt, max_ticks)


def crosscheck_rows(scenario, analysis, sine_w=None, delay_max=None, duration: float = 20.0):
    """The checks of ``bilateral analyze --sine/--delay-boundary``: a JSON-ready dict and rows
    ``(check, value, verdict)`` for its table (prediction next to simulation)."""
    out, rows = {}, []
    if sine_w:
        res = sine_check(scenario, sine_w)
        out["sine"] = [{"w": r.w, "error": r.error,
                        "predicted": {"re": r.predicted.real.tolist(),
                                      "im": r.predicted.imag.tolist()},
                        "simulated": {"re": r.simulated.real.tolist(),
                                      "im": r.simulated.imag.tolist()}} for r in res]
        for r in res:
            rows.append((f"sine response at {r.w:g} rad/s, x_m and x_s on axis x",
                         f"relative error {r.error:.2g}",
                         "agrees" if r.error < 1e-3 else "differs"))
    if delay_max:
        lin = analysis.linear.core
        pred = predicted_delay_boundary(lin, delay_max)
        sim = simulated_delay_boundary(analysis.scenario, delay_max, duration)
        out["delay_boundary"] = {"predicted_ticks": pred.ticks, "simulated_ticks": sim.ticks,
                                 "dt": lin.dt, "searched_ticks": delay_max,
                                 "duration": duration}
        show = lambda b: "none" if b.ticks is None else f"{b.ticks} ticks ({b.seconds:g} s)"  # noqa: E731
        if pred.ticks is None or sim.ticks is None:
            agree = pred.ticks == sim.ticks
        else:
            agree = abs(pred.ticks - sim.ticks) <= 0.1 * max(pred.ticks, 1)
        rows.append((f"first unstable delay (up to {delay_max} ticks)",
                     f"predicted {show(pred)}, simulated {show(sim)}",
                     "agrees" if agree else "differs"))
    return out, rows


class GainBoundary(NamedTuple):
    """A stability boundary in a scenario value: the value where the loop turns unstable
    (bisected to ``rtol`` of the bracket) and the bracket searched."""

    value: float | None
    stable_end: float
    unstable_end: float


def _bisect_value(unstable, stable_end: float, unstable_end: float, rtol: float) -> float:
    a, b = float(stable_end), float(unstable_end)
    width = abs(b - a)
    while abs(b - a) > rtol * width:
        mid = 0.5 * (a + b)
        if unstable(mid):
            b = mid
        else:
            a = mid
    return 0.5 * (a + b)


def _with_value(scenario, keys, value):
    return scenario.replace(**{k: float(value) for k in keys})


def predicted_gain_boundary(scenario, keys, stable_end: float, unstable_end: float,
                            rtol: float = 1e-3) -> GainBoundary:
    """Where the linear closed loop turns unstable as the scenario values ``keys`` (dotted,
    all set to one value) go from ``stable_end`` to ``unstable_end``.

    Raises
    ------
    ParameterError
        The loop is unstable at ``stable_end`` or stable at ``unstable_end``.
    """
    from .linearise import channel_delays

    def unstable(v):
        sc = _with_value(scenario, keys, v)
        lin = linearise_core(sc)
        d_ms, d_sm = channel_delays(lin.scenario)
        return bool(_loop_radius(lin, d_ms, d_sm) >= 1.0)

    _check_bracket(unstable, keys, stable_end, unstable_end, "linear")
    return GainBoundary(_bisect_value(unstable, stable_end, unstable_end, rtol), stable_end,
                        unstable_end)


def simulated_gain_boundary(scenario, keys, stable_end: float, unstable_end: float,
                            duration: float, rtol: float = 1e-2) -> GainBoundary:
    """Where the simulated loop (started as in :func:`grows`) turns unstable."""
    from .linearise import channel_delays

    def unstable(v):
        sc = _with_value(scenario, keys, v)
        return grows(sc, channel_delays(sc)[0], duration)

    _check_bracket(unstable, keys, stable_end, unstable_end, "simulated")
    return GainBoundary(_bisect_value(unstable, stable_end, unstable_end, rtol), stable_end,
                        unstable_end)


def _check_bracket(unstable, keys, stable_end, unstable_end, what):
    if unstable(stable_end):
        raise ParameterError(f"{', '.join(keys)} = {stable_end:g}: the {what} loop is unstable "
                             "there; expected a stable end of the bracket")
    if not unstable(unstable_end):
        raise ParameterError(f"{', '.join(keys)} = {unstable_end:g}: the {what} loop is stable "
                             "there; expected an unstable end of the bracket")
