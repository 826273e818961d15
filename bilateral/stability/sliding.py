"""The slave's sliding condition: does ``K_g`` dominate the model error?

With the slave law ``f_s = Mhat_s u + Chat_s xd_s + f_e``,
``u = u0 - K_g sw(S)``, ``u0 = a_m - M_ds^-1 (B_ds ed_s + K_ds e_s + f_e)``, and the true slave
``M_s xdd_s + C_s xd_s = f_s - f_e``, the sliding variable of eq. (7) obeys::

    Sdot = -K_g sw(S) + E_s u + M_s^-1 (Chat_s - C_s) xd_s + (a_m - xdd_m)
         = -(I + E_s) K_g sw(S) + d,
    d    = E_s u0 + M_s^-1 (Chat_s - C_s) xd_s + (a_m - xdd_m),     E_s = M_s^-1 Mhat_s - I

and the master's prediction error is ``a_m - xdd_m = -E_m a_m - M_m^-1 (Chat_m - C_m) xd_m``
(``Mhat_m, Chat_m`` from the master's estimate, taken as the nominal model). With
``A = I + E_s = M_s^-1 Mhat_s``, a diagonal ``K_g = diag(k)`` and ``sw = sign`` outside the
boundary layer::

    S_i Sdot_i <= -|S_i| (A_ii k_i - sum_{j != i} |A_ij| k_j - |d_i|)

so ``V_s = S^T S / 2`` decreases (and ``S`` reaches 0 in finite time) wherever the
*capability* ``A_ii k_i - sum_{j != i} |A_ij| k_j`` exceeds ``|d_i|`` on every axis. In task
coordinates ``A`` is far from diagonal when the links' masses are wrong by different factors
(at home the task-space inertia has eigenvalues 0.017, 1.35, 2.44, the smallest almost a pure
rotation): at the home pose with masses ``(1.3, 1.3, 0.7)`` kg against a nominal 1 kg the
rotational row of ``|A - I|`` sums to 4.4. A scalar ``k_g`` then cannot dominate, but a per-axis ``k`` can whenever the
comparison matrix of ``A`` is an M-matrix (:func:`required_gain` solves the linear programme).
This module bounds ``|d_i|`` from

- assumed per-axis bounds on ``|xd_m|, |xd_s|, |a_m|, |u0|`` and on the workspace
  (:class:`SignalBounds`; by default factors times the peaks of the ideal closed loop of
  :mod:`bilateral.stability.closed_loop` over the scenario's duration),
- ``E`` and the Coriolis error at a sample of configurations in that workspace, for the
  scenario's true plant or for every vertex of an assumed mass box ``m (1 +/- uncertainty)``.

The Coriolis error is quadratic in the task velocity,
``M^-1 (Chat - C)(q, xd) xd = (xd^T H_i(q) xd)_i``; ``H_i`` is recovered exactly by
polarisation and ``|xd^T H_i xd| <= sum_jk |H_i,jk| vbar_j vbar_k``.

:func:`sliding_along_trace` evaluates ``d(t)`` exactly along a simulated trace instead.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..robots import planar3r_kernels as _pk
from ..robots import task_space_kernels as _tk
from ..robots.planar3r import Planar3R
from ..plants import build_arm
from ..channels.delay import delay_steps
from ..validation import as_array, as_matrix3

N_RANDOM = 32
"""Random workspace samples added to the 27 points of the box's grid (seeded)."""


