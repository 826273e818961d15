"""The delay study: where each architecture breaks with delay, and what saves it.

For each controller pair and each layer (``none``: the network channel; ``wave``: wave
variables; ``tdpa``: the time-domain passivity approach over the network channel), the loop is
run over a grid of one-way delays, and, for ``none`` and ``tdpa``, again with independent loss
of each packet (the scenario's seed draws it: both layers lose the same packets). A run is
*stable* when it ends normally (no divergence, no singularity, no runaway joint speed: the
simulator's checks).
The largest stable delay is found by a scan of the grid up to its first unstable point, then
bisection between that point and the stable one before it (to one tick or ``resolution``):
stability is not always monotone in the delay, so the number is "stable at every grid point
below, and at this delay", not a proof of stability above the grid points.

Along the grid each run also gives the rms tracking error ``x_s - x_m`` [m] and the rms force
error ``f_e - f_h`` [N] (what the operator feels against what the slave exerts).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .batch import simulate_batch
from .compare.scenarios import source_data, with_controller
from .errors import ParameterError

LAYERS = ("none", "wave", "tdpa")
LOSSY = ("none", "tdpa")
"""The layers run under loss (the wave channel has a constant, lossless delay)."""
DEFAULT_DELAYS = (0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5)
"""One-way delays of the grid [s]."""
DEFAULT_LOSSES = (0.0, 0.05, 0.2)


class StudyRow(NamedTuple):
    """One (pair, layer, loss): its largest stable delay and its errors along the grid."""

    controller: str
    layer: str
    loss: float
    max_stable_delay: float | None
    first_unstable_delay: float | None
    delays: tuple
    stable: tuple
    rms_position_error: tuple
    rms_force_error: tuple


def _channel(layer: str, delay: float, loss: float, dt: float) -> dict:
    if layer == "wave":
        # waves need a round trip of at least one tick
        return {"channel.kind": "wave", "channel.delay": max(delay, dt)}
    over = {"channel.kind": "tdpa" if layer == "tdpa" else "network", "channel.delay": delay}
    if loss > 0:
        over.update({"channel.loss": "bernoulli", "channel.loss_probability": loss})
    return over


def _ticks(delay: float, dt: float) -> float:
    return round(delay / dt) * dt


def _errors(trace) -> tuple[float, float]:
    if trace.status != "ok":
        return math.nan, math.nan
    e = np.asarray(trace["xs"]) - np.asarray(trace["xm"])
    f = np.asarray(trace["fe"]) - np.asarray(trace["fh"])
    return float(np.sqrt(np.mean(e ** 2))), float(np.sqrt(np.mean(f ** 2)))


def delay_study(source="paper-fig4", controllers=None, layers=LAYERS, delays=DEFAULT_DELAYS,
                losses=DEFAULT_LOSSES, overrides=None, bisections: int = 5,
                workers=None) -> list[StudyRow]:
    """Run the delay study on ``source``.

    Parameters
    ----------
    source : Scenario, str or Path
        The scenario every pair runs (its operator, environment, arms, duration, seed).
    controllers : sequence of str, optional
        Controller kinds (default: every registered one of :func:`bilateral.compare.controller_kinds`).
    layers : sequence of {"none", "wave", "tdpa"}
    delays : sequence of float
        The grid of one-way delays [s], increasing, >= 0 (rounded to whole ticks).
    losses : sequence of float
        Packet loss probabilities in [0, 1]; loss applies to the ``none`` and ``tdpa`` layers
        (the wave channel here has a constant, lossless delay).
    overrides : dict or list of str, optional
        Dotted keys applied to ``source`` first (``controllers.position_position.kp=1000``).
    bisections : int
        Bisection steps after the scan, >= 0.
    workers : int, optional
        Threads of :func:`bilateral.simulate_batch`.

    Returns
    -------
    list of StudyRow

    Raises
    ------
    ParameterError
        A bad grid, loss or layer.
    """
    from .compare import controller_kinds

    kinds = tuple(controllers) if controllers is not None else controller_kinds()
    delays = tuple(float(d) for d in delays)
    if not delays or any(not math.isfinite(d) or d < 0 for d in delays) or any(
            b <= a for a, b in zip(delays, delays[1:])):
        raise ParameterError(f"delays: expected increasing finite values >= 0 [s], got "
                             f"{list(delays)}")
    for p in losses:
        if not (math.isfinite(p) and 0 <= p <= 1):
            raise ParameterError(f"losses: expected probabilities in [0, 1], got {list(losses)}")
    for layer in layers:
        if layer not in LAYERS:
            raise ParameterError(f"layers: expected some of {', '.join(LAYERS)}, got {layer!r}")
    data = source_data(source, overrides)
    base = with_controller(data, kinds[0])
    dt = base.simulation.dt
    delays = tuple(sorted({_ticks(d, dt) for d in delays}))
    cases = [(k, layer, p) for k in kinds for layer in layers
             for p in (losses if layer in LOSSY else (0.0,))]

    def scenario(case, d):
        k, layer, p = case
        return with_controller(data, k, overrides=_channel(layer, d, p, dt))

    runs = [scenario(c, d) for c in cases for d in delays]
    traces = simulate_batch(runs, workers=workers)
    n = len(delays)
    grid = {c: traces[i * n:(i + 1) * n] for i, c in enumerate(cases)}
    stable = {c: tuple(t.status == "ok" for t in grid[c]) for c in cases}
    # bracket: the last stable point before the first unstable one
    low, high = {}, {}
    for c in cases:
        s = stable[c]
        first = next((i for i, ok in enumerate(s) if not ok), None)
        if first is None:
            low[c], high[c] = delays[-1], None
        elif first == 0:
            low[c], high[c] = None, delays[0]
        else:
            low[c], high[c] = delays[first - 1], delays[first]
    for _ in range(bisections):
        open_ = [c for c in cases if low[c] is not None and high[c] is not None
                 and high[c] - low[c] > 1.5 * dt]
        if not open_:
            break
        mids = {c: _ticks(0.5 * (low[c] + high[c]), dt) for c in open_}
        result = simulate_batch([scenario(c, mids[c]) for c in open_], workers=workers)
        for c, t in zip(open_, result):
            if t.status == "ok":
                low[c] = mids[c]
            else:
                high[c] = mids[c]
    rows = []
    for c in cases:
        errs = [_errors(t) for t in grid[c]]
        rows.append(StudyRow(c[0], c[1], c[2], low[c], high[c], delays, stable[c],
                             tuple(e[0] for e in errs), tuple(e[1] for e in errs)))
    return rows


def _ms(v) -> str:
    return "–" if v is None else f"{1000 * v:g}"


def study_csv(rows: list[StudyRow]) -> str:
    """Every grid point of ``rows`` as CSV text: controller, layer, loss, the one-way delay
    [s], whether the run was stable (1/0), its rms tracking [m] and force [N] errors."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["controller", "layer", "loss", "delay_s", "stable", "rms_position_error_m",
                "rms_force_error_N"])
    for r in rows:
        for d, s, e, f in zip(r.delays, r.stable, r.rms_position_error, r.rms_force_error):
            w.writerow([r.controller, r.layer, r.loss, d, int(s), e, f])
    return buf.getvalue()


