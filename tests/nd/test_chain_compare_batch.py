"""`bilateral compare` and `bilateral batch` on chain-arm scenarios."""

import csv
import json

import numpy as np
import pytest

from bilateral import load_scenario, simulate, simulate_batch
from bilateral.cli.main import main
from bilateral.compare import comparison_metrics, plan_comparison
from bilateral.compare.chain import task_axes
from bilateral.errors import ScenarioError
from tests.parts.conftest import examples_loaded

SHORT = ["--set", "simulation.duration=0.3"]
FIVE = ("proposed", "model-based", "position-position", "position-force", "four-channel")

# a cold numba cache compiles the loop of each combination of parts and dimensions first
# (minutes on a loaded 2-core machine); warm, each test takes seconds
pytestmark = pytest.mark.timeout(1200)


@pytest.mark.parametrize("overrides, axes", [
    ({}, ((0, 1, 2), (3, 4, 5))),                                       # pose
    ({"master.task": "position", "slave.task": "position", "master.robot": "puma560-arm",
      "slave.robot": "puma560-arm", "master.home": [0.0, 0.8, -3.55],
      "slave.home": [0.0, 0.8, -3.55]}, ((0, 1, 2), ())),
])
def test_the_task_says_which_axes_are_positions(overrides, axes):
    assert task_axes(load_scenario("puma560-fig4", overrides)) == axes
    assert task_axes(load_scenario("paper-fig4")) == ((0, 1), (2,))
    chain = {"master.robot": "planar3r-chain", "slave.robot": "planar3r-chain"}
    assert task_axes(load_scenario("paper-fig4", chain)) == ((0, 1), (2,))


@pytest.mark.filterwarnings("ignore::bilateral.errors.BilateralWarning")  # levels replace 0.3
def test_a_comparison_on_chain_arms_takes_the_pairs_that_run_there():
    with examples_loaded():  # a plug-in pair for the planar arm only
        assert plan_comparison("puma560-fig4", None, "0").kinds == FIVE
        assert "spring-damper" in plan_comparison("paper-fig4", None, "0").kinds
        with pytest.raises(ScenarioError, match=r"^--controllers: 'spring-damper' has no "
                                                r"version for chain arms; expected one of "
                                                r"proposed, model-based"):
            plan_comparison("puma560-fig4", "proposed,spring-damper", "0")


def test_a_pair_without_a_chain_version_ends_compare_with_status_2(tmp_path, capsys):
    from pathlib import Path

    pair = Path(__file__).resolve().parents[2] / "docs" / "examples" / "spring_damper_pair.py"
    code = main(["--plugin", str(pair), "compare", "haptic3-puma560", "--controllers",
                 "spring-damper", "--out", str(tmp_path / "c"), *SHORT])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--controllers: 'spring-damper' has no version for chain arms" \
        in err[0]


# compiles a loop of its own (minutes cold on 2 cores); CI runs it with the slow checks
@pytest.mark.slow
def test_compare_on_the_6d_pair_measures_positions_and_orientations(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", "puma560-fig4", "--controllers", "proposed,model-based",
                 "--uncertainty", "0,0.3", "--out", str(out), *SHORT]) == 0
    rows = list(csv.DictReader((out / "comparison.csv").open()))
    assert [(r["controller"], float(r["uncertainty"])) for r in rows] == [
        ("proposed", 0.0), ("model-based", 0.0), ("proposed", 0.3), ("model-based", 0.3)]
    for r in rows:
        assert r["status"] == "ok"
        assert float(r["rms_position_error"]) > 0 and float(r["rms_orientation_error"]) > 0
        assert float(r["rms_eq6_deviation"]) > 0
    # with exact models the model-based slave realises its target impedance up to O(dt), so
    # e_s is the 6-D eq. (6) response to the logged f_e: measured 8e-7 m against an error of
    # 5e-5 m (the proposed slave's sign switching keeps it only within its band, K_g dt)
    exact = rows[1]
    assert exact["controller"] == "model-based"
    assert float(exact["rms_eq6_deviation"]) < 0.05 * float(exact["rms_position_error"])
    assert (out / "tracking_error_u0.30.png").is_file() and (out / "force_error_u0.00.png").is_file()
    saved = json.loads((out / "comparison.json").read_text())
    assert [r["controller"] for r in saved["rows"]] == [r["controller"] for r in rows]


def test_the_chain_metrics_are_those_of_the_task_axes():
    tr = simulate(load_scenario("puma560-fig4", {"simulation.duration": 0.3}))
    m = comparison_metrics(tr)
    e = tr["xs"] - tr["xm"]
    assert m["rms_position_error"] == pytest.approx(np.sqrt(np.mean(np.sum(e[:, :3]**2, 1))))
    assert m["rms_orientation_error"] == pytest.approx(np.sqrt(np.mean(np.sum(e[:, 3:]**2, 1))))
    assert m["max_position_error"] == pytest.approx(np.linalg.norm(e[:, :3], axis=1).max())


@pytest.mark.slow
def test_compare_runs_every_pair_on_the_haptic_device_and_arm(tmp_path):
    out = tmp_path / "cmp"
    assert main(["compare", "haptic3-puma560", "--uncertainty", "0,0.1", "--out", str(out),
                 *SHORT]) == 0
    rows = list(csv.DictReader((out / "comparison.csv").open()))
    assert [r["controller"] for r in rows] == list(FIVE) * 2
    assert all(r["status"] == "ok" and r["rms_orientation_error"] == "" for r in rows)


# the batch tests run puma560-fig4, whose loop the default suite compiles anyway (the chain
# metrics above): any chain scenario shows the batch's bookkeeping, and each chain loop of its
# own is a minute of compilation on a cold cache
def test_a_batch_of_chain_arm_runs_gives_each_runs_own_trace():
    scenarios = [load_scenario("puma560-fig4", {"simulation.duration": 0.3,
                                                "interaction.alpha_0.amplitude": a})
                 for a in (0.1, 0.2, 0.3)]
    scenarios.insert(1, load_scenario("paper-fig4", {"simulation.duration": 0.3}))
    traces = simulate_batch(scenarios, workers=2)
    for sc, tr in zip(scenarios, traces):
        alone = simulate(sc)
        assert tr.status == alone.status == "ok"
        assert tr.columns == alone.columns
        assert np.array_equal(tr.data, alone.data)  # the same loop: bit for bit
    assert not np.array_equal(traces[0]["xm"], traces[2]["xm"])


def test_bilateral_batch_sweeps_a_chain_arm_scenario(tmp_path):
    out = tmp_path / "b"
    assert main(["batch", "puma560-fig4", "paper-fig4", "--sweep",
                 "simulation.duration=0.2,0.3", "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "batch.csv").open()))
    assert [(r["scenario"], r["simulation.duration"]) for r in rows] == [
        ("puma560-fig4", "0.2"), ("puma560-fig4", "0.3"), ("paper-fig4", "0.2"),
        ("paper-fig4", "0.3")]
    assert all(r["status"] == "ok" for r in rows)
    assert [int(r["steps"]) for r in rows] == [201, 301, 201, 301]


def test_the_chain_loop_releases_the_gil_so_that_a_batch_runs_in_parallel():
    from bilateral.loop.nd import loop_of, pack_nd

    loop = loop_of(pack_nd(load_scenario("haptic3-puma560", {"simulation.duration": 0.1})))
    assert loop.targetoptions.get("nogil") is True
