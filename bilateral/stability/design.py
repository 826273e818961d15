"""Gain design: impedance gains that satisfy every Section IV condition with margin.

For given ``alpha_m``, ``alpha_s``, a scalar ``lambda``, ``delta``, an operator force
``alpha_0 = A sin(w t)`` on every axis and a relative mass uncertainty, :func:`design_gains`

1. searches a grid of scalar gains ``(B_dm, K_dm, B_ds, K_ds)`` (``M_dm``, ``M_ds`` given),
   built so that the Section IV.A / IV.B inequalities can hold with the requested margin;
2. keeps the candidates on which every applicable condition holds, each printed condition with
   relative margin >= ``margin`` and the derived ones (``P_V``, ``Q`` positive definite)
   strictly;
3. scores each by the trade-off ``(1 - weight) b + weight t``, where ``b`` and ``t`` are
   ``ln(ultimate bound)`` and ``ln(tracking)`` rescaled to [0, 1] over the Pareto front of the
   feasible candidates: ``ultimate bound`` the derived bound on ``||x_bar||``
   (:class:`~.conditions.Bounds`), ``tracking`` the steady-state peak of ``||e_s||`` [m] of
   the ideal closed loop under ``alpha_0`` (:func:`~.closed_loop.steady_state_peaks`).
   ``weight = 0`` asks for the smallest bound, ``weight = 1`` for the smallest tracking error,
   ``0.5`` for the middle of the trade-off whatever the two ranges are. With a passive operator
   (``alpha_0 = 0``) the bound is 0 for every candidate and the tracking error is that under a
   unit ``sin(w t)``, so only the tracking error is scored;
4. sets ``k_g`` to the smallest gain whose sliding margin is ``margin`` of its capability over
   every vertex of the mass box ``nominal x (1 +/- uncertainty)``
   (:func:`~.sliding.required_gain`), at least :data:`K_G_MIN`: a common ``k_g`` when one
   suffices, else one per task axis;
5. writes the base scenario with these gains, the interaction parameters and true plants
   ``uncertainty`` heavier than the nominal model (the paper's set-up). The base's own
   ``lambda``, ``alpha_0``, mass errors, true masses and controller kind are replaced; for a
   base given, each one that differs from what is written is named in one
   :class:`~bilateral.errors.BilateralWarning` (:data:`REPLACED`).

The trade-off is real: a stiffer slave (``K_ds``) shrinks the tracking error but makes the
storage function more eccentric (``l_max(P_V)`` grows with ``K_ds``), which widens the level set
the ultimate bound is read from.
"""

from __future__ import annotations

import itertools
import json
import math
import warnings
from dataclasses import dataclass, replace

import numpy as np

from ..errors import BilateralWarning, ParameterError
from ..scenario import Scenario, load_scenario, validate_scenario
from ..validation import as_array
from . import closed_loop as cl
from .conditions import Analysis, StabilityGains, check_scenario, evaluate

K_G_MIN = 0.5
"""Smallest switching gain written [m/s^2]: an initial ``|S| = 0.1 m/s`` is then reached in
about 0.2 s even without model error."""

DAMPING_GRID = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0)
"""Candidate ``B_d - lambda M_d`` [N s/m] of either side."""

K_DM_FRACTIONS = (0.125, 0.25, 0.5, 1.0)
"""Candidate ``K_dm`` as fractions of the largest the applicable case allows (times
``1 - margin``)."""

K_DS_STEPS = (1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0)
"""Candidate ``K_ds = lambda D_s + c / lambda`` with ``c = (1 + margin) x`` these [N/m]."""


REPLACED = {
    "interaction.lambda": "lambda",
    "interaction.alpha_0.amplitude": "alpha_0",
    "interaction.alpha_0.frequency": "frequency",
    "interaction.alpha_0.phase": "the design's alpha_0 is A sin(w t)",
    "interaction.alpha_0.bias": "the design's alpha_0 is A sin(w t)",
    "master.mass_error": "uncertainty",
    "slave.mass_error": "uncertainty",
    "master.true_masses": "uncertainty",
    "slave.true_masses": "uncertainty",
    "controllers.kind": "the design is for the proposed pair",
}
"""Values of the base scenario that :func:`design_gains` replaces without being its result
(the gains) or one of its required settings (``alpha_m``, ``alpha_s``), each with the setting
that supplies the new value (or why it is fixed)."""


def _dotted(data: dict, key: str):
    for part in key.split("."):
        data = data.get(part) if isinstance(data, dict) else None
    return data


def _same(a, b) -> bool:
    if a is None or b is None or isinstance(a, str) or isinstance(b, str):
        return a == b
    x, y = np.asarray(a, float), np.asarray(b, float)
    try:
        x, y = np.broadcast_arrays(x, y)
    except ValueError:
        return False
    return bool(np.array_equal(x, y))


