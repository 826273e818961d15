"""A comparison's rows as text: ``comparison.csv``, the markdown table and the verdicts."""

from __future__ import annotations

import csv
import io

from .measure import METRICS


def _fmt(v, digits=4) -> str:
    if v is None:
        return "—"
    if isinstance(v, str):
        return v
    return f"{v:.{digits}g}"


def comparison_csv(rows) -> str:
    """``comparison.csv`` text: header ``controller, uncertainty, <metrics>``, full precision."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    names = [m[0] for m in METRICS]
    w.writerow(["controller", "uncertainty", *names])
    for r in rows:
        w.writerow([r["controller"], repr(float(r["uncertainty"]))]
                   + ["" if r[n] is None else (r[n] if isinstance(r[n], str) else repr(r[n]))
                      for n in names])
    return buf.getvalue()


def verdicts(rows, a: str = "proposed", b: str = "model-based") -> list[dict]:
    """Per uncertainty level, whether ``a`` tracks better than ``b`` (smaller RMS ``||e_s||``).

    Returns one dict per level where both ran: ``uncertainty``, ``rms_a``, ``rms_b``,
    ``ratio = rms_a / rms_b``, ``a_better`` (bool, ``None`` if either diverged) and ``text``.
    """
    by = {(r["controller"], r["uncertainty"]): r for r in rows}
    out = []
    for u in sorted({r["uncertainty"] for r in rows}):
        ra, rb = by.get((a, u)), by.get((b, u))
        if ra is None or rb is None:
            continue
        ea, eb = ra["rms_position_error"], rb["rms_position_error"]
        if ra["status"] != "ok" or rb["status"] != "ok" or ea is None or eb is None or eb == 0:
            bad = [r["controller"] for r in (ra, rb) if r["status"] != "ok"]
            out.append({"uncertainty": u, "rms_a": ea, "rms_b": eb, "ratio": None,
                        "a_better": None,
                        "text": f"u = {u:g}: no verdict ({', '.join(bad) or 'a run'} diverged)"})
            continue
        ratio = ea / eb
        better = ea < eb
        text = (f"u = {u:g}: `{a}` RMS ‖e_s‖ = {ea:.4g} m, `{b}` {eb:.4g} m: `{a}` tracks "
                f"{'better' if better else 'worse' if ea > eb else 'the same'} "
                f"(ratio {ratio:.3f}, {abs(1 - ratio) * 100:.1f} % "
                f"{'smaller' if better else 'larger'}).")
        out.append({"uncertainty": u, "rms_a": ea, "rms_b": eb, "ratio": ratio,
                    "a_better": bool(better), "text": text})
    return out


_POSITION_NAMES = {(0, 1): "xy", (0, 1, 2): "xyz", (0,): "x"}
_ORIENTATION_HEADS = {(2,): "RMS e_φ [rad]", (3, 4, 5): "RMS ‖e_o‖ [rad]", (): "RMS e_o [rad]"}


def comparison_markdown(rows, axes=((0, 1), (2,))) -> str:
    """The markdown table of ``rows`` (one line per controller and level) and the verdicts.

    ``axes`` is the task's ``(positions, orientations)`` (:func:`bilateral.task_axes.task_axes`
    of the compared scenario; the paper's arm by default): the columns say over which axes
    each norm is taken (``xy`` on the paper's arm, ``xyz`` on a 6-D pose or position task,
    ``x`` on the 1-DOF axis)."""
    where = _POSITION_NAMES.get(tuple(axes[0]), "position axes")
    head = ["controller", "u", "status", f"RMS ‖e_s‖ {where} [m]", f"peak ‖e_s‖ {where} [m]",
            _ORIENTATION_HEADS.get(tuple(axes[1]), "RMS ‖e_o‖ [rad]"),
            f"RMS ‖f_h − f_e‖ {where} [N]", "RMS ‖f_m‖", "RMS ‖f_s‖",
            "chattering f_s [N/s]", "RMS ‖e_s − e_6‖ [m]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        status = r["status"] if r["status"] == "ok" else f"diverged at {r['t_fail']:.3g} s"
        lines.append("| " + " | ".join([
            f"`{r['controller']}`", f"{r['uncertainty']:g}", status,
            _fmt(r["rms_position_error"]), _fmt(r["max_position_error"]),
            _fmt(r["rms_orientation_error"]), _fmt(r["rms_force_error"]),
            _fmt(r["rms_master_effort"]), _fmt(r["rms_slave_effort"]),
            _fmt(r["chattering_index"]), _fmt(r["rms_eq6_deviation"])]) + " |")
    lines.append("")
    lines.append("u: mass uncertainty, both true plants' masses = nominal (1 + u). Diverged "
                 "runs: metrics over the part that ran. Effort columns sum N and N m. e_6: the "
                 "error the slave target impedance (eq. 6) prescribes for the logged f_e "
                 "(proposed and model-based share that target; — for the others).")
    v = verdicts(rows)
    if v:
        lines += ["", "Proposed against the model-based stand-in (what it is and why: "
                  "docs/baselines.md, \"Model-based nonlinear impedance\"):", ""]
        lines += [f"- {x['text']}" for x in v]
    best = []
    for u in sorted({r["uncertainty"] for r in rows}):
        ok = [r for r in rows if r["uncertainty"] == u and r["status"] == "ok"
              and r["rms_position_error"] is not None]
        if ok:
            r = min(ok, key=lambda r: r["rms_position_error"])
            best.append(f"- u = {u:g}: smallest RMS ‖e_s‖ `{r['controller']}` "
                        f"({r['rms_position_error']:.4g} m).")
    if best:
        lines += ["", "Best tracking per level:", ""] + best
    return "\n".join(lines) + "\n"