@dataclass(frozen=True, eq=False)
class SignalBounds:
    """Per-axis bounds on the signals the slave's model error depends on.

    Attributes
    ----------
    v_m, v_s : ndarray, shape (3,)
        ``|xd_m|``, ``|xd_s|`` [m/s, m/s, rad/s].
    a_m : ndarray, shape (3,)
        ``|a_m|``, the master's commanded acceleration [m/s^2, m/s^2, rad/s^2].
    u0 : ndarray, shape (3,)
        ``|u0|``, the slave's command before switching [m/s^2, m/s^2, rad/s^2].
    x_m, x_s : ndarray, shape (3,)
        Half-widths of the task-space box around home that each arm stays in [m, m, rad].
    source : str
        Where the numbers come from, in words.
    """

    v_m: np.ndarray
    v_s: np.ndarray
    a_m: np.ndarray
    u0: np.ndarray
    x_m: np.ndarray
    x_s: np.ndarray
    source: str = "given"

    def __post_init__(self):
        for name in ("v_m", "v_s", "a_m", "u0", "x_m", "x_s"):
            value = getattr(self, name)
            arr = np.asarray(value, dtype=object)
            arr = (as_array(name, value, ()) * np.ones(3) if arr.ndim == 0
                   else as_array(name, value, (3,)))
            if np.any(arr < 0):
                raise ParameterError(f"{name}: expected bounds >= 0, got {arr.tolist()}")
            object.__setattr__(self, name, arr)

    def to_dict(self) -> dict:
        """The bounds as JSON-ready Python (infinite bounds as ``None``)."""
        from .items import plain

        return plain({"source": self.source, **{name: getattr(self, name) for name in
                                                ("v_m", "v_s", "a_m", "u0", "x_m", "x_s")}})


class _UnboundedSignals(SignalBounds):
    """Signal bounds of an ideal closed loop that grows without bound (every bound infinite)."""

    def __init__(self, source: str):
        for name in ("v_m", "v_s", "a_m", "u0", "x_m", "x_s"):
            object.__setattr__(self, name, np.full(3, np.inf))
        object.__setattr__(self, "source", source)


@dataclass(frozen=True, eq=False)
class SlidingReport:
    """The sliding condition, per task axis.

    Attributes
    ----------
    k_g : ndarray, shape (3,)
        Switching gains [m/s^2].
    capability : ndarray, shape (3,)
        ``A_ii k_i - sum_{j != i} |A_ij| k_j`` at the worst sample [m/s^2].
    disturbance : ndarray, shape (3,)
        The bound on ``|d_i|`` at the worst sample [m/s^2].
    margin_axes : ndarray, shape (3,)
        ``min over samples of capability - disturbance`` [m/s^2].
    margin : float
        ``min(margin_axes)`` [m/s^2]; > 0: the condition holds.
    worst_axis : int
    e_norm : float
        ``max_i sum_j |E_s,ij|`` over the samples [1], the size of the slave's inertia error.
    signal_bounds : SignalBounds
    parameters : str
        Which true parameters were assumed.
    n_samples : int
        Workspace configurations evaluated per arm.
    """

    k_g: np.ndarray
    capability: np.ndarray
    disturbance: np.ndarray
    margin_axes: np.ndarray
    margin: float
    worst_axis: int
    e_norm: float
    signal_bounds: SignalBounds
    parameters: str
    n_samples: int

    @property
    def holds(self) -> bool:
        return bool(self.margin > 0)

    def to_dict(self) -> dict:
        """The report as JSON-ready Python (non-finite numbers as ``None``)."""
        from .items import plain

        return plain({"holds": self.holds, "margin": self.margin, "worst_axis": self.worst_axis,
                      "k_g": self.k_g, "capability": self.capability,
                      "disturbance": self.disturbance, "margin_axes": self.margin_axes,
                      "e_norm": self.e_norm, "parameters": self.parameters,
                      "n_samples": self.n_samples,
                      "signal_bounds": self.signal_bounds.to_dict()})

    @property
    def capability_worst(self) -> float:
        return float(self.capability[self.worst_axis])

    @property
    def disturbance_worst(self) -> float:
        return float(self.disturbance[self.worst_axis])


def _k_g(scenario) -> np.ndarray:
    return np.broadcast_to(np.asarray(scenario.controllers.slave.k_g, dtype=float), (3,)).copy()


def _initial_task_state(arm: Planar3R, spec) -> tuple[np.ndarray, np.ndarray]:
    q0 = np.array(spec.q0 if spec.q0 is not None else spec.home, dtype=float)
    return arm.task_position(q0), arm.joint_to_task_velocity(q0, np.array(spec.qd0, float))


MOTION_FACTOR = 1.25
"""Default factor on the ideal loop's peaks of ``|x|``, ``|xd|`` (:func:`signal_envelope`)."""

ACCEL_FACTOR = 2.5
"""Default factor on the ideal loop's peaks of ``|a_m|``, ``|u0|`` (:func:`signal_envelope`)."""


