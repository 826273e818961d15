"""The two-port of a scenario whose arms are the 1-DOF mass-damper (``robot = "mass-damper"``).

Both plants are linear (``M xdd + B xd = f``), so the analysis needs no linearisation: the
scenario's values are read into a :class:`~.onedof.OneDofPair` and its closed-form hybrid
matrix (:func:`~.onedof.hybrid_closed_form`, continuous time, the delay exact as
``exp(-j w T)``) is the analysis. The simulator runs the same scenario sampled at ``dt``, with
the commands held over each tick and the master's estimate of the slave's velocity a backward
difference; :func:`sine_identification` measures ``H`` from simulated sine responses, which
agree with the closed form to ``O(w dt)`` (``docs/analysis.md``).

Mapping (position-position, ``compensation = "none"``, so that each command is the coupling's
force itself)::

    M_m, B_m = master.mass (1 + master.mass_error), master.damping      (the true plants)
    M_s, B_s = slave.mass (1 + slave.mass_error), slave.damping
    K_p, K_d, b_m, b_s = controllers.position_position.kp, kd, b_m, b_s
    T = channel.delay
    Z_h = alpha_m (1 + lambda / s)   (operator)      Z_e = alpha_s (1 + lambda / s)  (environment)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..robots.mass_damper import NAME as ROBOT, is_mass_damper
from .criteria import llewellyn, multiport_margin
from .hybrid import check_frequencies, frequency_grid, transmitted_impedance, transparency_error
from .hybrid import z_width as _z_width
from .onedof import OneDofPair, admittance_model, hybrid_closed_form

PADE_ORDER = 6
"""Order of the Pade approximant of each direction's delay in the state-space models (the
frequency responses use ``exp(-j w T)`` exactly)."""


def pair_of(scenario) -> OneDofPair:
    """The :class:`~.onedof.OneDofPair` of a 1-DOF scenario (module doc).

    Raises
    ------
    ParameterError
        The arms are not both the mass-damper, or a part has no closed form here: a controller
        pair other than ``position-position``, a compensation other than ``"none"``, a channel
        other than ``ideal`` or ``delay``, an operator or environment other than ``paper``.
    """
    if not is_mass_damper(scenario):
        raise ParameterError(f"master.robot, slave.robot: expected both {ROBOT!r} for the 1-DOF "
                             f"two-port, got {getattr(scenario.master, 'robot', 'planar3r')!r} "
                             f"and {getattr(scenario.slave, 'robot', 'planar3r')!r}")
    for key, value, known in (("controllers.kind", scenario.controllers.kind,
                               ("position-position",)),
                              ("channel.kind", scenario.channel.kind, ("ideal", "delay")),
                              ("operator.kind", scenario.operator.kind, ("paper",)),
                              ("environment.kind", scenario.environment.kind, ("paper",))):
        if value not in known:
            raise ParameterError(f"{key} = {value!r} has no closed-form two-port on the 1-DOF "
                                 f"axis; expected {' or '.join(known)}")
    pp = scenario.controllers.position_position
    if pp.compensation != "none":
        raise ParameterError(f"controllers.position_position.compensation = "
                             f"{pp.compensation!r}: the 1-DOF closed form takes the coupling's "
                             "force as the command; expected 'none'")
    m, s = scenario.master, scenario.slave
    num = lambda key, v: _scalar(f"controllers.position_position.{key}", v)  # noqa: E731
    return OneDofPair("position-position", M_m=m.mass * (1 + m.mass_error),
                      M_s=s.mass * (1 + s.mass_error), B_m=m.damping, B_s=s.damping,
                      K_p=num("kp", pp.kp), K_d=num("kd", pp.kd), b_m=num("b_m", pp.b_m),
                      b_s=num("b_s", pp.b_s), delay=float(getattr(scenario.channel, "delay", 0.0)))


def _scalar(key, v) -> float:
    arr = np.asarray(v, dtype=float)
    if arr.size != 1:
        raise ParameterError(f"{key}: expected one number on the 1-DOF axis, got {v!r}")
    return float(arr.ravel()[0])


def _lam(scenario) -> float:
    return _scalar("interaction.lambda", scenario.interaction.lam)


def terminations(scenario, w) -> tuple[np.ndarray, np.ndarray]:
    """``(Z_h, Z_e)`` [N s/m] of the paper's operator and environment at ``w`` [rad/s]:
    ``alpha_m (1 + lambda / (j w))`` and ``alpha_s (1 + lambda / (j w))``, shape (n,)."""
    it = scenario.interaction
    s = 1j * np.asarray(w, dtype=float)
    lam = _lam(scenario)
    return it.alpha_m * (1 + lam / s), it.alpha_s * (1 + lam / s)


def closed_loop_model(scenario, pade_order: int = PADE_ORDER):
    """The pair closed by the scenario's operator and environment, as a continuous
    python-control model in its minimal states: input ``alpha_0`` [N]; outputs ``v_h``,
    ``v_e`` [m/s], ``x_m``, ``x_s`` [m].

    States ``(x_m, v_m, x_s, v_s)`` and, with a delay, a Pade approximant of order
    ``pade_order`` (:func:`control.pade`) for each received signal (``x_s``, ``v_s`` at the
    master, ``x_m``, ``v_m`` at the slave)::

        M_m v_m' = alpha_0 - alpha_m (v_m + lambda x_m) + K_p (D x_s - x_m)
                   + K_d (D v_s - v_m) - (b_m + B_m) v_m
        M_s v_s' = K_p (D x_m - x_s) + K_d (D v_m - v_s) - (b_s + B_s) v_s
                   - alpha_s (v_s + lambda x_s)
    """
    import control as ct

    p = pair_of(scenario)
    it = scenario.interaction
    lam = _lam(scenario)
    if p.delay > 0:
        # the approximant of a unit delay, its time scaled by T: coefficients of order one
        # (realised directly for T, the companion form's entries span T^-6 and its A a
        # condition number near 1e35)
        pade = ct.tf2ss(ct.tf(*ct.pade(1.0, int(pade_order))))
        Ap, Bp, Cp, Dp = (np.asarray(m, dtype=float) for m in (pade.A, pade.B, pade.C, pade.D))
        Ap, Bp = Ap / p.delay, Bp / p.delay
    else:
        Ap, Bp, Cp, Dp = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    q = Ap.shape[0]
    n = 4 + 4 * q
    A = np.zeros((n, n))
    A[0, 1] = A[2, 3] = 1.0
    delayed = []   # the rows D (signal) as functions of the state
    for k, src in enumerate((2, 3, 0, 1)):   # x_s, v_s to the master; x_m, v_m to the slave
        z = slice(4 + k * q, 4 + (k + 1) * q)
        A[z, z] = Ap
        A[z, src] += Bp[:, 0]
        row = np.zeros(n)
        row[z] = Cp[0]
        row[src] += Dp[0, 0]
        delayed.append(row)
    d_xs, d_vs, d_xm, d_vm = delayed
    e = np.eye(n)
    A[1] = (-it.alpha_m * (e[1] + lam * e[0]) + p.K_p * (d_xs - e[0]) + p.K_d * (d_vs - e[1])
            - (p.b_m + p.B_m) * e[1]) / p.M_m
    A[3] = (p.K_p * (d_xm - e[2]) + p.K_d * (d_vm - e[3]) - (p.b_s + p.B_s) * e[3]
            - it.alpha_s * (e[3] + lam * e[2])) / p.M_s
    B = np.zeros((n, 1))
    B[1, 0] = 1.0 / p.M_m
    C = e[[1, 3, 0, 2]]
    return ct.ss(A, B, C, np.zeros((4, 1)), inputs=["alpha_0"],
                 outputs=["v_h", "v_e", "x_m", "x_s"], name=f"{scenario.name} closed loop")


@dataclass(frozen=True)
class OneDofAnalysis:
    """The closed-form two-port of a 1-DOF scenario; the interface of
    :class:`~.analysis.Analysis` with one axis.

    Attributes
    ----------
    scenario : Scenario
    pair : OneDofPair
    w : ndarray, shape (n,)
        Angular frequencies [rad/s].
    H : ndarray, shape (n, 2, 2), complex
        Hybrid matrix.
    Z_e, Z_t : ndarray, shape (n, 1, 1), complex
        The environment's impedance and the one the operator feels [N s/m].
    two_port, closed_loop : control.StateSpace
        Continuous-time models (:func:`~.onedof.admittance_model`, :func:`closed_loop_model`).
    """

    scenario: object
    pair: OneDofPair
    w: np.ndarray
    H: np.ndarray
    Z_e: np.ndarray
    Z_t: np.ndarray
    two_port: object
    closed_loop: object
    axes = ("x",)

    def transparency_error(self) -> np.ndarray:
        return transparency_error(self.Z_t, self.Z_e)

    def llewellyn(self):
        return llewellyn(self.H)

    def multiport_margin(self) -> np.ndarray:
        return multiport_margin(self.H)[0]

    def z_width(self):
        return _z_width(self.H)

    def port_poles(self) -> np.ndarray:
        """Poles of ``h11`` and ``h22``: the roots of ``s Z_s'`` (``Z_s' = M_s s + B_s + b_s +
        K_d + K_p / s``), for position-position without delay; with a delay ``h11`` has the
        same poles (``D^2`` is entire). [rad/s], complex."""
        p = self.pair
        return np.roots([p.M_s, p.B_s + p.b_s + p.K_d, p.K_p])

    def max_real_pole(self) -> float:
        """Largest real part of the closed loop's eigenvalues [1/s] (< 0: stable)."""
        return float(np.max(np.linalg.eigvals(self.closed_loop.A).real))

    def header(self) -> str:
        return (f"{self.scenario.name} ({self.scenario.controllers.kind}), 1-DOF mass-damper "
                f"pair, closed form (continuous time, delay exp(-j w T))")

    def verdicts(self) -> list[tuple[str, str, str]]:
        re = self.max_real_pole()
        ll = self.llewellyn()
        poles = self.port_poles()
        j = int(np.argmin(ll.eta[:, 0]))
        te = self.transparency_error()
        _, _, width = self.z_width()
        pre = bool(np.all(poles.real < 0))
        rows = [
            ("closed loop (scenario's operator and environment)",
             f"max Re(eigenvalue) {re:.6g} 1/s" + (f" (Pade {PADE_ORDER})" if self.pair.delay
                                                   else ""), "stable" if re < 0 else "unstable"),
            ("h11, h22 poles in the open left half plane",
             f"max Re(pole) {np.max(poles.real):.4g} rad/s", "holds" if pre else "fails"),
            ("Llewellyn, axis x", f"min eta {ll.eta[j, 0]:.4g} at {self.w[j]:.4g} rad/s",
             "holds" if pre and bool(np.all(ll.holds[:, 0])) else "fails"),
            ("transparency error |Z_t - Z_e| / |Z_e|",
             f"median {np.nanmedian(te):.3g}, max {np.nanmax(te):.3g}", "info"),
            ("Z-width (rigid over free)",
             f"x {np.min(width):.1f} to {np.max(width):.1f} dB", "info"),
        ]
        return rows

    def to_dict(self) -> dict:
        ll = self.llewellyn()
        _, _, width = self.z_width()

        def cplx(a):
            a = np.asarray(a)
            return {"re": np.real(a).tolist(), "im": np.imag(a).tolist()}

        h = self.H
        return {
            "scenario": self.scenario.name, "controllers": self.scenario.controllers.kind,
            "model": "1-DOF closed form", "dt": float(self.scenario.simulation.dt),
            "pair": {k: getattr(self.pair, k) for k in self.pair.__dataclass_fields__},
            "closed_loop_max_real_eigenvalue": self.max_real_pole(),
            "port_poles": cplx(self.port_poles()),
            "w": self.w.tolist(),
            "h11_diag": cplx(h[:, 0, 0:1]), "h12_diag": cplx(h[:, 0:1, 1]),
            "h21_diag": cplx(h[:, 1, 0:1]), "h22_diag": cplx(h[:, 1:2, 1]),
            "Z_t_diag": cplx(self.Z_t[:, 0, :]), "Z_e_diag": cplx(self.Z_e[:, 0, :]),
            "transparency_error": np.nan_to_num(self.transparency_error(), nan=-1).tolist(),
            "llewellyn_eta": np.where(np.isfinite(ll.eta), ll.eta, 1e300).tolist(),
            "llewellyn_holds": ll.holds.tolist(),
            "z_width_db": width.tolist(),
            "verdicts": [{"check": c, "value": v, "verdict": r} for c, v, r in self.verdicts()],
        }


