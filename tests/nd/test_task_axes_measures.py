"""Every measure of "the position error" takes the task's position axes: all three on a 6-D
pose task, the one axis of the 1-DOF arm, ``x, y`` on the paper's arm. Checked on synthetic
traces whose errors are known in closed form."""

import math

import numpy as np
import pytest

from bilateral import compute_metrics, load_scenario
from bilateral.compare import comparison_markdown
from bilateral.compare.chain import task_axes
from bilateral.trace import Trace
from bilateral.trace_layout_nd import column_names_for
from bilateral.tuning.cost import run_measures


def _trace(scenario, d, n_joints, e, n_rows=101):
    """A trace of ``n_rows`` rows at 1 ms with the constant slave-minus-master error ``e``
    (shape (d,)) and zero forces."""
    columns = column_names_for(n_joints, n_joints, d, 1)
    data = np.zeros((n_rows, len(columns)))
    data[:, 0] = np.arange(n_rows) * 1e-3
    for i in range(d):
        data[:, columns.index(f"xs_{i}")] = e[i]
    return Trace(data, columns=columns, scenario=scenario)


@pytest.mark.parametrize("name, overrides, d, n_joints, axes", [
    ("puma560-fig4", {}, 6, 6, ((0, 1, 2), (3, 4, 5))),
    ("mass-damper-pp", {}, 1, 1, ((0,), ())),
])
def test_metrics_and_tuning_measure_over_the_task_position_axes(name, overrides, d, n_joints,
                                                                  axes):
    sc = load_scenario(name, overrides)
    assert task_axes(sc) == axes
    e = np.arange(1.0, d + 1.0) * 1e-3          # 1, 2, 3 mm, then 4, 5, 6 mrad
    tr = _trace(sc, d, n_joints, e)
    pos, rot = (list(a) for a in axes)
    # a constant error: its RMS norm is its norm, to rounding of the mean of equal squares
    expect = math.sqrt(float(np.sum(e[pos] ** 2)))
    m = compute_metrics(tr)
    assert m["rms_position_error_norm"] == pytest.approx(expect, rel=1e-14)
    assert m["max_position_error"] == pytest.approx(expect, rel=1e-14)
    got = run_measures(tr)
    assert got["rms_position_error"] == pytest.approx(expect, rel=1e-14)
    assert got["rms_orientation_error"] == pytest.approx(
        math.sqrt(float(np.sum(e[rot] ** 2))) if rot else 0.0, rel=1e-14)


def test_the_paper_arm_measures_x_and_y_and_phi():
    sc = load_scenario("paper-fig4")
    assert task_axes(sc) == ((0, 1), (2,)) and task_axes(None) == ((0, 1), (2,))


@pytest.mark.parametrize("axes, position, orientation", [
    (((0, 1), (2,)), "RMS ‖e_s‖ xy [m]", "RMS e_φ [rad]"),
    (((0, 1, 2), (3, 4, 5)), "RMS ‖e_s‖ xyz [m]", "RMS ‖e_o‖ [rad]"),
    (((0,), ()), "RMS ‖e_s‖ x [m]", "RMS e_o [rad]"),
])
def test_the_comparison_table_names_the_axes_of_its_norms(axes, position, orientation):
    row = {"controller": "proposed", "uncertainty": 0.0, "status": "ok", "t_fail": None,
           "rms_position_error": 1e-3, "max_position_error": 2e-3,
           "rms_orientation_error": None if not axes[1] else 1e-3, "rms_force_error": 0.0,
           "rms_master_effort": 0.0, "rms_slave_effort": 0.0, "chattering_index": 0.0,
           "rms_eq6_deviation": None}
    head = comparison_markdown([row], axes).splitlines()[0].split(" | ")
    assert head[3] == position and head[5] == orientation
    assert head[6] == f"RMS ‖f_h − f_e‖ {position.split()[2]} [N]"
