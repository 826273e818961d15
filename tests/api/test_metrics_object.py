"""compute_metrics returns a Metrics object: arrays for vectors, metrics.json unchanged."""

import json
import pickle
import platform

import numpy as np
import pytest

import bilateral
from bilateral import Metrics, compute_metrics, load_scenario, simulate
from bilateral.cli.main import main

from .reference_metrics import reference_compute_metrics

VECTORS = ("rms_position_error", "max_abs_position_error", "rms_velocity_error",
           "rms_force_error")


@pytest.fixture(scope="module")
def traces():
    short = {"simulation.duration": 0.5}
    return {
        "proposed": simulate(load_scenario("paper-fig4", short)),
        "decimated": simulate(load_scenario("paper-fig4", {**short, "simulation.log_every": 10})),
        "diverged": simulate(load_scenario("paper-fig7", {"interaction.alpha_s": -4.0})),
        "position-position": simulate(bilateral.Scenario(
            name="pp", controllers={"kind": "position-position"}, simulation={"duration": 0.5})),
    }


def test_vectors_are_arrays_so_arithmetic_is_elementwise(traces):
    m = compute_metrics(traces["proposed"])
    assert isinstance(m, Metrics)
    for key in VECTORS:
        v = m[key]
        assert isinstance(v, np.ndarray) and v.dtype == np.float64 and v.shape == (3,), key
    e = traces["proposed"]["xs"] - traces["proposed"]["xm"]
    np.testing.assert_array_equal(m["rms_position_error"] * 1000,
                                  np.sqrt(np.mean(e**2, axis=0)) * 1000)
    assert (m["rms_position_error"] * 1000).shape == (3,)  # not a list repeated 1000 times


def test_attributes_and_mapping_access(traces):
    m = compute_metrics(traces["proposed"])
    assert m.status == m["status"] == "ok"
    np.testing.assert_array_equal(m.rms_force_error, m["rms_force_error"])
    assert list(m) == list(m.to_json_dict())
    assert len(m) == len(m.to_json_dict()) and "steps" in m and m.get("nope") is None
    with pytest.raises(AttributeError, match=r"Metrics has no entry 'rms_error'; expected one "
                       r"of status, cause, t_fail, steps"):
        m.rms_error


def test_read_only(traces):
    m = compute_metrics(traces["proposed"])
    with pytest.raises(ValueError, match="read-only"):
        m["rms_position_error"][0] = 0.0
    with pytest.raises(AttributeError, match=r"Metrics is read-only; use replace\(steps=\.\.\.\)"):
        m.steps = 3
    with pytest.raises(TypeError, match="does not support item assignment"):
        m["steps"] = 3


def test_undefined_values(traces):
    m = compute_metrics(traces["decimated"])
    assert m["chattering_index"] is None  # scalars stay None, as null in JSON
    assert m.to_json_dict()["chattering_index"] is None
    n = Metrics({"v": [1.0, None, 3.0], "s": None})
    np.testing.assert_array_equal(n["v"], [1.0, np.nan, 3.0])
    assert n.to_json_dict() == {"v": [1.0, None, 3.0], "s": None}


@pytest.mark.parametrize("which", ["proposed", "decimated", "diverged", "position-position"])
def test_json_form_is_byte_for_byte_the_former_dict(traces, which):
    # the reference is compute_metrics as it was before it returned Metrics
    tr = traces[which]
    new = json.dumps(compute_metrics(tr).to_json_dict(), indent=2)
    old = json.dumps(reference_compute_metrics(tr), indent=2)
    assert new == old


def test_replace_equality_and_pickle(traces):
    m = compute_metrics(traces["proposed"])
    n = m.replace(files=["a", "b"], provenance={"seed": 0})
    assert "files" not in m and n["files"] == ("a", "b") and n.provenance["seed"] == 0
    assert list(n)[-2:] == ["files", "provenance"]
    with pytest.raises(TypeError, match="does not support item assignment"):
        n.provenance["seed"] = 1  # read-only view
    assert pickle.loads(pickle.dumps(n)) == n
    assert m != n and m == compute_metrics(traces["proposed"]).replace()
    assert "rms_position_error=array([" in repr(m)


def test_write_run_returns_what_metrics_json_holds(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "paper-fig4", "--out", str(out), "--no-figures", "--set",
                 "simulation.duration=0.3"]) == 0
    text = (out / "metrics.json").read_text()
    m = Metrics(json.loads(text))  # a metrics.json read back
    assert json.dumps(m.to_json_dict(), indent=2) + "\n" == text
    assert m.files == ("scenario.toml", "trace.csv")
    assert m.provenance["python"] == platform.python_version()
    assert isinstance(m.rms_velocity_error, np.ndarray)
    from bilateral.run_outputs import write_run

    tr = simulate(load_scenario("paper-fig4", {"simulation.duration": 0.3}))
    again = write_run(tmp_path / "s", tr, figures=False)
    assert isinstance(again, Metrics)
    assert json.dumps(again.to_json_dict(), indent=2) + "\n" == \
        (tmp_path / "s" / "metrics.json").read_text()