def _shown(v) -> str:
    if v is None:
        return "unset"
    if isinstance(v, str):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return json.dumps([_shown(x) if isinstance(x, list) else float(f"{x:.6g}") for x in v])
    return f"{v:g}"


def replaced_values(base, scenario) -> list[tuple[str, object, object, str]]:
    """The values of :data:`REPLACED` on which ``scenario`` differs from ``base``:
    ``(dotted key, base value, new value, what supplies it)``."""
    old, new = base.resolved(), scenario.resolved()
    out = []
    for key, source in REPLACED.items():
        a, b = _dotted(old, key), _dotted(new, key)
        if not _same(a, b):
            out.append((key, a, b, source))
    return out


def replaced_message(replaced, base_name: str) -> str:
    """The one-line warning for :func:`replaced_values`."""
    items = ", ".join(f"{k} = {_shown(a)} by {_shown(b)} ({src})" for k, a, b, src in replaced)
    return f"design: replaces values of the base scenario {base_name!r}: {items}"


@dataclass(frozen=True, eq=False)
class Candidate:
    """One gain set of the search.

    Attributes
    ----------
    gains : StabilityGains
    analysis : Analysis
    ultimate : float
        Derived ultimate bound on ``||x_bar||``.
    tracking : float
        Steady-state peak of ``||e_s||`` on the ideal loop [m].
    score : float
        The trade-off score (smaller is better; see the module doc).
    """

    gains: StabilityGains
    analysis: Analysis
    ultimate: float
    tracking: float
    score: float


@dataclass(frozen=True, eq=False)
class Design:
    """The result of :func:`design_gains`.

    Attributes
    ----------
    chosen : Candidate
    k_g : float or list of float
        Switching gain [m/s^2]: one value when a common ``K_g = k_g I`` suffices, else three.
    scenario : Scenario
        The runnable scenario with the designed gains.
    analysis : Analysis
        :func:`~.conditions.check_scenario` of :attr:`scenario` (with the sliding condition
        over the uncertainty box).
    pareto : list of Candidate
        The feasible candidates no other beats on both the bound and the tracking error,
        sorted by bound.
    candidates : list of Candidate
        Every feasible candidate (scored with :attr:`weight`).
    n_candidates, n_feasible : int
    weight, margin, uncertainty : float
        The design's settings.
    """

    chosen: Candidate
    k_g: float
    scenario: object
    analysis: Analysis
    pareto: list
    candidates: list
    n_candidates: int
    n_feasible: int
    weight: float
    margin: float
    uncertainty: float


def _scalar(name, value, lo=None, hi=None, lo_open=False, hi_open=False) -> float:
    v = float(as_array(name, value, ()))
    bad = ((lo is not None and (v <= lo if lo_open else v < lo))
           or (hi is not None and (v >= hi if hi_open else v > hi)))
    if bad:
        left = "" if lo is None else f"{lo} {'<' if lo_open else '<='} "
        right = "" if hi is None else f" {'<' if hi_open else '<='} {hi}"
        raise ParameterError(f"{name}: expected {left}{name}{right}, got {v}")
    return v


def _shortfalls(a: Analysis, margin: float) -> list:
    """Keys of the applicable conditions that fail, or that hold with too little margin (the
    printed ones and positivity: relative margin < ``margin``)."""
    out = []
    for c in a.applicable:
        short = (c.group in ("positivity", "passive", "non-passive")
                 and c.relative_margin < margin - 1e-12)
        if not c.holds or short:
            out.append(c.key)
    return out


def _unit(values, ref) -> np.ndarray:
    """``ln(values)`` shifted so that ``ref``'s minimum maps to 0 and scaled so that its range
    maps to [0, 1] (not scaled when the range is empty)."""
    v = np.log(np.maximum(np.asarray(values, float), 1e-300))
    r = np.log(np.maximum(np.asarray(ref, float), 1e-300))
    span = r.max() - r.min()
    return (v - r.min()) / span if span > 0 else v - r.min()


def _scored(cands: list, weight: float) -> list:
    """Score every candidate; the scale of each term is its range on the Pareto front."""
    front = _pareto(cands)
    b = _unit([c.ultimate for c in cands], [c.ultimate for c in front])
    t = _unit([c.tracking for c in cands], [c.tracking for c in front])
    return [replace(c, score=float((1 - weight) * bi + weight * ti))
            for c, bi, ti in zip(cands, b, t)]


def choose(cands: list, weight: float) -> Candidate:
    """The candidate (an element of ``cands``) of smallest trade-off score for ``weight``."""
    scores = [c.score for c in _scored(cands, weight)]
    return cands[int(np.argmin(scores))]


