"""The storage functions of Section IV along a simulated trace.

The paper's storage function (reading of ``docs/paper-notes.md``)::

    V = r_m^T M_dm r_m + r_e^T M_ds r_e + e_s^T (K_ds + lambda D_s) e_s
        + x_m^T lambda (2 alpha_m + D_m) x_m + 2 alpha_s x_s^T lambda x_s
        + theta_tilde^T Gamma theta_tilde
      = V_x + V_theta,      V_x = x_bar^T P_V x_bar

with ``theta_tilde = theta_hat - theta`` the master's parameter error (``theta_hat`` from the
trace, ``theta`` the true master's base parameters, ``Gamma`` the scenario's
``controllers.master.gamma``), and the slave's ``V_s = S^T S / 2``.

Section IV claims ``Vdot < 0`` outside the ultimate bound. On the ideal loop (eqs. 5, 6 with the
adaptation cancelling ``eta``) ``Vdot = 2 alpha_0^T r_m - x_bar^T Q x_bar``
(:attr:`StorageTrace.Vdot_model`); along a simulated trace ``Vdot`` is measured by central
differences and :func:`decrease_check` counts how often it is negative where
``||x_bar||`` exceeds the decrease radius.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..plants import build_arm
from ..validation import as_array
from . import closed_loop as cl
from .conditions import StabilityGains, evaluate


def gamma_matrix(value, n: int = 6) -> np.ndarray:
    """``Gamma`` from a scalar (times identity), a diagonal of ``n`` or an ``n x n`` matrix.

    Raises
    ------
    ParameterError
        Wrong shape, not symmetric or not positive definite.
    """
    arr = np.asarray(value, dtype=object)
    if arr.ndim == 0:
        g = float(as_array("gamma", value, ())) * np.eye(n)
    elif arr.ndim == 1:
        g = np.diag(as_array("gamma", value, (n,)))
    else:
        g = as_array("gamma", value, (n, n))
    if not np.allclose(g, g.T, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(g).max())):
        raise ParameterError(f"gamma: expected a symmetric {n}x{n} matrix, got {g.tolist()}")
    g = cl.sym(g)
    if np.linalg.eigvalsh(g).min() <= 0:
        raise ParameterError(f"gamma: expected a positive definite matrix, got smallest "
                             f"eigenvalue {np.linalg.eigvalsh(g).min():.6g}")
    return g


def _alpha_0(scenario, t: np.ndarray) -> np.ndarray:
    a0 = scenario.interaction.alpha_0
    amp, freq, ph, bias = (np.broadcast_to(np.asarray(v, float), (3,)) for v in
                           (a0.amplitude, a0.frequency, a0.phase, a0.bias))
    return amp * np.sin(np.outer(t, freq) + ph) + bias


@dataclass(frozen=True, eq=False)
class StorageTrace:
    """Storage functions along a trace.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time [s].
    V, V_x, V_theta : ndarray, shape (n,)
        The paper's ``V`` and its state and parameter parts [kg m^2/s^2 for the position axes;
        the paper mixes units]. ``V_theta = 0`` for a controller without adaptation.
    V_s : ndarray, shape (n,)
        ``S^T S / 2`` [m^2/s^2].
    xbar_norm : ndarray, shape (n,)
        ``||(x_m, x_s, xd_m, xd_s)||`` [mixed SI units, as in the paper].
    Vdot : ndarray, shape (n,)
        ``dV/dt`` by central differences (one-sided at the ends) [1/s units of ``V``].
    Vdot_model : ndarray, shape (n,)
        ``2 alpha_0^T r_m - x_bar^T Q x_bar``: what ``dV/dt`` would be on the ideal loop.
    decrease_radius : float
        ``||x_bar||`` beyond which the ideal loop's ``V`` decreases (``Bounds.decrease_radius``).
    """

    t: np.ndarray
    V: np.ndarray
    V_x: np.ndarray
    V_theta: np.ndarray
    V_s: np.ndarray
    xbar_norm: np.ndarray
    Vdot: np.ndarray
    Vdot_model: np.ndarray
    decrease_radius: float


def storage_along(trace, scenario=None) -> StorageTrace:
    """The paper's ``V``, ``V_s`` and their derivatives along a trace.

    Parameters
    ----------
    trace : Trace
    scenario : Scenario, optional
        Defaults to ``trace.scenario``.

    Returns
    -------
    StorageTrace

    Raises
    ------
    ParameterError
        No scenario given and none attached to the trace.
    """

    scenario = scenario if scenario is not None else trace.scenario
    if scenario is None:
        raise ParameterError("scenario: expected the scenario that produced the trace, got None "
                             "(the trace carries none; pass it explicitly)")
    g = StabilityGains.from_scenario(scenario)
    t = np.asarray(trace.t, dtype=float)
    z = np.hstack([trace["xm"], trace["xs"], trace["vm"], trace["vs"]])
    p_v, q_m, c_r = cl.storage_matrix(g), cl.dissipation_matrix(g), cl.r_m_matrix(g)
    v_x = np.einsum("ni,ij,nj->n", z, p_v, z)
    if scenario.controllers.kind == "proposed":
        tt = trace["theta"] - build_arm(scenario.master).true.theta
        v_th = np.einsum("ni,ij,nj->n", tt, gamma_matrix(scenario.controllers.master.gamma), tt)
    else:  # no adaptation: the parameter term is not part of the storage
        v_th = np.zeros(len(t))
    v = v_x + v_th
    v_s = 0.5 * np.sum(trace["S"] ** 2, axis=1)
    vdot = np.gradient(v, t) if len(t) > 1 else np.full(len(t), np.nan)
    model = 2 * np.einsum("ni,ni->n", _alpha_0(scenario, t), z @ c_r.T) \
        - np.einsum("ni,ij,nj->n", z, q_m, z)
    radius = evaluate(g).bounds.decrease_radius
    return StorageTrace(t, v, v_x, v_th, v_s, np.linalg.norm(z, axis=1), vdot, model, radius)


STORAGE_KINDS = ("proposed", "model-based")
"""Controller kinds whose closed loop is Section IV's (the same target impedances)."""