def analyze_onedof(scenario, *, w=None, w_min=None, w_max=None, points: int = 200
                   ) -> OneDofAnalysis:
    """The closed-form two-port of a 1-DOF scenario (module doc).

    The default band is that of :func:`~.analysis.default_band` (to 90 % of the simulator's
    Nyquist frequency ``pi / dt``), and a band must stay below ``pi / dt``: the closed form
    describes the sampled loop only well below it.

    Raises
    ------
    ParameterError
        A part without a closed form (:func:`pair_of`) or a bad band.
    """
    pair = pair_of(scenario)
    dt = float(scenario.simulation.dt)
    if w is None:
        w = frequency_grid(0.1 if w_min is None else w_min,
                           0.9 * math.pi / dt if w_max is None else w_max, points)
    w = check_frequencies(w)
    if np.max(w) >= math.pi / dt:
        raise ParameterError(f"w_max: expected below the Nyquist frequency pi/dt = "
                             f"{math.pi / dt:.6g} rad/s, got {np.max(w):.6g}")
    H = hybrid_closed_form(pair, w)
    _, ze = terminations(scenario, w)
    Z_e = ze[:, None, None]
    return OneDofAnalysis(scenario, pair, w, H, Z_e, transmitted_impedance(H, Z_e),
                          admittance_model(pair, PADE_ORDER), closed_loop_model(scenario))