def _pareto(cands: list) -> list:
    front = []
    for c in sorted(cands, key=lambda c: (c.ultimate, c.tracking)):
        if not front or c.tracking < front[-1].tracking:
            front.append(c)
    return front


def design_gains(alpha_m: float, alpha_s: float, lam: float = 1.0, delta: float = 0.5,
                 uncertainty: float = 0.3, alpha_0: float = 1.0, frequency: float = 1.0,
                 weight: float = 0.5, margin: float = 0.1, M_dm: float = 1.0,
                 M_ds: float = 1.0, base=None, name: str = "designed") -> Design:
    """Find gains that satisfy every Section IV condition with margin.

    Parameters
    ----------
    alpha_m : float
        Operator's passive gain [N s/m], > 0.
    alpha_s : float
        Environment gain [N s/m] (< 0: non-passive).
    lam : float
        Scalar ``lambda`` [1/s], > 0.
    delta : float
        The paper's ``0 < delta < 1``.
    uncertainty : float
        Relative mass uncertainty ``0 <= eps < 1`` the slave's switching gain must cover (both
        signs); the written true plants are ``eps`` heavier.
    alpha_0 : float
        Amplitude ``A`` of the operator's active force ``A sin(w t)`` on every axis [N], >= 0
        (0: passive operator, Section IV.A).
    frequency : float
        ``w`` [rad/s], > 0.
    weight : float
        ``0 <= weight <= 1``: 0 minimises the ultimate bound, 1 the tracking error.
    margin : float
        Relative margin ``0 <= margin < 1`` of every printed condition and of the sliding
        condition.
    M_dm, M_ds : float
        Target inertias [kg], > 0.
    base : str or Path or Scenario, optional
        Scenario that supplies everything else (arms, simulation, adaptation); default
        ``paper-fig4``.
    name : str
        Name of the written scenario.

    Returns
    -------
    Design

    Raises
    ------
    ParameterError
        A setting out of range, or no gain of the grid satisfies every condition (the message
        names the condition that fails most often).

    Warns
    -----
    BilateralWarning
        One, naming every value of a ``base`` given that the design replaces with another
        (:data:`REPLACED`: ``lambda``, ``alpha_0``, mass errors, true masses, controller kind);
        pass the base's values as the settings to keep them. The default base is a source of
        arms and simulation settings only: its values are replaced without a word.
    """
    alpha_m = _scalar("alpha_m", alpha_m, 0.0, lo_open=True)
    alpha_s = _scalar("alpha_s", alpha_s)
    lam = _scalar("lambda", lam, 0.0, lo_open=True)
    delta = _scalar("delta", delta, 0.0, 1.0, lo_open=True, hi_open=True)
    eps = _scalar("uncertainty", uncertainty, 0.0, 1.0, hi_open=True)
    amp = _scalar("alpha_0", alpha_0, 0.0)
    freq = _scalar("frequency", frequency, 0.0, lo_open=True)
    weight = _scalar("weight", weight, 0.0, 1.0)
    margin = _scalar("margin", margin, 0.0, 1.0, hi_open=True)
    M_dm = _scalar("M_dm", M_dm, 0.0, lo_open=True)
    M_ds = _scalar("M_ds", M_ds, 0.0, lo_open=True)
    base_given = base is not None
    base = base if isinstance(base, Scenario) else load_scenario(
        base if base_given else "paper-fig4")

    sup_a0 = amp * math.sqrt(3.0)  # ||(A, A, A)||: the three axes peak together
    passive = amp == 0
    k_cap = alpha_m * lam if passive else 2 * alpha_m * min(1.0, lam)
    cands, failures, n = [], {}, 0
    for d_m, d_s, frac, step in itertools.product(DAMPING_GRID, DAMPING_GRID, K_DM_FRACTIONS,
                                                   K_DS_STEPS):
        n += 1
        g = StabilityGains(lam=lam, alpha_m=alpha_m, alpha_s=alpha_s, alpha_0=sup_a0,
                           M_dm=M_dm, B_dm=d_m + lam * M_dm, K_dm=frac * k_cap * (1 - margin),
                           M_ds=M_ds, B_ds=d_s + lam * M_ds,
                           K_ds=lam * d_s + (1 + margin) * step / lam)
        a = evaluate(g, delta)
        short = _shortfalls(a, margin)
        if short:
            for key in short:
                failures[key] = failures.get(key, 0) + 1
            continue
        track = cl.steady_state_peaks(g, amp if amp > 0 else 1.0, freq, names=("e",))["e_norm"]
        ult = a.bounds.ultimate
        if not (math.isfinite(ult) and math.isfinite(track)):
            continue
        cands.append(Candidate(g, a, ult, track, 0.0))
    if not cands:
        key = max(failures, key=failures.get) if failures else "Q_pd"
        example = evaluate(StabilityGains(lam=lam, alpha_m=alpha_m, alpha_s=alpha_s,
                                          alpha_0=sup_a0, M_dm=M_dm, B_dm=1.0 + lam * M_dm,
                                          K_dm=max(k_cap, 1e-6), M_ds=M_ds,
                                          B_ds=1.0 + lam * M_ds, K_ds=lam + 2.0 / lam), delta)
        raise ParameterError(
            f"design: no gains of the grid satisfy every condition with margin {margin:g} for "
            f"alpha_m = {alpha_m:g}, alpha_s = {alpha_s:g}, lambda = {lam:g}; most often "
            f"failing: {key} ({example[key].text}, in {failures.get(key, 0)} of {n} "
            "candidates)")
    cands = _scored(cands, 1.0 if passive else weight)
    chosen = choose(cands, 1.0 if passive else weight)
    g = chosen.gains
    scalar = {"controllers.master.M_d": M_dm, "controllers.master.B_d": float(g.B_dm[0, 0]),
              "controllers.master.K_d": float(g.K_dm[0, 0]), "controllers.slave.M_d": M_ds,
              "controllers.slave.B_d": float(g.B_ds[0, 0]),
              "controllers.slave.K_d": float(g.K_ds[0, 0])}
    overrides = {**{k: float(f"{v:.6g}") for k, v in scalar.items()},
                 "name": name, "interaction.lambda": lam, "interaction.alpha_m": alpha_m,
                 "interaction.alpha_s": alpha_s, "interaction.alpha_0.amplitude": amp,
                 "interaction.alpha_0.frequency": freq, "interaction.alpha_0.phase": 0.0,
                 "interaction.alpha_0.bias": 0.0, "master.mass_error": eps,
                 "slave.mass_error": eps, "master.true_masses": None, "slave.true_masses": None,
                 "controllers.kind": "proposed", "controllers.slave.k_g": 1.0,
                 "description": f"designed by `bilateral design` (alpha_m = {alpha_m:g}, "
                                f"alpha_s = {alpha_s:g}, lambda = {lam:g}, delta = {delta:g}, "
                                f"uncertainty = {eps:g}, weight = {weight:g})"}
    from .sliding import required_gain

    start = base
    if base.controllers.kind != "proposed":  # its tables are another pair's: start afresh
        data = base.resolved()
        data["controllers"] = {"kind": "proposed"}
        start = validate_scenario(data)
    scenario = start.replace(**overrides)
    replaced = replaced_values(base, scenario) if base_given else []
    if replaced:
        warnings.warn(replaced_message(replaced, base.name), BilateralWarning, stacklevel=2)
    k = required_gain(scenario, margin, uncertainty=eps, k_min=K_G_MIN, digits=2).tolist()
    k_g = k[0] if k[0] == k[1] == k[2] else k
    scenario = scenario.replace(**{"controllers.slave.k_g": k_g})
    analysis = check_scenario(scenario, delta, uncertainty=eps)
    return Design(chosen, k_g, scenario, analysis, _pareto(cands), cands, n, len(cands), weight,
                  margin, eps)