def check_factor(value, name: str) -> float:
    """A factor on the ideal loop's peaks as a float >= 1.

    Parameters
    ----------
    value : float
    name : str
        How the caller calls it, for the message (``"motion_factor"``; the command line
        passes ``"--motion-factor"``).

    Raises
    ------
    ParameterError
        Not a finite number >= 1; the message starts with ``name``.
    """
    f = float(as_array(name, value, ()))
    if f < 1:
        raise ParameterError(f"{name}: expected a value >= 1, got {f}")
    return f


def check_uncertainty(value, name: str = "uncertainty") -> float:
    """A relative mass error ``0 <= eps < 1`` as a float.

    Parameters
    ----------
    value : float
    name : str
        How the caller calls it, for the message (the command line passes
        ``"--uncertainty"``).

    Raises
    ------
    ParameterError
        Not a finite number in ``[0, 1)``; the message starts with ``name``.
    """
    eps = float(as_array(name, value, ()))
    if not 0.0 <= eps < 1.0:
        raise ParameterError(f"{name}: expected a relative mass error 0 <= uncertainty < 1, "
                             f"got {eps}")
    return eps


def signal_envelope(scenario, motion_factor: float = MOTION_FACTOR,
                    accel_factor: float = ACCEL_FACTOR) -> SignalBounds:
    """Factors times the per-axis peaks of the ideal closed loop over the scenario's run.

    The ideal loop (:func:`bilateral.stability.closed_loop.ideal_response`) starts from the
    scenario's initial state and is driven by its ``alpha_0(t)``; its peaks include the
    transient. The factors cover what the ideal loop leaves out: the master's model error and
    the slave's departures from ``S = 0`` (chattering). On the built-in scenarios the simulated
    peaks of ``|x|`` and ``|xd|`` are within 1.026 x the ideal loop's and those of ``|a_m|``,
    ``|u0|`` within 2.012 x (``tests/stability/test_sliding.py`` measures it), hence the
    defaults 1.25 and 2.5. The workspace that :func:`sliding_condition` samples is the box of
    ``motion_factor x`` the position peaks, so a larger factor also reaches more stretched arm
    configurations, where the Coriolis error grows like ``1 / sin q2``.

    Parameters
    ----------
    scenario : Scenario
    motion_factor : float
        Factor on the peaks of ``|x_m|, |x_s|, |xd_m|, |xd_s|``, >= 1.
    accel_factor : float
        Factor on the peaks of ``|a_m|, |u0|``, >= 1.

    Returns
    -------
    SignalBounds

    Raises
    ------
    ParameterError
        A factor < 1.
    """
    from .closed_loop import ideal_response
    from .conditions import StabilityGains

    fm = check_factor(motion_factor, "motion_factor")
    fa = check_factor(accel_factor, "accel_factor")
    g = StabilityGains.from_scenario(scenario)
    xm0, vm0 = _initial_task_state(build_arm(scenario.master).true, scenario.master)
    xs0, vs0 = _initial_task_state(build_arm(scenario.slave).true, scenario.slave)
    a0 = scenario.interaction.alpha_0
    _, sig = ideal_response(g, np.concatenate([xm0, xs0, vm0, vs0]),
                            scenario.simulation.duration, 1e-2, a0.amplitude, a0.frequency,
                            a0.phase, a0.bias)
    peak = {k: np.abs(v).max(axis=0) for k, v in sig.items()}
    if not all(np.all(np.isfinite(v)) for v in peak.values()):
        # the ideal closed loop is unbounded: no finite K_g dominates its model error
        return _UnboundedSignals(source=f"ideal closed loop over "
                                 f"{scenario.simulation.duration:g} s is unbounded")
    return SignalBounds(fm * peak["v_m"], fm * peak["v_s"], fa * peak["a_m"], fa * peak["u0"],
                        fm * peak["x_m"], fm * peak["x_s"],
                        source=f"ideal closed loop over {scenario.simulation.duration:g} s, "
                        f"peaks x {fm:g} (motion), x {fa:g} (acceleration)")


