"""What the Section IV analysis of a scenario does not cover, in plain words.

``bilateral check`` prints these under "Not covered:". They never change the verdict: they say
where the verdict stops meaning anything. Each entry is decided from the scenario (and, when a
simulation ran, from its trace):

``channel_delay``
    ``channel.delay > 0``: the paper's analysis assumes an ideal channel.
``adaptation``
    What the master's adaptation law leaves out of the storage argument.
``estimate``
    The a priori sliding row takes the master's estimate at its initial value; the adaptation
    moves it (measured along the trace when there is one).
``switching``
    Sign switching at a finite rate (or a boundary layer) keeps ``S`` near, not at, 0.
``mass_errors``
    The sliding row covers the scenario's true plants, or the ``--uncertainty`` box, not both;
    the box varies link masses only.
``sliding_assumptions``
    The sliding row's signal bounds and workspace sample are assumptions.
``reach``
    An ultimate bound larger than the arm's reach does not keep the arm off its singularity.

Controller kinds other than ``"proposed"`` are not analysed at all:
:func:`~bilateral.stability.conditions.check_scenario` refuses them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..plants import build_arm
from .items import plain
from .table import fmt_number as num
from .table import fmt_vector as vec


@dataclass(frozen=True)
class Gap:
    """One thing the analysis does not cover.

    Attributes
    ----------
    key : str
        Short name (module doc).
    text : str
        One sentence, for this scenario.
    """

    key: str
    text: str

    def to_dict(self) -> dict:
        return plain({"key": self.key, "text": self.text})


def _masses(spec):
    return np.array(build_arm(spec).true.masses), np.array(spec.masses, dtype=float)


def _outside_box(scenario, eps: float) -> list[str]:
    """Arms whose true plant lies outside the box ``nominal x (1 +/- eps)``, in words."""
    out = []
    for side in ("master", "slave"):
        spec = getattr(scenario, side)
        true, nominal = _masses(spec)
        if np.any(np.abs(true / nominal - 1.0) > eps * (1 + 1e-12)):
            out.append(f"the true {side} masses {vec(true)} kg")
        if (spec.true_link_model or spec.link_model) != spec.link_model:
            out.append(f"the true {side}'s link model {spec.true_link_model!r} (nominal "
                       f"{spec.link_model!r})")
    return out


def _mass_gap(scenario, uncertainty) -> Gap:
    if uncertainty is None:
        sm, _ = _masses(scenario.slave)
        mm, _ = _masses(scenario.master)
        return Gap("mass_errors", f"The sliding row is for the true plants only (masses "
                   f"{vec(mm)} kg master, {vec(sm)} kg slave); other per-link mass errors are "
                   "not covered (--uncertainty EPS checks a box of them).")
    eps = float(uncertainty)
    outside = _outside_box(scenario, eps)
    text = (f"The sliding row is for the box of masses nominal x (1 +/- {eps:g}), link by "
            "link, not for the true plants; lengths and link model are not varied. ")
    if outside:
        text += ("Outside the box: " + "; ".join(outside)
                 + ": the row does not cover this plant (a simulation does).")
    else:
        text += "The scenario's true plants lie inside it."
    return Gap("mass_errors", text)


def _adaptation_gap(mode: str) -> Gap:
    words = {
        "paper": "adaptation = 'paper': the printed law cancels the master's model error eta "
                 "only when M_dm = M_m, and theta_tilde is not bounded (docs/paper-notes.md, "
                 "section 4).",
        "off": "adaptation = 'off': the master's model error eta stays in the loop; Section "
               "IV's ideal loop has the master exactly on its target impedance.",
        "reference": "adaptation = 'reference': the master tracks a reference model; Section "
                     "IV's ideal loop is that reference, and the tracking error x_m - x_r is "
                     "not part of x_bar.",
    }
    return Gap("adaptation", words[mode])


def _switching_gap(scenario) -> Gap:
    ss, dt = scenario.controllers.slave, scenario.simulation.dt
    k = float(np.max(np.asarray(ss.k_g, dtype=float)))
    if ss.switching == "sign":
        return Gap("switching", f"switching = 'sign' every dt = {dt:g} s: the analysis assumes "
                   f"S = 0; sampled switching leaves |S| in a band of about k_g dt = "
                   f"{num(k * dt)} m/s, and the slave's command chatters.")
    return Gap("switching", f"switching = 'saturation' (phi = {ss.phi:g} m/s): inside the "
               "boundary layer the switching is linear, so S settles near |S| <= phi |d| / k_g, "
               "not at the S = 0 the analysis assumes.")


def not_covered(scenario, analysis, uncertainty=None, simulation=None) -> tuple:
    """What the analysis of ``scenario`` does not cover, as :class:`Gap` entries.

    Parameters
    ----------
    scenario : Scenario
    analysis : Analysis
        :func:`~bilateral.stability.conditions.check_scenario` of ``scenario``.
    uncertainty : float, optional
        The ``uncertainty`` the sliding row was evaluated with (None: the true plants).
    simulation : SimulatedChecks, optional
        A simulation of ``scenario``: the estimate's drift is then measured.

    Returns
    -------
    tuple of Gap
    """
    gaps = []
    if scenario.channel.kind not in ("ideal", "delay"):
        gaps.append(Gap("channel_model", f"channel.kind = {scenario.channel.kind!r}: Section IV "
                        "assumes an ideal channel, and the checks along the trace take the "
                        "slave's received signals as its constant delay would deliver them: "
                        "this channel's behaviour is in none of them."))
    delay = getattr(scenario.channel, "delay", 0.0)
    if delay > 0:
        where = ("the simulated checks do" if simulation is not None
                 else "only --simulate does")
        gaps.append(Gap("channel_delay", f"channel.delay = {delay:g} s each way: Section IV "
                        f"assumes no delay, and no condition or bound includes it ({where})."))
    mode = scenario.controllers.master.adaptation
    gaps.append(_adaptation_gap(mode))
    if analysis.sliding is not None and mode != "off":
        if simulation is not None:
            moved = (f"on this run it moved by up to {100 * simulation.estimate_drift:.3g} % "
                     f"(theta_{simulation.estimate_index}).")
        else:
            moved = "the adaptation moves it (--simulate measures how far)."
        gaps.append(Gap("estimate", "The sliding row assumes the master's estimate stays at "
                        f"its initial value; {moved}"))
    gaps.append(_switching_gap(scenario))
    if analysis.sliding is not None:
        gaps.append(_mass_gap(scenario, uncertainty))
        sb = analysis.sliding.signal_bounds
        checked = ("signals_trace compares them with the run" if simulation is not None
                   else "--simulate compares them with a run")
        gaps.append(Gap("sliding_assumptions", "The sliding row's signal bounds (" + sb.source
                        + f") and its {analysis.sliding.n_samples} workspace samples are "
                        f"assumptions ({checked})."))
    reach = float(np.sum(scenario.slave.lengths))
    ult = analysis.bounds.ultimate
    if math.isfinite(ult) and ult > reach:
        gaps.append(Gap("reach", f"The ultimate bound {num(ult)} exceeds the arm's reach "
                        f"({num(reach)} m): it does not keep the arm off its singularity, where "
                        "the task-space model breaks down."))
    return tuple(gaps)