def study_markdown(rows: list[StudyRow]) -> str:
    """The headline table: largest stable one-way delay [ms] per pair, layer and loss."""
    lines = ["| controller | layer | loss | largest stable one-way delay [ms] | "
             "first unstable [ms] | rms position error at the grid's delays [mm] |",
             "| --- | --- | ---: | ---: | ---: | --- |"]
    for r in rows:
        best = (f">= {_ms(r.max_stable_delay)} (whole grid)" if r.first_unstable_delay is None
                else ("unstable at the first point" if r.max_stable_delay is None
                      else _ms(r.max_stable_delay)))
        errs = ", ".join("div" if not s else f"{1000 * e:.3g}"
                         for s, e in zip(r.stable, r.rms_position_error))
        lines.append(f"| {r.controller} | {r.layer} | {100 * r.loss:g} % | {best} | "
                     f"{_ms(r.first_unstable_delay)} | {errs} |")
    delays = ", ".join(_ms(d) for d in rows[0].delays) if rows else ""
    return "\n".join(lines) + f"\n\nGrid of one-way delays [ms]: {delays}.\n"


def plot_study(rows: list[StudyRow]):
    """Tracking and force error against delay, one line per (pair, layer, loss); returns
    ``(fig, axes)``."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for r in rows:
        d = 1000 * np.asarray(r.delays)
        label = f"{r.controller}, {r.layer}" + (f", loss {100 * r.loss:g} %" if r.loss else "")
        style = {"wave": "--", "tdpa": "-."}.get(r.layer, "-" if r.loss == 0 else ":")
        axes[0].plot(d, 1000 * np.asarray(r.rms_position_error), style, marker="o",
                     label=label)
        axes[1].plot(d, np.asarray(r.rms_force_error), style, marker="o", label=label)
    axes[0].set(xlabel="one-way delay [ms]", ylabel="rms x_s - x_m [mm]", xscale="symlog",
                yscale="log", title="tracking error (missing: diverged)")
    axes[1].set(xlabel="one-way delay [ms]", ylabel="rms f_e - f_h [N]", xscale="symlog",
                yscale="log", title="force error (missing: diverged)")
    axes[1].legend(fontsize=6, loc="best")
    return fig, axes


class MapRow(NamedTuple):
    """One gain value of a stability map: the largest stable delay of each layer."""

    gain: float
    layer: str
    max_stable_delay: float | None
    first_unstable_delay: float | None


def stability_map(source, controller: str, key: str, values, layers=LAYERS,
                  delays=DEFAULT_DELAYS, overrides=None, bisections: int = 5,
                  workers=None) -> list[MapRow]:
    """The largest stable one-way delay of ``controller`` against the gain ``key`` (a dotted
    scenario key, e.g. ``controllers.position_position.kp``), for each of ``values``, without
    loss (:func:`delay_study` per value)."""
    from .scenario.reading import parse_overrides

    base = dict(parse_overrides(overrides)) if overrides else {}
    out = []
    for v in values:
        rows = delay_study(source, [controller], layers=layers, delays=delays, losses=(0.0,),
                           overrides={**base, key: float(v)}, bisections=bisections,
                           workers=workers)
        out += [MapRow(float(v), r.layer, r.max_stable_delay, r.first_unstable_delay)
                for r in rows]
    return out


def map_markdown(rows: list[MapRow], key: str) -> str:
    """The map as a table: one line per gain value, one column per layer."""
    layers = list(dict.fromkeys(r.layer for r in rows))
    lines = [f"| {key} | " + " | ".join(f"largest stable delay, {la} [ms]" for la in layers)
             + " |", "| ---: |" + " ---: |" * len(layers)]
    for g in dict.fromkeys(r.gain for r in rows):
        cells = []
        for la in layers:
            r = next(r for r in rows if r.gain == g and r.layer == la)
            cells.append(f">= {_ms(r.max_stable_delay)}" if r.first_unstable_delay is None
                         else ("< " + _ms(r.first_unstable_delay) if r.max_stable_delay is None
                               else _ms(r.max_stable_delay)))
        lines.append(f"| {g:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot_map(rows: list[MapRow], key: str, grid_max: float):
    """Largest stable delay against the gain, one line per layer (a layer stable over the
    whole grid is drawn at the grid's end, open marker); returns ``(fig, ax)``."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    for la in dict.fromkeys(r.layer for r in rows):
        mine = [r for r in rows if r.layer == la]
        g = [r.gain for r in mine]
        d = [1000 * (r.max_stable_delay if r.max_stable_delay is not None else 0.0)
             for r in mine]
        line, = ax.plot(g, d, marker="o", label=la)
        whole = [(r.gain, 1000 * grid_max) for r in mine if r.first_unstable_delay is None]
        if whole:
            ax.plot(*zip(*whole), "o", mfc="white", color=line.get_color())
    ax.set(xlabel=key, ylabel="largest stable one-way delay [ms]", xscale="log",
           title="stability map (open: stable over the whole grid)")
    ax.legend()
    return fig, ax