def _workspace(arm: Planar3R, half_width: np.ndarray, seed: int = 0) -> list[np.ndarray]:
    """Joint configurations reaching task points of the box ``|x_i| <= half_width_i``.

    Points out of reach or at the singularity are left out; the home pose (the box's centre)
    is always in.
    """
    rng = np.random.default_rng(seed)
    grid = [np.array(p) * half_width for p in itertools.product((-1.0, 0.0, 1.0), repeat=3)]
    pts = grid + [rng.uniform(-1, 1, 3) * half_width for _ in range(N_RANDOM)]
    elbow = "up" if arm.home[1] > 0 else "down"
    out = []
    for x in pts:
        try:
            out.append(arm.inverse_kinematics(arm.x_home + x, elbow))
        except ParameterError:  # out of reach or singular: not part of the workspace
            continue
    return out


def _coriolis_forms(q, dtheta, kin, m_true) -> np.ndarray:
    """``H`` with ``M^-1 (Chat - C)(q, xd) xd = (xd^T H_i xd)_i``, shape (3, 3, 3).

    ``C_x`` is linear in the base parameters, so ``Chat - C = C_x(theta_nominal - theta_true)``;
    ``xd -> C_x(q, J^-1 xd) xd`` is quadratic and polarisation recovers ``H`` exactly.
    """
    ji = np.linalg.inv(_pk.jacobian(q, kin))

    def f(x):
        return np.linalg.solve(m_true, _tk.task_coriolis_matrix(q, ji @ x, dtheta, kin) @ x)

    eye = np.eye(3)
    diag = [f(eye[j]) for j in range(3)]
    h = np.empty((3, 3, 3))
    for j in range(3):
        h[:, j, j] = diag[j]
        for k in range(j + 1, 3):
            off = 0.5 * (f(eye[j] + eye[k]) - diag[j] - diag[k])
            h[:, j, k] = h[:, k, j] = off
    return h


def _true_sets(nominal: Planar3R, true: Planar3R, uncertainty):
    if uncertainty is None:
        return [true], "the scenario's true plant"
    eps = check_uncertainty(uncertainty)
    m = np.array(nominal.masses)
    sets = [Planar3R(tuple(m * (1 + eps * np.array(s))), nominal.lengths, nominal.link_model,
                     nominal.home) for s in itertools.product((-1.0, 1.0), repeat=3)]
    return sets, f"every vertex of masses x (1 +/- {eps:g})"


def _arm_terms(arms, half_width, accel, speed, uncertainty):
    """Per sample and true parameter set: ``E = M^-1 Mhat - I``, the bound ``|E| accel`` and
    the Coriolis bound; arrays of shape (n, 3, 3), (n, 3), (n, 3)."""
    sets, words = _true_sets(arms.nominal, arms.true, uncertainty)
    qs = _workspace(arms.nominal, half_width)
    errs, e_acc, cor = [], [], []
    kin = arms.nominal.kin
    for q in qs:
        m_nom = _tk.task_mass_matrix(q, arms.nominal.theta, kin)
        for true in sets:
            m_true = _tk.task_mass_matrix(q, true.theta, kin)
            e = np.linalg.solve(m_true, m_nom) - np.eye(3)
            h = _coriolis_forms(q, arms.nominal.theta - true.theta, kin, m_true)
            errs.append(e)
            e_acc.append(np.abs(e) @ accel)
            cor.append(np.einsum("ijk,j,k->i", np.abs(h), speed, speed))
    return np.array(errs), np.array(e_acc), np.array(cor), len(qs), words


def comparison_matrix(err: np.ndarray) -> np.ndarray:
    """``C`` with ``C_ii = A_ii``, ``C_ij = -|A_ij|`` for ``A = I + err``; shape (..., 3, 3).

    The capability of the switching gains ``k`` is ``C @ k``.
    """
    a = err + np.eye(3)
    c = -np.abs(a)
    idx = np.arange(3)
    c[..., idx, idx] = a[..., idx, idx]
    return c


def _sliding_arrays(scenario, b: SignalBounds, uncertainty):
    """Per slave sample: ``E_s`` (n, 3, 3) and the bound on ``|d|`` (n, 3)."""

    slave, master = build_arm(scenario.slave), build_arm(scenario.master)
    err, e_u0, cor_s, n_s, words = _arm_terms(slave, b.x_s, b.u0, b.v_s, uncertainty)
    _, e_am, cor_m, n_m, _ = _arm_terms(master, b.x_m, b.a_m, b.v_m, uncertainty)
    master_d = (e_am + cor_m).max(axis=0)                       # (3,)
    return err, e_u0 + cor_s + master_d, min(n_s, n_m), words