# ------------------------------------------------------------------ checked by simulation

def _fit(t, y, w):
    """Complex amplitude ``c`` of ``y ~ Im(c e^{j w t}) + offset`` (least squares)."""
    M = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(M, y, rcond=None)
    return coef[0] + 1j * coef[1]


def simulated_phasors(scenario, w: float, amplitude: float = 1.0, settle: float = 15.0,
                      alpha_s: float | None = None) -> dict:
    """Complex amplitudes of ``v_m``, ``v_s``, ``f_h``, ``f_e`` in the simulated steady state
    under ``alpha_0 = amplitude sin(w t)``, per newton of drive.

    The run lasts ``settle`` slowest time constants of :func:`closed_loop_model`
    (``e^-15``, 3e-7 of the transient, remains) and then whole periods (at least three, and
    at least 1 s) over which the sinusoids are fitted. ``alpha_s`` replaces the environment's.
    """
    from ..simulate import simulate

    over = {} if alpha_s is None else {"interaction.alpha_s": float(alpha_s)}
    sc = scenario.replace(**over) if over else scenario
    eig = np.linalg.eigvals(closed_loop_model(sc).A)
    slowest = -float(np.max(eig.real))
    if slowest <= 0:
        raise ParameterError(f"{sc.name}: the closed loop is unstable (max Re(eigenvalue) "
                             f"{-slowest:.6g} 1/s); expected a stable loop for a sine response")
    dt = float(sc.simulation.dt)
    period = 2 * math.pi / w
    n_per = max(3, int(math.ceil(1.0 / period)))
    duration = math.ceil((settle / slowest + n_per * period) / dt) * dt
    sc = sc.replace(**{"simulation.duration": duration, "simulation.log_every": 1,
                       "master.q0": [0.0], "master.qd0": [0.0], "slave.q0": [0.0],
                       "slave.qd0": [0.0],
                       "interaction.alpha_0.amplitude": float(amplitude),
                       "interaction.alpha_0.frequency": float(w),
                       "interaction.alpha_0.phase": 0.0, "interaction.alpha_0.bias": 0.0})
    tr = simulate(sc, raise_on_divergence=True)
    t = tr.t
    sel = t >= duration - n_per * period - 1e-12
    return {g: _fit(t[sel], tr[g][sel, 0], w) / amplitude for g in ("vm", "vs", "fh", "fe")}