def storage_columns(trace, scenario=None) -> dict[str, np.ndarray]:
    """Columns for ``trace.csv``: ``V`` and ``V_s``, each shape (n,).

    For a controller kind outside :data:`STORAGE_KINDS` the storage function of Section IV
    means nothing: both columns are NaN.

    Parameters
    ----------
    trace : Trace
    scenario : Scenario, optional
        Defaults to ``trace.scenario``.
    """
    scenario = scenario if scenario is not None else trace.scenario
    if scenario is not None and scenario.controllers.kind not in STORAGE_KINDS:
        nan = np.full(trace.n_rows, np.nan)
        return {"V": nan, "V_s": nan.copy()}
    st = storage_along(trace, scenario)
    return {"V": st.V, "V_s": st.V_s}


@dataclass(frozen=True)
class DecreaseCheck:
    """How often ``Vdot < 0`` where ``||x_bar||`` exceeds a radius.

    Attributes
    ----------
    radius : float
        The radius [units of ``x_bar``].
    n_outside : int
        Rows with ``||x_bar|| > radius``.
    n_decreasing : int
        Of those, rows with ``Vdot < 0``.
    worst_vdot : float
        Largest ``Vdot`` among them (NaN when there are none).
    max_xbar : float
        Largest ``||x_bar||`` on the trace.
    """

    radius: float
    n_outside: int
    n_decreasing: int
    worst_vdot: float
    max_xbar: float

    @property
    def fraction(self) -> float:
        """``n_decreasing / n_outside`` (NaN when no row is outside)."""
        return self.n_decreasing / self.n_outside if self.n_outside else float("nan")


def decrease_check(st: StorageTrace, radius: float | None = None,
                   t_min: float = 0.0) -> DecreaseCheck:
    """Check "``Vdot < 0`` outside the bound" on the rows with ``t >= t_min``.

    Parameters
    ----------
    st : StorageTrace
    radius : float, optional
        Default ``st.decrease_radius``.
    t_min : float
        Ignore earlier rows [s].
    """
    radius = st.decrease_radius if radius is None else float(radius)
    keep = st.t >= t_min
    out = keep & (st.xbar_norm > radius)
    vd = st.Vdot[out]
    return DecreaseCheck(radius, int(out.sum()), int((vd < 0).sum()),
                         float(vd.max()) if len(vd) else float("nan"),
                         float(st.xbar_norm.max()) if len(st.t) else float("nan"))


def transient_time(gains: StabilityGains, duration: float) -> float:
    """``min(3 / sigma, duration / 2)`` [s], ``sigma`` the ideal loop's slowest decay rate.

    After three time constants of the slowest mode its transient is below 5 % of its start;
    half the run is the latest start that leaves a useful window to measure.
    """
    sigma = cl.slowest_rate(gains)
    return min(3.0 / sigma, duration / 2.0) if sigma > 0 else duration / 2.0


@dataclass(frozen=True, eq=False)
class BoundCheck:
    """The bounds of Section IV against a simulated trace.

    Attributes
    ----------
    t_after : float
        Start of the window after the transient [s].
    max_xbar : float
        ``max ||x_bar||`` over ``t >= t_after``.
    max_xbar_all : float
        ``max ||x_bar||`` over the whole trace.
    ideal_peak : float
        Steady-state peak of ``||x_bar||`` on the ideal loop (no model error, ``S = 0``).
    bounds : dict
        ``"paper", "decrease_radius", "radius", "ultimate"`` -> the bound (float).
    ratios : dict
        The same keys -> ``max_xbar / bound``: < 1 within the bound, > 1 violated by that factor.
    decrease : DecreaseCheck
        "``Vdot < 0`` outside the decrease radius" over the whole trace.
    """

    t_after: float
    max_xbar: float
    max_xbar_all: float
    ideal_peak: float
    bounds: dict
    ratios: dict
    decrease: DecreaseCheck


def measure_bound(trace, analysis, scenario=None, t_after: float | None = None) -> BoundCheck:
    """Compare a trace's ``||x_bar||`` with the bounds of ``analysis``.

    Parameters
    ----------
    trace : Trace
    analysis : Analysis
        Of the same scenario (:func:`~bilateral.stability.conditions.analyse_scenario`).
    scenario : Scenario, optional
        Defaults to ``trace.scenario``.
    t_after : float, optional
        Default :func:`transient_time`.
    """
    scenario = scenario if scenario is not None else trace.scenario
    st = storage_along(trace, scenario)
    if t_after is None:
        t_after = transient_time(analysis.gains, scenario.simulation.duration)
    after = st.xbar_norm[st.t >= t_after]
    peak = float(after.max()) if len(after) else float("nan")
    a0 = scenario.interaction.alpha_0
    ideal = cl.steady_state_peaks(analysis.gains, a0.amplitude, a0.frequency, a0.phase,
                                  a0.bias)["x_bar_norm"]
    b = analysis.bounds
    bounds = {"paper": b.paper, "decrease_radius": b.decrease_radius, "radius": b.radius,
              "ultimate": b.ultimate}
    ratios = {k: peak / v if v > 0 else float("inf") for k, v in bounds.items()}
    return BoundCheck(float(t_after), peak, float(st.xbar_norm.max()), float(ideal), bounds,
                      ratios, decrease_check(st))