def sliding_condition(scenario, signal_bounds: SignalBounds | None = None,
                      uncertainty: float | None = None, motion_factor: float = MOTION_FACTOR,
                      accel_factor: float = ACCEL_FACTOR) -> SlidingReport:
    """Bound the slave's model error over a workspace sample and compare it with ``K_g``.

    Parameters
    ----------
    scenario : Scenario
    signal_bounds : SignalBounds, optional
        Assumed signal bounds; default :func:`signal_envelope` with the two factors.
    uncertainty : float, optional
        Relative mass error ``0 <= eps < 1``: bound over every vertex of the box
        ``nominal masses x (1 +/- eps)`` (both arms) instead of the scenario's true plants.
    motion_factor, accel_factor : float
        See :func:`signal_envelope`.

    Returns
    -------
    SlidingReport

    Raises
    ------
    ParameterError
        ``uncertainty`` outside ``[0, 1)`` or a factor < 1.
    """
    b = signal_bounds if signal_bounds is not None else signal_envelope(
        scenario, motion_factor, accel_factor)
    k = _k_g(scenario)
    if isinstance(b, _UnboundedSignals):  # nothing to sample: the condition cannot hold
        inf = np.full(3, np.inf)
        return SlidingReport(k_g=k, capability=np.full(3, np.nan), disturbance=inf,
                             margin_axes=-inf, margin=-np.inf, worst_axis=0, e_norm=np.nan,
                             signal_bounds=b, parameters="not evaluated", n_samples=0)
    err, disturbance, n, words = _sliding_arrays(scenario, b, uncertainty)
    capability = comparison_matrix(err) @ k                      # (n, 3)
    per = capability - disturbance
    worst_sample = per.argmin(axis=0)
    margin_axes = per.min(axis=0)
    axis = int(margin_axes.argmin())
    return SlidingReport(
        k_g=k, capability=capability[worst_sample, range(3)],
        disturbance=disturbance[worst_sample, range(3)], margin_axes=margin_axes,
        margin=float(margin_axes[axis]), worst_axis=axis,
        e_norm=float(np.abs(err).sum(axis=2).max()), signal_bounds=b, parameters=words,
        n_samples=n)


def required_gain(scenario, relative_margin: float = 0.1, signal_bounds=None,
                  uncertainty: float | None = None, motion_factor: float = MOTION_FACTOR,
                  accel_factor: float = ACCEL_FACTOR, k_min: float = 0.0,
                  digits: int | None = None) -> np.ndarray:
    """Switching gains whose sliding margin is ``relative_margin`` of the capability on every
    axis and sample: ``C k (1 - m) >= d`` (:func:`comparison_matrix`).

    A common ``k I`` (the paper's ``K_g = k_g I``) when one exists; otherwise the per-axis
    ``k`` of smallest sum (linear programme).

    Parameters
    ----------
    scenario, signal_bounds, uncertainty, motion_factor, accel_factor
        As in :func:`sliding_condition`.
    relative_margin : float
        ``0 <= m < 1``.
    k_min : float
        Lower bound on every gain [m/s^2].
    digits : int, optional
        Round every gain up to this many significant digits, and scale up until the rounded
        gains still satisfy every constraint (off-diagonal terms make rounding one gain up
        cost the others capability).

    Returns
    -------
    ndarray, shape (3,)
        ``k`` [m/s^2] (three equal entries when a common gain suffices).

    Raises
    ------
    ParameterError
        ``relative_margin`` outside ``[0, 1)``, or no positive gains dominate the model error
        (the comparison matrix of ``M_s^-1 Mhat_s`` is not an M-matrix somewhere).
    """
    from scipy.optimize import linprog

    m = float(as_array("margin", relative_margin, ()))
    if not 0.0 <= m < 1.0:
        raise ParameterError(f"margin: expected 0 <= margin < 1, got {m}")
    b = signal_bounds if signal_bounds is not None else signal_envelope(
        scenario, motion_factor, accel_factor)
    err, disturbance, _, words = _sliding_arrays(scenario, b, uncertainty)
    c = comparison_matrix(err)                                   # (n, 3, 3)
    need = disturbance / (1.0 - m)                               # (n, 3)
    rows = c.sum(axis=2)                                         # capability of k = (1, 1, 1)
    if rows.min() > 0:
        k = np.full(3, max(float((need / rows).max()), k_min))
    else:
        res = linprog(np.ones(3), A_ub=-c.reshape(-1, 3), b_ub=-need.reshape(-1),
                      bounds=[(max(k_min, 0.0), None)] * 3, method="highs")
        if res.status != 0:
            raise ParameterError(
                f"uncertainty: with {words} the slave's model error M_s^-1 Mhat_s is too far "
                f"from diagonal (max_i sum_j |E_ij| = {np.abs(err).sum(axis=2).max():.3g}) for "
                "any positive switching gains to dominate it; expected a smaller uncertainty")
        k = np.asarray(res.x, dtype=float)
    if digits is None:
        return k
    for scale in (1.0, 1.01, 1.02, 1.05, 1.1, 1.2, 1.5, 2.0):
        kr = np.array([_round_up(v * scale, digits) for v in k])
        if np.all(c @ kr >= need):
            return kr
    return kr  # pragma: no cover - a factor 2 always restores the slack rounding took


