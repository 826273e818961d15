"""The delay section of ``bilateral reproduce``: where each controller pair breaks with delay and
packet loss on Fig. 4's set-up, and a stiff position-position coupling that breaks with delay
and is saved by the passivity layers (:mod:`bilateral.delay_study`, ``docs/channels.md``).

Every number in the section is computed here from the runs; the section names the
``bilateral delay-study`` command that gives each table on its own.
"""

from __future__ import annotations

from pathlib import Path

from .delay_study import DEFAULT_DELAYS, LAYERS, delay_study, plot_study, study_csv, study_markdown
from .results import atomic_write_text, save_figure

SOURCE = "paper-fig4"
DURATION = 10.0
"""Simulated time of every run [s] (Fig. 4's scenario runs 20 s; 10 s shows the same breaks at
half the cost)."""
LOSSES = (0.0, 0.2)
STIFF = {"controllers.position_position.kp": 1000.0, "controllers.position_position.kd": 10.0}
"""The stiff position-position coupling of the second table [N/m, N s/m]."""
FOLDER = "delay-study"
FIGURE = "delay_study.png"
"""The figure the section writes at the top of the reproduction's folder."""


def _command(extra: str = "") -> str:
    losses = ",".join(f"{p:g}" for p in LOSSES)
    return (f"bilateral delay-study {SOURCE} --layers {','.join(LAYERS)} --losses {losses} "
            f"--set simulation.duration={DURATION:g}{extra}")


def _stiff_command() -> str:
    return _command(" --controllers position-position" + "".join(
        f" --set {k}={v:g}" for k, v in STIFF.items()))


def delay_section(out, figures: bool = True, overrides=None, kinds=None,
                  delays=DEFAULT_DELAYS) -> dict:
    """Run the two delay studies of the report into ``out/delay-study/``.

    The first runs every controller pair (``kinds``, default every registered one) of
    ``paper-fig4`` over the delay grid with each layer of :data:`bilateral.delay_study.LAYERS`
    and the losses :data:`LOSSES`; the second runs position-position with the stiff gains
    :data:`STIFF` alike. ``overrides`` (dotted keys) change the scenario of both first (the
    tests shorten the runs with them); ``delays`` is the grid of one-way delays [s].

    Returns
    -------
    dict
        ``rows`` (one dict per (study, controller, layer, loss): the largest stable and first
        unstable one-way delays [s]), ``figure`` (:data:`FIGURE`, ``None`` without figures) and
        ``markdown`` (the section's text for ``report.md``).
    """
    out = Path(out)
    base = {"simulation.duration": DURATION, **dict(overrides or {})}
    plain = delay_study(SOURCE, kinds, layers=LAYERS, delays=delays, losses=LOSSES,
                        overrides=base)
    stiff = delay_study(SOURCE, ["position-position"], layers=LAYERS, delays=delays,
                        losses=LOSSES, overrides={**base, **STIFF})
    folder = out / FOLDER
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(folder / "fig4.csv", study_csv(plain))
    atomic_write_text(folder / "stiff_position_position.csv", study_csv(stiff))
    if figures:
        fig, _ = plot_study(plain + stiff)
        save_figure(fig, out / FIGURE)
    rows = [{"study": study, "controller": r.controller, "layer": r.layer, "loss": r.loss,
             "max_stable_delay_s": r.max_stable_delay,
             "first_unstable_delay_s": r.first_unstable_delay}
            for study, rs in (("fig4", plain), ("stiff-position-position", stiff)) for r in rs]
    lines = [f"Scenario `{SOURCE}` (Fig. 4's operator, environment, arms and gains), "
             f"{DURATION:g} s per run, every controller pair over the network channel "
             "(`none`) and each passivity layer, with no loss and with 20 % independent loss "
             "of each packet (the layers' own rows are lossless where the layer has no loss "
             "model). A run is stable when it ends normally within its duration (a slowly "
             "growing mode can need longer to show; `bilateral analyze` gives the linearised "
             "loop's spectral radius); the largest stable delay is found "
             "by a scan of the grid and bisection (`docs/channels.md`). The tables' grid points "
             f"are in `{FOLDER}/fig4.csv` and `{FOLDER}/stiff_position_position.csv`.", "",
             f"`{_command()}`:", "", study_markdown(plain),
             "With a stiff position-position coupling "
             f"(K_p = {STIFF['controllers.position_position.kp']:g} N/m, "
             f"K_d = {STIFF['controllers.position_position.kd']:g} N s/m), "
             f"`{_stiff_command()}`:", "", study_markdown(stiff)]
    if figures:
        lines += [f"![errors against delay]({FIGURE})", ""]
    lines += [_findings(plain, stiff)]
    return {"rows": rows, "figure": FIGURE if figures else None,
            "markdown": "\n".join(lines) + "\n"}


def _ms(v: float) -> str:
    return f"{1000 * v:g} ms"


def _findings(plain, stiff) -> str:
    """What the two tables say, in words, from their numbers."""
    grid_end = plain[0].delays[-1] if plain else 0.0
    whole = sorted({r.controller for r in plain
                    if r.layer == "none" and r.first_unstable_delay is None}
                   - {r.controller for r in plain
                      if r.layer == "none" and r.first_unstable_delay is not None})
    broken = [r for r in plain if r.first_unstable_delay is not None]
    text = []
    if whole:
        text.append(f"On Fig. 4's set-up {', '.join(f'`{k}`' for k in whole)} stay stable up "
                    f"to {_ms(grid_end)} one way at every loss of the table: the operator is "
                    "strongly damped and the environment soft, and the Section IV analysis "
                    "says nothing about delay.")
    for r in broken:
        where = ("already at the first point of the grid" if r.max_stable_delay is None
                 else f"beyond {_ms(r.max_stable_delay)}")
        text.append(f"`{r.controller}` ({r.layer}, {100 * r.loss:g} % loss) breaks {where}.")
    bare = [r for r in stiff if r.layer == "none" and r.loss == 0.0]
    if bare and bare[0].first_unstable_delay is not None:
        b = bare[0]
        saved = [r.layer for r in stiff if r.layer != "none"
                 and r.first_unstable_delay is None]
        text.append(f"The stiff position-position loop breaks at "
                    f"{_ms(b.first_unstable_delay)} one way (stable at "
                    + (_ms(b.max_stable_delay) if b.max_stable_delay is not None else "no point")
                    + ")"
                    + (f"; over {', '.join(f'`{s}`' for s in saved)} it is stable over the whole "
                       f"grid (to {_ms(grid_end)})." if saved else
                       "; no layer of the table keeps it stable over the whole grid."))
    return "**" + " ".join(text) + "**" if text else ""