def design_toml(design: Design) -> str:
    """The designed scenario as TOML, with a comment header that records the design."""
    c, a = design.chosen, design.analysis
    b = a.bounds
    head = [
        f"# {design.scenario.description}",
        "# Every condition of `bilateral check` holds with relative margin >= "
        f"{design.margin:g}; derived ultimate bound ||x_bar|| <= {b.ultimate:.4g}, "
        f"ideal-loop tracking peak ||e_s|| = {c.tracking:.4g} m, paper's printed bound "
        f"{b.paper:.4g}.",
        f"# k_g = {design.k_g} m/s^2 covers every vertex of masses x (1 +/- "
        f"{design.uncertainty:g}) with sliding margin {a['sliding'].margin:.4g} m/s^2.",
    ]
    return "\n".join(head) + "\n" + design.scenario.to_toml()


def pareto_lines(design: Design, limit: int = 8) -> list[str]:
    """The bound / tracking trade-off of the feasible candidates, one string per line."""
    front = design.pareto
    if len(front) > limit:
        idx = set(np.linspace(0, len(front) - 1, limit).round().astype(int).tolist())
        idx |= {i for i, c in enumerate(front) if c is design.chosen}
        front = [front[i] for i in sorted(idx)]
    lines = ["  ultimate bound  tracking ||e_s|| [m]  B_dm     K_dm     B_ds     K_ds"]
    for c in front:
        g = c.gains
        mark = "  <- chosen" if c is design.chosen else ""
        lines.append(f"  {c.ultimate:14.4g}  {c.tracking:19.4g}  {g.B_dm[0, 0]:7.4g}  "
                     f"{g.K_dm[0, 0]:7.4g}  {g.B_ds[0, 0]:7.4g}  {g.K_ds[0, 0]:7.4g}{mark}")
    return lines