def sine_identification(scenario, w_list, amplitude: float = 1.0) -> np.ndarray:
    """The hybrid matrix measured from simulated sine responses, shape (n, 2, 2).

    At each frequency two runs: the slave free (``alpha_s = 0``, so ``f_e = 0``) gives
    ``h11 = f_h / v_h`` and ``h21 = -v_e / v_h``; the scenario's environment then gives
    ``h12 = (f_h - h11 v_h) / f_e`` and ``h22 = (-v_e - h21 v_h) / f_e``.

    Raises
    ------
    ParameterError
        The scenario has no closed form (:func:`pair_of`), its environment is free
        (``alpha_s = 0``), or a closed loop is unstable.
    """
    pair_of(scenario)
    if scenario.interaction.alpha_s == 0:
        raise ParameterError("interaction.alpha_s: expected an environment (!= 0) to identify "
                             "h12 and h22, got 0")
    out = np.empty((len(w_list), 2, 2), dtype=complex)
    for i, w in enumerate(w_list):
        a = simulated_phasors(scenario, w, amplitude, alpha_s=0.0)
        b = simulated_phasors(scenario, w, amplitude)
        h11 = a["fh"] / a["vm"]
        h21 = -a["vs"] / a["vm"]
        out[i] = [[h11, (b["fh"] - h11 * b["vm"]) / b["fe"]],
                  [h21, (-b["vs"] - h21 * b["vm"]) / b["fe"]]]
    return out


