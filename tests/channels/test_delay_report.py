"""The delay section of ``bilateral reproduce`` reports from its runs."""

import csv
import json

import pytest

from bilateral.delay_report import FIGURE, FOLDER, _findings, delay_section
from bilateral.delay_study import StudyRow

GRID = (0.0, 0.01, 0.05)


def _row(controller, layer, loss, stable):
    first = next((i for i, ok in enumerate(stable) if not ok), None)
    low = GRID[-1] if first is None else (None if first == 0 else GRID[first - 1])
    high = None if first is None else GRID[first]
    return StudyRow(controller, layer, loss, low, high, GRID, tuple(stable),
                    (0.003,) * 3, (0.1,) * 3)


def test_the_findings_say_what_the_rows_say():
    plain = [_row("proposed", "none", 0.0, (True,) * 3),
             _row("proposed", "none", 0.2, (True,) * 3),
             _row("four-channel", "none", 0.0, (True,) * 3),
             _row("four-channel", "none", 0.2, (False,) * 3)]
    stiff = [_row("position-position", "none", 0.0, (True, True, False)),
             _row("position-position", "wave", 0.0, (True,) * 3)]
    text = _findings(plain, stiff)
    # four-channel is unstable under loss, so only proposed is stable at every loss
    assert "`proposed` stay stable up to 50 ms one way" in text
    assert "`four-channel`" not in text.split("stay stable")[0]
    assert "`four-channel` (none, 20 % loss) breaks already at the first point" in text
    assert "breaks at 50 ms one way (stable at 10 ms); over `wave` it is stable" in text
    stiff[1] = _row("position-position", "wave", 0.0, (True, False, False))
    assert "no layer of the table keeps it stable" in _findings(plain, stiff)


@pytest.mark.slow  # about 40 runs of 1 s, and a compiled loop per channel and pair
def test_the_section_writes_its_tables_from_the_runs(tmp_path):
    section = delay_section(tmp_path, figures=True, overrides={"simulation.duration": 1.0},
                            kinds=("proposed",))
    assert (tmp_path / FIGURE).is_file()
    with open(tmp_path / FOLDER / "fig4.csv") as f:
        points = list(csv.DictReader(f))
    assert {p["controller"] for p in points} == {"proposed"}
    with open(tmp_path / FOLDER / "stiff_position_position.csv") as f:
        stiff = list(csv.DictReader(f))
    assert {p["controller"] for p in stiff} == {"position-position"}
    for r in section["rows"]:
        cell = ("| " + r["controller"] + " | " + r["layer"] + f" | {100 * r['loss']:g} % | ")
        assert cell in section["markdown"]
    # the rows are what a reader of the CSV finds: a pair stable at every point has no
    # first unstable delay
    for r in (r for r in section["rows"] if r["study"] == "fig4"):
        mine = [p for p in points if p["layer"] == r["layer"] and float(p["loss"]) == r["loss"]]
        assert (r["first_unstable_delay_s"] is None) == all(p["stable"] == "1" for p in mine)
    json.dumps(section["rows"])   # the summary takes them as they are
