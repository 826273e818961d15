"""The paper's Section IV stability conditions, their margins and the ultimate bound.

Every condition is evaluated from eigenvalues of symmetric matrices. Where the print is
undefined or dimensionally loose, the reading used here is the one under which the paper's
derivation goes through (``docs/paper-notes.md``, "Stability conditions (Section IV)"):

- ``lambda`` is the matrix of ``r = xd + lambda x``; products such as ``lambda K_dm`` are read
  as their symmetric part, and the derivation needs ``lambda`` to commute with
  ``M_dm, B_dm, M_ds, B_ds, K_ds`` (checked as a condition; always true for a scalar ``lambda``).
- ``k`` exists only through ``k lambda = K_ds - lambda B_ds + lambda^2 M_ds``, so
  ``k lambda^2 = (K_ds - lambda B_ds + lambda^2 M_ds) lambda``.
- Section IV.B's three equalities are the boundary of the inequalities its derivation uses
  (``lambda_max(K_dm) <= 2 alpha_m``, ``lambda_max(lambda K_dm) <= 2 alpha_m
  lambda_min(lambda)^2``, ``lambda_min(k lambda^2) >= 1``): at equality the margin is 0 and the
  condition holds.
- ``kappa = min(2 l_min(B_dm - lambda M_dm), 2 l_min(lambda (B_ds - lambda M_ds)),
  2 l_min(B_ds - lambda M_ds))`` and ``kappa_m = 2 max(0, -alpha_s) (1 + l_max(lambda)^2)``:
  only a non-passive environment (``alpha_s < 0``) costs dissipation.
- ``alpha_0`` in the bound is ``sup_t ||alpha_0(t)||`` and the bound is linear in it:
  ``||x_bar|| <= 2 alpha_0 / (K_min delta)``.

Besides the printed conditions, two conditions decide whether the derivation actually proves
ultimate boundedness of the ideal loop (:mod:`bilateral.stability.closed_loop`): the storage
``V_x = x_bar^T P_V x_bar`` is positive definite, and ``Q`` in
``V_x_dot = 2 alpha_0^T r_m - x_bar^T Q x_bar`` is positive definite. They involve no Young's
inequality; the printed one (``2 xd_m^T K_dm e_s <= l_max(K_dm) |xd_m|^2 + |e_s|^2``) does not
hold when ``l_max(K_dm) > 1``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ParameterError, ScenarioError
from ..plants import build_interaction
from ..validation import as_array, as_choice, as_matrix3
from . import closed_loop as cl

REL_TOL = 1e-9
"""Relative tolerance of a verdict: ``margin >= -REL_TOL * scale`` for ``>=``.