def onedof_crosscheck(scenario, analysis, sine_w=None, delay_max=None, sweep=None):
    """The checks of ``bilateral analyze --sine`` on a 1-DOF scenario: the hybrid matrix
    identified from simulated sine responses (:func:`sine_identification`) against the closed
    form, entry by entry; a JSON-ready dict and table rows.

    The sampled loop differs from the continuous closed form by the commands held over each
    tick and the master's backward difference of the received ``x_s`` (half a tick each: a
    phase of ``w dt / 2``), so an entry "agrees" when its relative error is below ``w dt``.

    Raises
    ------
    ParameterError
        ``--delay-boundary`` or a Z-width sweep, which the 1-DOF closed form does not search.
    """
    if delay_max:
        raise ParameterError("delay_boundary: the 1-DOF closed form has no sampled model to "
                             "search; expected --sine only (the planar arms' analysis "
                             "searches delay boundaries)")
    if sweep:
        raise ParameterError("sweep_dt, sweep_delay: the 1-DOF closed form is continuous "
                             "(no dt); expected --sine, or --sweep-dt with --passive-z-width")
    if not sine_w:
        return {}, []
    dt = float(scenario.simulation.dt)
    Hs = sine_identification(scenario, sine_w)
    Hc = hybrid_closed_form(analysis.pair, sine_w)
    err = np.abs(Hs - Hc) / np.abs(Hc)
    names = ("h11", "h12", "h21", "h22")
    out = {"sine_identification": [
        {"w": float(w), "tolerance": float(w * dt),
         **{n: {"closed_form": [float(Hc[i].ravel()[k].real), float(Hc[i].ravel()[k].imag)],
                "simulated": [float(Hs[i].ravel()[k].real), float(Hs[i].ravel()[k].imag)],
                "relative_error": float(err[i].ravel()[k])} for k, n in enumerate(names)}}
        for i, w in enumerate(sine_w)]}
    rows = [(f"H from simulated sines at {w:g} rad/s vs closed form",
             "relative error " + ", ".join(f"{n} {err[i].ravel()[k]:.2g}"
                                           for k, n in enumerate(names)),
             "agrees" if np.all(err[i] < w * dt) else "differs")
            for i, w in enumerate(sine_w)]
    return out, rows
