"""The text ``bilateral check`` prints for a :class:`~bilateral.stability.verdict.CheckReport`.

The conditions table of :func:`~bilateral.stability.table.format_text`, then (with a
simulation) the simulated checks, the "Not covered:" block, and the verdict as the last line.
Every check is shown with its verdict: ``holds`` / ``FAILS`` when it counts, ``n/a (...)`` for
the other case's conditions and ``info (...)`` for an informational simulated check, whose
reason is listed under the table.
"""

from __future__ import annotations

import textwrap

from .table import fmt_number as num
from .table import fmt_vector as vec
from .table import format_text

WIDTH = 100
"""Wrap width of the "Not covered:" block."""


def item_verdict(item) -> str:
    """``holds`` / ``FAILS`` for a counted item; ``not evaluated`` for a counted check that
    could not be (its reason says why); ``info (holds)``, ``info (fails)``,
    ``info (not exercised)`` or ``info (not evaluated)`` for an informational one."""
    if item.counted:
        return "holds" if item.holds else "FAILS"
    if item.holds is None:
        if item.reason.startswith("not evaluated"):
            return "not evaluated"
        return "info (not exercised)" if item.note.startswith("not exercised") else \
            "info (not evaluated)"
    return f"info ({'holds' if item.holds else 'fails'})"


def _cell(x) -> str:
    return "" if x is None else num(x)


def item_table(items) -> list[str]:
    """A fixed-width table of items: key, check, value, required, margin, verdict."""
    rows = [(i.key, i.text, _cell(i.value), f"{i.relation} {_cell(i.bound)}".strip(),
             _cell(i.margin), item_verdict(i)) for i in items]
    header = ("key", "check", "value", "required", "margin", "verdict")
    widths = [max(len(header[k]), *(len(r[k]) for r in rows)) for k in range(6)]
    out = ["  " + "  ".join(h.ljust(w) for h, w in zip(header, widths)).rstrip()]
    for r in rows:
        out.append("  " + "  ".join(v.ljust(w) if k in (0, 1, 5) else v.rjust(w)
                                    for k, (v, w) in enumerate(zip(r, widths))).rstrip())
    return out


def simulation_lines(sim) -> list[str]:
    """The simulation block, one string per line."""
    m = sim.bound
    after = "after the transient (t >= " + (f"{m.t_after:.3g} s)" if m is not None else "n/a)")
    lines = [f"Simulation ({sim.duration:g} s, status {sim.status}), {after}:"]
    if sim.status != "ok":
        lines.append(f"  diverged at t = {sim.t_fail:.6g} s: {sim.cause} (rows after the "
                     "failure are missing: nan)")
    if m is not None:
        lines.append(f"  max ||x_bar|| = {num(m.max_xbar)} (whole run {num(m.max_xbar_all)}; "
                     f"ideal loop's steady-state peak {num(m.ideal_peak)})")
    if sim.sliding is not None:
        lines.append(f"  sliding along the trace: max |d_i(t)| = "
                     f"{vec(abs(sim.sliding.d).max(axis=0))} m/s^2, margin "
                     f"{num(sim.sliding.margin)} m/s^2 "
                     f"({'holds' if sim.sliding.holds else 'FAILS'}; counted as sliding_trace)")
    if sim.signal_ratios is not None:
        lines.append("  measured peak / assumed bound: " + ", ".join(
            f"{k} {num(v)}" for k, v in sim.signal_ratios.items())
            + " (informational: signals_trace)")
    lines += [""] + item_table(sim.items)
    notes = [f"    {i.key}: {i.note}" for i in sim.items if i.note]
    if notes:
        lines += ["  Notes:"] + notes
    info = [f"    {i.key}: {i.reason}" for i in sim.items if not i.counted]
    if info:
        lines += ["  Not counted, because:"] + info
    return lines


def not_covered_lines(gaps) -> list[str]:
    """The "Not covered:" block, one string per line (wrapped at :data:`WIDTH`)."""
    out = ["Not covered:"]
    for g in gaps:
        out += textwrap.wrap(g.text, WIDTH, initial_indent="  - ", subsequent_indent="    ")
    return out


def format_report(report, title: str = "") -> str:
    """Everything ``bilateral check`` prints, ending with the verdict line."""
    out = [format_text(report.analysis, title, verdict=False).rstrip("\n")]
    if report.simulation is not None:
        out += [""] + simulation_lines(report.simulation)
    if report.not_covered:
        out += [""] + not_covered_lines(report.not_covered)
    out += ["", report.verdict_line()]
    return "\n".join(out) + "\n"