def _round_up(x: float, digits: int) -> float:
    """``x`` rounded up to ``digits`` significant digits."""
    if x <= 0:
        return 0.0
    e = math.floor(math.log10(x)) - digits + 1
    return float(f"{math.ceil(x / 10.0**e - 1e-9) * 10.0**e:.12g}")


@dataclass(frozen=True, eq=False)
class TraceSliding:
    """The sliding condition evaluated exactly along a simulated trace.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Times of the evaluated rows [s].
    d : ndarray, shape (n, 3)
        The model error ``d(t)`` that ``K_g`` must dominate [m/s^2].
    capability : ndarray, shape (n, 3)
        ``A_ii k_i - sum_{j != i} |A_ij| k_j`` with ``A = M_s^-1 Mhat_s`` at each row [m/s^2].
    margin : float
        ``min over rows and axes of capability - |d|`` [m/s^2].
    peaks : dict
        Per-axis peaks of ``|xd_m|, |xd_s|, |a_m|, |u0|, |x_m|, |x_s|`` along the trace,
        ndarray shape (3,) each: compare with :class:`SignalBounds`.
    """

    t: np.ndarray
    d: np.ndarray
    capability: np.ndarray
    margin: float
    peaks: dict

    @property
    def holds(self) -> bool:
        return bool(self.margin > 0)

    @property
    def worst(self) -> tuple[int, int]:
        """``(row, axis)`` of the smallest ``capability - |d|`` (row into :attr:`t`)."""
        per = self.capability - np.abs(self.d)
        row, axis = np.unravel_index(int(np.argmin(per)), per.shape)
        return int(row), int(axis)

    def to_dict(self) -> dict:
        """A summary as JSON-ready Python: the margin, where it is smallest, per-axis peaks."""
        from .items import plain

        row, axis = self.worst
        return plain({"holds": self.holds, "margin": self.margin, "n_rows": len(self.t),
                      "worst_time": self.t[row], "worst_axis": axis,
                      "capability_worst": self.capability[row, axis],
                      "abs_d_worst": abs(self.d[row, axis]),
                      "max_abs_d": np.abs(self.d).max(axis=0), "peaks": self.peaks})


def _delay_rows(trace, scenario) -> int:
    """The channel delay as a number of logged rows (0 for an ideal channel).

    Raises
    ------
    ParameterError
        The delay is not a whole number of logged rows (``simulation.log_every`` does not
        divide ``channel.delay / dt``): the signals the slave received are not in the trace.
    """
    sim = scenario.simulation
    steps = delay_steps(scenario.channel, sim)
    every = int(sim.log_every)
    if steps % every:
        raise ParameterError(
            f"trace: the channel delay is {steps} control periods and the trace keeps every "
            f"{every}-th (simulation.log_every = {every}); expected a log_every that divides "
            f"{steps}, so that the signals the slave received are in the trace")
    return steps // every


