"""The plug-in examples of docs/extending.md: each runs from the CLI and the Python API with no
edit to the package, and does what its docstring says (checked against its formula, evaluated
independently on the logged signals)."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

import bilateral
from bilateral.cli.main import main
from bilateral.scenario import validate_scenario

from .conftest import EXAMPLES

PLUGINS = [a for path in EXAMPLES for a in ("--plugin", str(path))]
SD = {"name": "sd", "simulation": {"duration": 2.0},
      "controllers": {"kind": "spring-damper", "spring_damper": {"k": 200.0, "b": 30.0}}}


def test_a_pair_in_one_file_runs_from_run_compare_and_batch(tmp_path, examples):
    scenario = tmp_path / "sd.toml"
    scenario.write_text('name = "sd"\n[simulation]\nduration = 2.0\n[controllers]\n'
                        'kind = "spring-damper"\n[controllers.spring_damper]\nk = 200.0\n')
    assert main([*PLUGINS, "run", str(scenario), "--out", str(tmp_path / "run"),
                 "--no-figures"]) == 0
    assert json.loads((tmp_path / "run" / "metrics.json").read_text())["status"] == "ok"
    assert main([*PLUGINS, "compare", "paper-fig4", "--controllers", "proposed,spring-damper",
                 "--uncertainty", "0", "--out", str(tmp_path / "cmp"), "--no-figures",
                 "--set", "simulation.duration=1"]) == 0
    rows = (tmp_path / "cmp" / "comparison.csv").read_text().splitlines()
    assert [r.split(",")[0] for r in rows[1:]] == ["proposed", "spring-damper"]
    assert main([*PLUGINS, "batch", str(scenario), "--sweep",
                 "controllers.spring_damper.k=50,200", "--out", str(tmp_path / "batch")]) == 0
    lines = (tmp_path / "batch" / "batch.csv").read_text().splitlines()
    assert len(lines) == 3


def test_the_spring_damper_pair_applies_its_law(examples):
    trace = bilateral.simulate(validate_scenario(SD))
    # ideal channel: each side receives the other's signals of the same tick; the slave's
    # command is k (x_m - x_s) + b (xd_m - xd_s), the master's k (x_s - x_m) - b xd_m, both
    # to rounding (a few ulps of N-sized forces)
    fs = 200.0 * (trace.xm - trace.xs) + 30.0 * (trace.vm - trace.vs)
    fm = 200.0 * (trace.xs - trace.xm) - 30.0 * trace.vm
    np.testing.assert_allclose(trace.fs, fs, rtol=0, atol=1e-12)
    np.testing.assert_allclose(trace.fm, fm, rtol=0, atol=1e-12)
    assert np.all(trace.S == 0.0) and np.all(trace.am == 0.0)


def test_a_sample_hold_channel_of_period_one_is_the_ideal_channel(examples):
    base = bilateral.load_scenario("paper-fig4", {"simulation.duration": 1.0})
    ideal = bilateral.simulate(base)
    held = bilateral.simulate(base.replace(**{"channel": {"kind": "sample-hold", "period": 1}}))
    assert np.array_equal(held.data, ideal.data)  # exactly the same packets, the same bits
    slow = bilateral.simulate(base.replace(**{"channel": {"kind": "sample-hold",
                                                          "period": 20}}))
    assert slow.status == "ok" and not np.array_equal(slow.data, ideal.data)


def test_the_wall_pushes_only_in_contact(examples):
    sc = bilateral.load_scenario("paper-fig4", {
        "simulation.duration": 5.0, "environment": {"kind": "wall", "position": 0.0,
                                                    "stiffness": 2000.0, "damping": 20.0}})
    trace = bilateral.simulate(sc)
    assert trace.status == "ok"
    x0, fe = trace.xs[:, 0], trace.fe
    contact = x0 > 0.0
    assert contact.any() and (~contact).any()  # free motion and contact both happen
    assert np.all(fe[~contact] == 0.0) and np.all(fe[:, 1:] == 0.0)
    assert np.all(fe[:, 0] >= 0.0)  # it pushes, never pulls
    expected = np.maximum(0.0, 2000.0 * x0 + 20.0 * trace.vs[:, 0])
    np.testing.assert_allclose(fe[contact, 0], expected[contact], rtol=0, atol=1e-12)


def test_the_spring_operator_applies_its_law(examples):
    sc = bilateral.load_scenario("paper-fig4", {"simulation.duration": 3.0,
                                                "operator": {"kind": "spring"}})
    trace = bilateral.simulate(sc)
    target = np.outer(np.sin(trace.t), [0.05, 0.05, 0.0])
    expected = 50.0 * (target - trace.xm) - 5.0 * trace.vm
    # sin from numpy against numba's libm call: equal to an ulp; forces of a few N
    np.testing.assert_allclose(trace.fh, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("bad, words", [
    ({"channel": {"kind": "sample-hold", "period": 0}}, "channel.period: expected an integer"),
    ({"environment": {"kind": "wall", "stiffness": -1.0}}, "environment.stiffness: expected"),
    ({"operator": {"kind": "spring", "amplitude": [1, 2]}}, "operator.amplitude: expected"),
    ({"controllers": {"kind": "spring-damper", "spring_damper": {"b": 0}}},
     "controllers.spring_damper.b: expected values > 0"),
])
def test_the_examples_reject_bad_values_by_name(bad, words, examples):
    with pytest.raises(bilateral.ScenarioError, match=words.replace(".", r"\.")):
        validate_scenario({**bad})


def test_a_missing_or_broken_plugin_is_one_line_naming_it(tmp_path, capsys):
    assert main(["--plugin", str(tmp_path / "nope.py"), "list"]) == 2
    err = capsys.readouterr().err
    assert "--plugin: file" in err and "nope.py" in err and err.count("\n") == 1
    broken = tmp_path / "broken.py"
    broken.write_text("raise RuntimeError('half written')\n")
    assert main(["--plugin", str(broken), "list"]) == 2
    err = capsys.readouterr().err
    assert "importing" in err and "broken.py" in err and "half written" in err
    assert main(["--plugin", "no_such_module_here", "list"]) == 2
    assert "no module named 'no_such_module_here'" in capsys.readouterr().err


def test_plugins_named_in_the_environment_are_loaded():
    # a fresh process, as a user's shell would start it
    import os
    import subprocess
    import sys

    from bilateral.plugins import ENV_VAR

    env = dict(os.environ, **{ENV_VAR: os.pathsep.join(str(p) for p in EXAMPLES)})
    out = subprocess.run([sys.executable, "-c", "from bilateral.cli.main import entry; entry()",
                          "list", "--parts"], env=env, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "sample-hold" in out.stdout and "from: bilateral_plugin_" in out.stdout


def test_the_extending_docs_show_each_example_file_exactly():
    # the worked examples in docs/extending.md are the files the tests above run
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "extending.md").read_text()
    for path in EXAMPLES:
        assert f"```python\n{path.read_text().rstrip()}\n```" in doc, path.name


def test_a_redefined_plugin_kernel_gets_a_loop_of_its_own(tmp_path):
    # two kernels of one name in one file (or a notebook) must not share a cached loop
    from numba import njit

    from bilateral.loop.assembly import _source_tag

    def defined(value):  # the same name and bytecode, another constant: as a notebook cell
        scope = {}
        exec(f"def force(t, x, xd, p):\n    return {value}, 0.0, 0.0\n", scope)
        return njit(scope["force"])

    force_a, force_b = defined(1.0), defined(2.0)

    assert _source_tag(force_a) != _source_tag(force_b)
    assert _source_tag(force_a) == _source_tag(force_a)
    from bilateral.interaction.paper import paper_environment_force

    assert _source_tag(paper_environment_force) == ""  # the package's own: keyed by its hash


def test_one_plugin_spelled_two_ways_is_loaded_once(tmp_path, capsys):
    from bilateral.parts import REGISTRIES

    wall = next(p for p in EXAMPLES if p.name == "wall_environment.py")
    copy = tmp_path / "other_wall.py"  # the example under another part name
    copy.write_text(wall.read_text().replace('name="wall"', 'name="other-wall"')
                    .replace('Literal["wall"] = "wall"', 'Literal["other-wall"] = "other-wall"'))
    saved = REGISTRIES["environments"].snapshot()
    try:
        relative = os.path.relpath(copy)
        assert main(["--plugin", str(copy), "--plugin", relative, "list", "--parts"]) == 0
        assert capsys.readouterr().out.count("  other-wall ") == 1
    finally:
        REGISTRIES["environments"].restore(saved)


def test_a_plugin_that_registers_a_taken_name_is_named(tmp_path, capsys):
    clash = tmp_path / "clash.py"
    clash.write_text("from bilateral.channels.delay import IDEAL\n"
                     "from bilateral.channels import register_channel\n"
                     "register_channel(IDEAL)\n")
    assert main(["--plugin", str(clash), "list"]) == 2
    err = capsys.readouterr().err
    assert "--plugin: importing" in err and "clash.py" in err and "registered already" in err
    assert main(["--plugin", "", "list"]) == 2
    assert "--plugin: expected a .py file" in capsys.readouterr().err


def test_a_plugin_that_registers_nothing_is_said_once(capsys):
    # an importable module that defines no part: loaded, and the user is told in one line
    assert main(["--plugin", "json", "list"]) == 0
    err = capsys.readouterr().err
    assert "'json' registered no part" in err and err.count("\n") == 1


def test_check_on_a_plugin_channel_says_it_is_not_covered(examples, capsys):
    # the Section IV analysis knows the ideal and the delayed channel only: another channel
    # is named under "Not covered", never an AttributeError
    status = main([*PLUGINS, "check", "paper-fig4", "--set", "channel.kind=sample-hold",
                   "--set", "channel.period=5", "--json"])
    report = json.loads(capsys.readouterr().out)
    assert status in (0, 1)
    assert "channel_model" in [g["key"] for g in report["not_covered"]]