``eigvalsh`` of a 3x3 or 12x12 symmetric matrix is backward stable to about ``10 eps ||A||``
(2e-15 relative), and the products that form the matrices add a few ``eps`` more; ``1e-9`` is
far above that round-off and far below any margin that matters, so the paper's gains, which sit
exactly on the boundary of Section IV.B, hold, and a gain moved by ``1e-6`` relative does not.
"""

CASES = ("auto", "passive", "non-passive")

GROUPS = {
    "reading": "Assumptions of the derivation",
    "positivity": "Positivity (Section IV)",
    "passive": "Section IV.A, passive operator",
    "non-passive": "Section IV.B, non-passive operator",
    "derived": "Derived without Young's inequality (decides the ultimate bound)",
    "sliding": "Sliding condition (slave)",
}


def _lmin(a: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(cl.sym(a)).min())


def _lmax(a: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(cl.sym(a)).max())


@dataclass(frozen=True, eq=False)
class StabilityGains:
    """The gains and interaction parameters that Section IV's conditions involve.

    Parameters
    ----------
    lam : float, array-like shape (3,) or (3, 3)
        ``lambda`` of ``r = xd + lambda x`` [1/s]; symmetric positive definite.
    alpha_m : float
        Operator's passive gain [N s/m], >= 0.
    alpha_s : float
        Environment gain [N s/m]; < 0 is a non-passive environment.
    alpha_0 : float
        ``sup_t ||alpha_0(t)||`` [N], >= 0; 0 is the passive operator.
    M_dm, B_dm, K_dm : float, array-like shape (3,) or (3, 3)
        Master target inertia [kg], damping [N s/m], stiffness [N/m]; symmetric positive
        definite.
    M_ds, B_ds, K_ds : float, array-like shape (3,) or (3, 3)
        Slave target inertia [kg], damping [N s/m], stiffness [N/m]; symmetric positive
        definite.

    Raises
    ------
    ParameterError
        A matrix of the wrong shape, not symmetric, not positive definite or not finite, or a
        scalar out of range; the message names it.
    ParameterTypeError
        A value that is not a number.

    Examples
    --------
    >>> g = StabilityGains(lam=1.0, alpha_m=2.0, alpha_s=1.0, alpha_0=3 ** 0.5, M_dm=1.0,
    ...                    B_dm=10.0, K_dm=4.0, M_ds=1.0, B_ds=20.0, K_ds=20.0)
    >>> float(g.D_m[0, 0])
    9.0
    """

    lam: object = 1.0
    alpha_m: float = 2.0
    alpha_s: float = 1.0
    alpha_0: float = 0.0
    M_dm: object = 1.0
    B_dm: object = 10.0
    K_dm: object = 4.0
    M_ds: object = 1.0
    B_ds: object = 20.0
    K_ds: object = 20.0
    D_m: np.ndarray = field(init=False, repr=False, compare=False)
    D_s: np.ndarray = field(init=False, repr=False, compare=False)
    k_lambda: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        for name in ("lam", "M_dm", "B_dm", "K_dm", "M_ds", "B_ds", "K_ds"):
            label = "lambda" if name == "lam" else name
            object.__setattr__(self, name, as_matrix3(label, getattr(self, name), spd=True))
        alpha_m = float(as_array("alpha_m", self.alpha_m, ()))
        if alpha_m < 0:
            raise ParameterError(f"alpha_m: expected a value >= 0, got {alpha_m}")
        alpha_0 = float(as_array("alpha_0", self.alpha_0, ()))
        if alpha_0 < 0:
            raise ParameterError(f"alpha_0: expected a bound sup ||alpha_0(t)|| >= 0, got "
                                 f"{alpha_0}")
        object.__setattr__(self, "alpha_m", alpha_m)
        object.__setattr__(self, "alpha_s", float(as_array("alpha_s", self.alpha_s, ())))
        object.__setattr__(self, "alpha_0", alpha_0)
        lam = self.lam
        object.__setattr__(self, "D_m", self.B_dm - cl.sym(lam @ self.M_dm))
        object.__setattr__(self, "D_s", self.B_ds - cl.sym(lam @ self.M_ds))
        object.__setattr__(self, "k_lambda", self.K_ds - cl.sym(lam @ self.B_ds)
                           + cl.sym(lam @ lam @ self.M_ds))

    @property
    def k_lambda2(self) -> np.ndarray:
        """``k lambda^2 = (K_ds - lambda B_ds + lambda^2 M_ds) lambda`` (symmetric part), (3, 3)."""
        return cl.sym(self.k_lambda @ self.lam)

    @classmethod
    def from_scenario(cls, scenario) -> "StabilityGains":
        """The gains of a :class:`~bilateral.scenario.Scenario` (``controllers.kind = proposed``).

        ``alpha_0`` is ``sup_t ||alpha_0(t)|| <= ||(|amplitude| + |bias|)||`` [N].
        """

        inter = scenario.interaction
        ms, ss = scenario.controllers.master, scenario.controllers.slave
        return cls(lam=inter.lam, alpha_m=inter.alpha_m, alpha_s=inter.alpha_s,
                   alpha_0=build_interaction(scenario).alpha_0_bound, M_dm=ms.M_d, B_dm=ms.B_d,
                   K_dm=ms.K_d, M_ds=ss.M_d, B_ds=ss.B_d, K_ds=ss.K_d)

    def to_dict(self) -> dict:
        """The gains as JSON-ready Python: every matrix as a 3x3 list of lists."""
        from .items import plain

        return plain({"lambda": self.lam, "alpha_m": self.alpha_m, "alpha_s": self.alpha_s,
                      "alpha_0": self.alpha_0, "M_dm": self.M_dm, "B_dm": self.B_dm,
                      "K_dm": self.K_dm, "M_ds": self.M_ds, "B_ds": self.B_ds,
                      "K_ds": self.K_ds})

    def replace(self, **changes) -> "StabilityGains":
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)


@dataclass(frozen=True)
class Condition:
    """One condition, its value and verdict.

    Attributes
    ----------
    key : str
        Short name (``"B1"``, ``"V_pd"``, ...), used by the CLI and the tests.
    group : str
        One of :data:`GROUPS`.
    text : str
        The condition as a formula.
    lhs, rhs : float
        The two sides; the condition is ``lhs <relation> rhs``.
    relation : str
        ``">="``, ``"<="`` or ``">"``.
    margin : float
        How far inside the condition is, in the units of ``lhs`` (negative: violated). For a
        matrix positivity condition it is the smallest eigenvalue of the matrix.
    holds : bool
        The verdict (within :data:`REL_TOL`).
    applies : bool
        Whether the verdict counts for this scenario (Section IV.A applies to a passive
        operator, IV.B to a non-passive one).
    note : str
        How the print was read.
    """

    key: str
    group: str
    text: str
    lhs: float
    relation: str
    rhs: float
    margin: float
    holds: bool
    applies: bool = True
    note: str = ""

    @property
    def scale(self) -> float:
        """``max(1, |lhs|, |rhs|)``: what :attr:`relative_margin` is relative to."""
        return max(1.0, abs(self.lhs), abs(self.rhs))

    @property
    def relative_margin(self) -> float:
        """:attr:`margin` over ``max(|lhs|, |rhs|)`` (dimensionless)."""
        den = max(abs(self.lhs), abs(self.rhs))
        return self.margin / den if den > 0 else (0.0 if self.margin == 0 else math.copysign(
            math.inf, self.margin))


def _verdict(margin: float, relation: str, scale: float) -> bool:
    tol = REL_TOL * scale
    if relation == ">":
        return bool(margin > tol)
    return bool(margin >= -tol)


def make_condition(key, group, text, lhs, relation, rhs, applies=True, note="",
                   margin=None) -> Condition:
    """A :class:`Condition` from its two sides (margin ``lhs - rhs`` for ``>=``/``>``,
    ``rhs - lhs`` for ``<=``, unless given)."""
    lhs, rhs = float(lhs), float(rhs)
    if margin is None:
        margin = rhs - lhs if relation == "<=" else lhs - rhs
    scale = max(1.0, abs(lhs), abs(rhs))
    return Condition(key, group, text, lhs, relation, rhs, float(margin),
                     _verdict(margin, relation, scale), applies, note)


@dataclass(frozen=True)
class Bounds:
    """The ultimate bound and the radius outside which the storage function decreases.

    Attributes
    ----------
    delta : float
        The paper's ``0 < delta < 1``.
    alpha_0 : float
        ``sup_t ||alpha_0(t)||`` [N].
    paper : float
        The printed bound ``2 alpha_0 / (K_min delta)`` on ``||x_bar||`` (``inf`` if
        ``K_min <= 0``). Not proven: see :attr:`ultimate`.
    c_r : float
        ``||C_r||_2 = sqrt(1 + sigma_max(lambda)^2)``: ``||r_m|| <= c_r ||x_bar||`` [1].
    q : float
        ``lambda_min(Q)`` [N s/m]: ``V_x_dot <= 2 alpha_0 c_r ||x_bar|| - q ||x_bar||^2``.
    decrease_radius : float
        ``2 alpha_0 c_r / q``: ``V_x_dot < 0`` wherever ``||x_bar||`` is larger.
    radius : float
        ``decrease_radius / delta``: beyond it ``V_x_dot <= -(1 - delta) q ||x_bar||^2``.
    ultimate : float
        ``radius sqrt(lambda_max(P_V) / lambda_min(P_V))``: every trajectory of the ideal loop
        ends up, and stays, within this ``||x_bar||`` (Khalil, Thm. 4.18); ``inf`` when
        ``P_V`` or ``Q`` is not positive definite.
    p_min, p_max : float
        Extreme eigenvalues of ``P_V`` [kg].
    """

    delta: float
    alpha_0: float
    paper: float
    c_r: float
    q: float
    decrease_radius: float
    radius: float
    ultimate: float
    p_min: float
    p_max: float


@dataclass(frozen=True, eq=False)
class Analysis:
    """Every condition of Section IV for one set of gains, and the bounds they give.

    Attributes
    ----------
    gains : StabilityGains
    case : str
        ``"passive"`` (``alpha_0 = 0``) or ``"non-passive"``.
    conditions : tuple of Condition
    kappa, kappa_m, K_min : float
        Section IV.B's constants [N s/m] under this module's reading.
    bounds : Bounds
    sliding : SlidingReport or None
        The slave's sliding condition, when evaluated (:func:`analyse_scenario`).
    """

    gains: StabilityGains
    case: str
    conditions: tuple
    kappa: float
    kappa_m: float
    K_min: float
    bounds: Bounds
    sliding: object = None

    def __getitem__(self, key: str) -> Condition:
        for c in self.conditions:
            if c.key == key:
                return c
        raise KeyError(f"analysis: unknown condition {key!r}; expected one of "
                       f"{', '.join(c.key for c in self.conditions)}")

    @property
    def applicable(self) -> list:
        """The conditions whose verdict counts."""
        return [c for c in self.conditions if c.applies]

    @property
    def failing(self) -> list:
        """The applicable conditions that fail."""
        return [c for c in self.applicable if not c.holds]

    @property
    def holds(self) -> bool:
        """Every applicable condition holds."""
        return not self.failing

    def to_dict(self) -> dict:
        """Every condition, the constants, the bounds and the sliding condition as JSON-ready
        Python (non-finite numbers as ``None``); the fields are listed in
        ``docs/stability.md``, "``bilateral check --json``"."""
        from .items import condition_items, plain

        b = self.bounds
        ult_reason = ("a value, not a test: finite exactly when V_pd and Q_pd hold, which "
                      "count")
        bounds = {
            "delta": b.delta, "alpha_0": b.alpha_0, "c_r": b.c_r, "q": b.q,
            "p_min": b.p_min, "p_max": b.p_max,
            "paper": {"value": b.paper, "counted": False,
                      "reason": "the printed bound; the derivation does not imply it"},
            "decrease_radius": {"value": b.decrease_radius, "counted": False,
                                "reason": "the radius beyond which V_x decreases, not a bound "
                                          "on the trajectory"},
            "radius": {"value": b.radius, "counted": False,
                       "reason": "decrease_radius / delta, not a bound on the trajectory"},
            "ultimate": {"value": b.ultimate, "counted": False, "reason": ult_reason},
        }
        return plain({
            "case": self.case,
            "gains": self.gains.to_dict(),
            "conditions": [i.to_dict() for i in condition_items(self)],
            "constants": {"kappa": self.kappa, "kappa_m": self.kappa_m, "K_min": self.K_min},
            "bounds": bounds,
            "sliding": None if self.sliding is None else self.sliding.to_dict(),
            "holds": self.holds,
            "failing": [c.key for c in self.failing],
        })

    def to_text(self, title: str = "") -> str:
        """The table that ``bilateral check`` prints (:func:`~.table.format_text`)."""
        from .table import format_text

        return format_text(self, title)

    def to_markdown(self) -> str:
        """The same as a Markdown table (:func:`~.table.to_markdown`)."""
        from .table import to_markdown

        return to_markdown(self)


def _commutator(lam, mats) -> float:
    worst = 0.0
    for m in mats:
        den = np.linalg.norm(lam) * np.linalg.norm(m)
        worst = max(worst, float(np.linalg.norm(lam @ m - m @ lam) / den) if den else 0.0)
    return worst


def check_delta(delta, name: str = "delta") -> float:
    """``delta`` as a float in ``(0, 1)``.

    Parameters
    ----------
    delta : float
        The paper's ``0 < delta < 1`` of the ultimate bound.
    name : str
        How the caller calls it, for the message (the command line passes ``"--delta"``).

    Raises
    ------
    ParameterError
        Not a finite number in ``(0, 1)``; the message starts with ``name``.
    ParameterTypeError
        Not a number.
    """
    d = float(as_array(name, delta, ()))
    if not 0.0 < d < 1.0:
        raise ParameterError(f"{name}: expected 0 < delta < 1, got {d}")
    return d


_check_delta = check_delta


def evaluate(gains: StabilityGains, delta: float = 0.5, case: str = "auto") -> Analysis:
    """Evaluate Section IV's conditions and bounds for one set of gains.

    Parameters
    ----------
    gains : StabilityGains
    delta : float
        The paper's ``0 < delta < 1`` of the ultimate bound.
    case : {"auto", "passive", "non-passive"}
        Which of Section IV.A / IV.B applies; ``"auto"``: passive when ``alpha_0 = 0``.

    Returns
    -------
    Analysis

    Raises
    ------
    ParameterError
        ``delta`` outside ``(0, 1)`` or an unknown ``case``.
    """
    g = gains
    delta = _check_delta(delta)
    case = as_choice("case", case, CASES)
    if case == "auto":
        case = "passive" if g.alpha_0 == 0 else "non-passive"
    passive, nonpassive = case == "passive", case == "non-passive"
    lam = g.lam
    l_min, l_max = _lmin(lam), _lmax(lam)
    lk_dm = cl.sym(lam @ g.K_dm)
    ld_s = cl.sym(lam @ g.D_s)
    cond = []
    comm = _commutator(lam, (g.M_dm, g.B_dm, g.M_ds, g.B_ds, g.K_ds))
    cond.append(make_condition(
        "commute", "reading", "lambda commutes with M_dm, B_dm, M_ds, B_ds, K_ds", comm, "<=",
        0.0, margin=0.0 - comm,
        note="value: max ||lambda G - G lambda|| / (||lambda|| ||G||); the storage derivative "
             "cancels its cross terms only for commuting matrices"))
    cond.append(make_condition("Dm_pd", "positivity", "l_min(B_dm - lambda M_dm) > 0",
                               _lmin(g.D_m), ">", 0.0))
    cond.append(make_condition("Ds_pd", "positivity", "l_min(B_ds - lambda M_ds) > 0",
                               _lmin(g.D_s), ">", 0.0))
    cond.append(make_condition(
        "A1", "passive", "alpha_m + l_min(B_dm - lambda M_dm) >= l_max(K_dm)",
        g.alpha_m + _lmin(g.D_m), ">=", _lmax(g.K_dm), applies=passive))
    cond.append(make_condition(
        "A2", "passive", "alpha_m l_min(lambda)^2 >= l_max(lambda K_dm)",
        g.alpha_m * l_min**2, ">=", _lmax(lk_dm), applies=passive,
        note="the paper's own inequality gives 2 alpha_m l_min^2; as printed, half of that"))
    cond.append(make_condition(
        "A3", "passive", "l_min(lambda (B_ds - lambda M_ds)) + l_min(k lambda^2) >= 1",
        _lmin(ld_s) + _lmin(g.k_lambda2), ">=", 1.0, applies=passive,
        note="k lambda = K_ds - lambda B_ds + lambda^2 M_ds"))
    cond.append(make_condition(
        "B1", "non-passive", "l_max(K_dm) <= 2 alpha_m", _lmax(g.K_dm), "<=", 2 * g.alpha_m,
        applies=nonpassive, note="printed '='"))
    cond.append(make_condition(
        "B2", "non-passive", "l_max(lambda K_dm) <= 2 alpha_m l_min(lambda)^2", _lmax(lk_dm),
        "<=", 2 * g.alpha_m * l_min**2, applies=nonpassive, note="printed '='"))
    cond.append(make_condition(
        "B3", "non-passive", "l_min(k lambda^2) >= 1", _lmin(g.k_lambda2), ">=", 1.0,
        applies=nonpassive, note="printed '='; k lambda = K_ds - lambda B_ds + lambda^2 M_ds"))
    kappa = min(2 * _lmin(g.D_m), 2 * _lmin(ld_s), 2 * _lmin(g.D_s))
    kappa_m = 2 * max(0.0, -g.alpha_s) * (1 + l_max**2)
    k_min = kappa - kappa_m
    cond.append(make_condition(
        "B4", "non-passive", "K_min = kappa - kappa_m > 0", k_min, ">", 0.0, applies=nonpassive,
        note=f"kappa = {kappa:.6g}, kappa_m = 2 max(0, -alpha_s)(1 + l_max(lambda)^2) = "
             f"{kappa_m:.6g}"))
    p_v = cl.storage_matrix(g)
    q_m = cl.dissipation_matrix(g)
    p_eig = np.linalg.eigvalsh(p_v)
    q_min = float(np.linalg.eigvalsh(q_m).min())
    cond.append(make_condition("V_pd", "derived", "l_min(P_V) > 0  (V_x = x_bar^T P_V x_bar)",
                               p_eig.min(), ">", 0.0))
    cond.append(make_condition(
        "Q_pd", "derived", "l_min(Q) > 0  (V_x_dot = 2 alpha_0^T r_m - x_bar^T Q x_bar)", q_min,
        ">", 0.0))
    c_r = math.sqrt(1.0 + float(np.linalg.norm(lam, 2)) ** 2)
    paper = 2 * g.alpha_0 / (k_min * delta) if k_min > 0 else math.inf
    if q_min > 0:
        dec = 2 * g.alpha_0 * c_r / q_min
        rad = dec / delta
    else:
        dec = rad = math.inf
    ult = rad * math.sqrt(p_eig.max() / p_eig.min()) if p_eig.min() > 0 and q_min > 0 \
        else math.inf
    bounds = Bounds(delta, g.alpha_0, paper, c_r, q_min, dec, rad, ult, float(p_eig.min()),
                    float(p_eig.max()))
    return Analysis(g, case, tuple(cond), kappa, kappa_m, k_min, bounds)


def analyse_scenario(scenario, delta: float = 0.5, case: str = "auto", sliding: bool = True,
                     uncertainty: float | None = None, motion_factor: float | None = None,
                     accel_factor: float | None = None, signal_bounds=None) -> Analysis:
    """:func:`evaluate` for a scenario's gains, with its slave's sliding condition.

    Parameters
    ----------
    scenario : Scenario
    delta, case
        As in :func:`evaluate`.
    sliding : bool
        Also evaluate the sliding condition (:func:`bilateral.stability.sliding.sliding_condition`).
    uncertainty, motion_factor, accel_factor, signal_bounds
        Passed to :func:`~bilateral.stability.sliding.sliding_condition` (``None``: its
        defaults).

    Returns
    -------
    Analysis
        With the sliding condition appended to :attr:`Analysis.conditions` and the report in
        :attr:`Analysis.sliding`.
    """
    analysis = evaluate(StabilityGains.from_scenario(scenario), delta, case)
    if not sliding:
        return analysis
    from .sliding import ACCEL_FACTOR, MOTION_FACTOR, sliding_condition

    rep = sliding_condition(
        scenario, signal_bounds=signal_bounds, uncertainty=uncertainty,
        motion_factor=MOTION_FACTOR if motion_factor is None else motion_factor,
        accel_factor=ACCEL_FACTOR if accel_factor is None else accel_factor)
    row = make_condition(
        "sliding", "sliding", "A_ii k_i - sum_(j!=i) |A_ij| k_j > |d_i|, A = M_s^-1 Mhat_s",
        rep.capability_worst, ">", rep.disturbance_worst, margin=rep.margin,
        note=f"d: bound on the model error over {rep.n_samples} workspace samples, "
             f"{rep.parameters}; signals: {rep.signal_bounds.source}")
    return replace(analysis, conditions=analysis.conditions + (row,), sliding=rep)


def check_scenario(scenario, delta: float = 0.5, **kwargs) -> Analysis:
    """:func:`analyse_scenario` for a scenario of the paper's controller pair.

    Raises
    ------
    ScenarioError
        ``controllers.kind`` is not ``"proposed"``: Section IV concerns the paper's pair only.
    """
    kind = scenario.controllers.kind
    if kind != "proposed":
        raise ScenarioError(f"controllers.kind: expected 'proposed' (Section IV's conditions "
                            f"concern the paper's controller pair), got {kind!r}; Section IV "
                            f"says nothing about the stability of {kind!r}: simulate it "
                            f"(bilateral run) instead")
    return analyse_scenario(scenario, delta, **kwargs)
