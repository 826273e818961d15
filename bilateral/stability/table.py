"""Text and Markdown renderings of an :class:`~bilateral.stability.conditions.Analysis`."""

from __future__ import annotations

import math

import numpy as np

from .conditions import GROUPS, Analysis, Condition


def fmt_number(x: float) -> str:
    """``x`` with 4 significant digits (``inf``, ``nan`` spelled out)."""
    if isinstance(x, (float, int)) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if isinstance(x, (float, int)) and math.isnan(x):
        return "nan"
    return f"{x:.4g}"


def fmt_vector(a) -> str:
    """``[a_0, a_1, ...]`` with :func:`fmt_number`."""
    return "[" + ", ".join(fmt_number(float(v)) for v in np.asarray(a).ravel()) + "]"


def verdict(c: Condition) -> str:
    """``holds`` / ``FAILS``, or ``n/a (...)`` for a condition that does not apply."""
    word = "holds" if c.holds else "FAILS"
    return word if c.applies else f"n/a ({'holds' if c.holds else 'fails'})"


def _rows(a: Analysis):
    for c in a.conditions:
        rel = "= 0" if c.key == "commute" else f"{c.relation} {fmt_number(c.rhs)}"
        yield c, (c.key, c.text, fmt_number(c.lhs), rel, fmt_number(c.margin), verdict(c))


def _case_words(a: Analysis) -> str:
    g = a.gains
    if a.case == "passive":
        return ("passive operator (alpha_0 = 0): Section IV.A applies; Section IV.B's rows are "
                "shown as n/a and do not count")
    return (f"non-passive operator (sup ||alpha_0(t)|| = {fmt_number(g.alpha_0)} N): "
            "Section IV.B applies; Section IV.A's rows are shown as n/a and do not count")


def bound_lines(a: Analysis) -> list[str]:
    """The ultimate-bound part of the report, one string per line."""
    b = a.bounds
    finite = ("finite: V_pd and Q_pd hold" if math.isfinite(b.ultimate)
              else "infinite: V_pd or Q_pd fails")
    return [
        f"Section IV.B constants: kappa = {fmt_number(a.kappa)}, kappa_m = {fmt_number(a.kappa_m)}, "
        f"K_min = {fmt_number(a.K_min)} [N s/m]",
        f"Bounds on ||x_bar||, x_bar = (x_m, x_s, xd_m, xd_s), delta = {fmt_number(b.delta)}, "
        f"alpha_0 = {fmt_number(b.alpha_0)} N (values, not tests; the ultimate bound is finite "
        "exactly when V_pd and Q_pd hold):",
        f"  paper, as printed:  2 alpha_0 / (K_min delta)                    = "
        f"{fmt_number(b.paper)}   (informational: not implied by the derivation)",
        f"  V decreases beyond: 2 alpha_0 c_r / l_min(Q)                     = "
        f"{fmt_number(b.decrease_radius)}   (c_r = {fmt_number(b.c_r)}, l_min(Q) = {fmt_number(b.q)})",
        f"  Vdot <= -(1 - delta) l_min(Q) ||x_bar||^2 beyond                 = "
        f"{fmt_number(b.radius)}",
        f"  ultimate bound:     radius sqrt(l_max(P_V) / l_min(P_V))         = "
        f"{fmt_number(b.ultimate)}   (l(P_V) in [{fmt_number(b.p_min)}, {fmt_number(b.p_max)}]; "
        f"{finite})",
    ]


def sliding_lines(a: Analysis) -> list[str]:
    """The sliding-condition details, one string per line (empty when not evaluated)."""
    s = a.sliding
    if s is None:
        return []
    sb = s.signal_bounds
    return [
        f"Sliding condition: k_g = {fmt_vector(s.k_g)} m/s^2, max_i sum_j |E_ij| = {fmt_number(s.e_norm)}, "
        f"true parameters: {s.parameters}, {s.n_samples} workspace samples",
        f"  capability A_ii k_i - sum_(j!=i) |A_ij| k_j = {fmt_vector(s.capability)}, bound on |d_i| = "
        f"{fmt_vector(s.disturbance)}, margin = {fmt_vector(s.margin_axes)} m/s^2",
        f"  assumed signals ({sb.source}): |xd_m| <= {fmt_vector(sb.v_m)}, |xd_s| <= {fmt_vector(sb.v_s)}, "
        f"|a_m| <= {fmt_vector(sb.a_m)}, |u0| <= {fmt_vector(sb.u0)}, |x_m| <= {fmt_vector(sb.x_m)}, "
        f"|x_s| <= {fmt_vector(sb.x_s)}",
    ]


def verdict_line(a: Analysis) -> str:
    """``All N applicable conditions hold.`` or ``FAILS: key (text), ...``."""
    if a.holds:
        return f"All {len(a.applicable)} applicable conditions hold."
    return "FAILS: " + "; ".join(f"{c.key} ({c.text})" for c in a.failing)


def format_text(a: Analysis, title: str = "", verdict: bool = True) -> str:
    """A fixed-width table of every condition, then the bounds and (``verdict``) the verdict."""
    header = ("key", "condition", "value", "required", "margin", "verdict")
    rows = list(_rows(a))
    widths = [max(len(header[i]), *(len(r[i]) for _, r in rows)) for i in range(6)]
    widths[1] = min(widths[1], 66)
    out = []
    if title:
        out.append(title)
    out.append(f"Case: {_case_words(a)}.")
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths))
    out += ["", line, "-" * len(line)]
    group = None
    for c, r in rows:
        if c.group != group:
            group = c.group
            out.append(f"[{GROUPS[group]}]")
        out.append("  ".join(v.ljust(w) if i in (0, 1, 5) else v.rjust(w)
                             for i, (v, w) in enumerate(zip(r, widths))).rstrip())
    notes = [f"  {c.key}: {c.note}" for c in a.conditions if c.note]
    if notes:
        out += ["", "Notes:"] + notes
    out += [""] + bound_lines(a)
    sl = sliding_lines(a)
    if sl:
        out += [""] + sl
    if verdict:
        out += ["", verdict_line(a)]
    return "\n".join(out) + "\n"


def to_markdown(a: Analysis) -> str:
    """The same content as :func:`format_text` as a Markdown table and list."""
    lines = [f"Case: {_case_words(a)}.", "",
             "| key | condition | value | required | margin | verdict |",
             "|---|---|---|---|---|---|"]
    for c, r in _rows(a):
        lines.append("| " + " | ".join(v.replace("|", "\\|") for v in r) + " |")
    lines.append("")
    for x in bound_lines(a) + sliding_lines(a):
        lines.append(f"  - {x.strip()}" if x.startswith("  ") else f"- {x}")
    lines += ["", verdict_line(a)]
    return "\n".join(lines)