def sliding_along_trace(trace, scenario, every: int = 10) -> TraceSliding:
    """``d(t)`` and the sliding margin along a trace, from its scenario's nominal and true arms.

    The slave's ``S`` is built from what it *received*: over a channel delayed by ``T``
    (``channel.delay``) ``x_m, xd_m, a_m`` reach it ``T`` late, so
    ``Sdot = -A K_g sw(S) + d`` with::

        d(t) = E_s u0(t) + M_s^-1 (Chat_s - C_s) xd_s(t) + (a_m - xdd_m)(t - T),
        u0(t) = a_m(t - T) - M_ds^-1 (B_ds ed_s + K_ds e_s + f_e)(t),
        e_s(t) = x_s(t) - x_m(t - T)

    (``T = 0``: the undelayed formula of the module doc). Before the first packet arrives
    (``t < T``) the slave holds the master's initial ``x_m, xd_m, a_m`` (the channel starts
    filled with them), so the last term is ``a_m(0)``: the received velocity is constant.

    Parameters
    ----------
    trace : Trace
    scenario : Scenario
        The scenario that produced ``trace`` (its arms, gains and channel).
    every : int
        Evaluate every ``every``-th row (>= 1); each row costs a few task-space evaluations.

    Returns
    -------
    TraceSliding

    Raises
    ------
    ParameterError
        ``every < 1``, an empty trace, or a delay that is not a whole number of logged rows.
    """

    every = int(every)
    if every < 1:
        raise ParameterError(f"every: expected an integer >= 1, got {every}")
    if trace.n_rows == 0:
        raise ParameterError("trace: expected at least one row, got an empty trace")
    shift = _delay_rows(trace, scenario)
    ss = scenario.controllers.slave
    m_ds = as_matrix3("M_d", ss.M_d, spd=True)
    b_ds = as_matrix3("B_d", ss.B_d, spd=True)
    k_ds = as_matrix3("K_d", ss.K_d, spd=True)
    rows = np.arange(0, trace.n_rows, every)
    sent = np.maximum(rows - shift, 0)          # the row whose master packet the slave holds
    held = rows < shift                         # still the initial packet
    get = {k: trace[k][rows] for k in ("qs", "qds", "xs", "vs", "fe")}
    get.update({k: trace[k][sent] for k in ("qm", "qdm", "xm", "vm", "fh", "fm", "am")})
    e, ed = get["xs"] - get["xm"], get["vs"] - get["vm"]
    u0 = get["am"] - (ed @ b_ds.T + e @ k_ds.T + get["fe"]) @ np.linalg.inv(m_ds).T
    slave, master = build_arm(scenario.slave), build_arm(scenario.master)
    k = _k_g(scenario)
    d = np.empty((len(rows), 3))
    cap = np.empty((len(rows), 3))
    for n in range(len(rows)):
        q, qd, v = get["qs"][n], get["qds"][n], get["vs"][n]
        m_nom, m_true = slave.nominal.task_mass_matrix(q), slave.true.task_mass_matrix(q)
        e_s = np.linalg.solve(m_true, m_nom) - np.eye(3)
        dc = slave.nominal.task_coriolis_matrix(q, qd) - slave.true.task_coriolis_matrix(q, qd)
        if held[n]:
            xdd_m = np.zeros(3)
        else:
            xdd_m = master.true.task_forward_dynamics(get["qm"][n], get["qdm"][n],
                                                      get["fm"][n] + get["fh"][n])
        d[n] = e_s @ u0[n] + np.linalg.solve(m_true, dc @ v) + (get["am"][n] - xdd_m)
        cap[n] = comparison_matrix(e_s) @ k
    own = {k: trace[k][rows] for k in ("xm", "vm", "am")}   # the master's own signals
    peaks = {"v_m": own["vm"], "v_s": get["vs"], "a_m": own["am"], "u0": u0, "x_m": own["xm"],
             "x_s": get["xs"]}
    peaks = {name: np.abs(v).max(axis=0) for name, v in peaks.items()}
    return TraceSliding(trace.t[rows], d, cap, float((cap - np.abs(d)).min()), peaks)
