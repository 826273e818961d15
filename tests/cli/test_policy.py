"""The policy every command follows (docs/cli.md), checked over every command by one table.

For each command that writes: a fresh folder, a rerun without ``--force`` (refused, the result
untouched), a rerun with ``--force``, a half-written result (rerun without ``--force``), the
default output path, ``--no-figures`` removing the figures of an earlier result, a target that
cannot be written (status 4, the real target named), a diverged run (status 3) where the
command simulates; for every command bad input (status 2, one line) and an interrupt (130).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import pytest

import bilateral.scenario
from bilateral.cli import main as main_module
from bilateral.cli.main import SUBCOMMANDS, main

SHORT = ["--set", "simulation.duration=0.2"]
TUNE_SMALL = ["--n-global", "2", "--starts", "1", "--local-evals", "2", "--uncertainty", "none"]
# alpha_s = -10 drives paper-fig4's slave into its singularity at t = 0.794 s
# (tests/perf/test_cli_batch.py), so a 1 s run diverges
DIVERGE = ["--set", "interaction.alpha_s=-10", "--set", "simulation.duration=1.0"]


def _short_paper(monkeypatch, diverge=False):
    """Make ``reproduce`` fast: the paper's scenarios cut to 0.5 s, the contact section to
    one pair for 0.5 s and the delay section to one pair (and its stiff position-position
    case) on two delays for 0.5 s over the plain network channel only (the policy, not the
    numbers, is under test; each passivity layer is a batch kernel of its own to compile,
    and the whole section runs in tests/channels/test_delay_report.py, a slow check); with
    ``diverge``, paper-fig7 diverges."""
    import functools

    import bilateral.contact_report as contact_report
    import bilateral.delay_report as delay_report

    real = bilateral.scenario.load_scenario
    monkeypatch.setattr(contact_report, "contact_section", functools.partial(
        contact_report.contact_section, overrides={"simulation.duration": 0.5},
        kinds=("proposed",)))
    monkeypatch.setattr(delay_report, "delay_section", functools.partial(
        delay_report.delay_section, overrides={"simulation.duration": 0.5},
        kinds=("proposed",), delays=(0.0, 0.01)))
    monkeypatch.setattr(delay_report, "LAYERS", ("none",))

    def load(name, overrides=None):
        sc = real(name, overrides)
        if str(name).startswith("paper-fig"):
            sc = sc.replace(**{"simulation.duration": 0.5})
            if diverge and name == "paper-fig7":
                sc = sc.replace(**{"interaction.alpha_s": -10.0, "simulation.duration": 1.0})
        return sc

    monkeypatch.setattr(bilateral.scenario, "load_scenario", load)
    # and the tuned-baseline section's searches cut to a few runs each
    from bilateral.tuning import Budget, paper

    monkeypatch.setattr(paper, "REPRODUCE_BUDGET", Budget(n_global=2, n_starts=1, local_evals=2))


@dataclass
class Command:
    name: str
    argv: list                  # "{out}" stands for the output path
    out: str = ""               # the output path under tmp_path ("" : writes nothing)
    marker: str = ""            # the file written last, relative to out ("" : out itself)
    default: str = ""           # where it writes without --out, relative to the cwd
    figures: list = field(default_factory=list)   # figures it writes (relative to out)
    diverged: list | None = None                  # extra arguments that make a run diverge
    bad: list = field(default_factory=list)       # bad input
    setup: object = None        # setup(monkeypatch, diverge) before calling main

    def args(self, out, extra=()):
        return [a.replace("{out}", str(out)) for a in self.argv] + list(extra)

    def done(self, out: Path) -> Path:
        return out / self.marker if self.marker else out


COMMANDS = [
    Command("run", ["run", "paper-fig4", "--out", "{out}", *SHORT], out="o",
            marker="metrics.json", default="results/paper-fig4",
            figures=["position.png", "error.png"], diverged=DIVERGE,
            bad=["run", "paper-fig4", "--set", "simulation.dt=0"]),
    Command("reproduce", ["reproduce", "--out", "{out}"], out="o", marker="summary.json",
            default="results/paper", figures=["fig4_position.png", "fig5_comparison.png",
                                              "paper-fig4/position.png"],
            diverged=[], bad=["reproduce", "--bogus"], setup=_short_paper),
    Command("check", ["check", "paper-fig4"], bad=["check", "paper-fig4", "--delta", "2"]),
    Command("design", ["design", "--alpha-m", "2", "--alpha-s", "1", "--out", "{out}"],
            out="o.toml", default="results/designed.toml",
            bad=["design", "--alpha-m", "2", "--alpha-s", "1", "--weight", "3"]),
    # at paper-fig4's own uncertainty, 0.3: no level replaces its mass errors (no warning)
    Command("compare", ["compare", "paper-fig4", "--controllers", "proposed,model-based",
                        "--uncertainty", "0.3", "--out", "{out}", *SHORT], out="o",
            marker="comparison.json", default="results/compare-paper-fig4",
            figures=["tracking_error_u0.30.png", "force_error_u0.30.png"], diverged=DIVERGE,
            bad=["compare", "paper-fig4", "--controllers", "nope"]),
    Command("batch", ["batch", "paper-fig4", "--out", "{out}", *SHORT], out="o",
            marker="batch.csv", default="results/batch-paper-fig4", diverged=DIVERGE,
            bad=["batch", "paper-fig4", "--sweep", "x"]),
    Command("list", ["list"], bad=["list", "--bogus"]),
    Command("analyze", ["analyze", "paper-fig5", "--out", "{out}", "--points", "8"], out="o",
            marker="analysis.json", default="results/paper-fig5-analysis",
            figures=["bode_impedance.png", "criteria.png"],
            bad=["analyze", "paper-fig5", "--w-min", "-1"]),
    Command("tune", ["tune", "paper-fig4", "--controller", "position-position", "--out", "{out}",
                     *SHORT, *TUNE_SMALL], out="o", marker="tuning.json",
            default="results/tune-paper-fig4-position-position", diverged=DIVERGE,
            bad=["tune", "paper-fig4", "--controller", "position-position", "--param",
                 "position_position.kp=9:3"]),
    Command("robot", ["robot", "haptic3"], bad=["robot", "haptic3", "--task", "pose"]),
    # a study resumes a folder of the same study instead of refusing it (docs/studies.md):
    # its folder policy is tested in tests/study/test_cli_study.py
    Command("study", ["study", "s.toml"], bad=["study", "missing.toml"]),
    Command("plot", ["plot", "study.parquet"], bad=["plot", "missing.parquet"]),
    Command("contact-study", ["contact-study", "--steps", "1e-3"],
            bad=["contact-study", "--stiffness", "-1"]),
    Command("delay_study", ["delay-study", "--controllers", "proposed", "--delays", "0,0.01",
                            "--losses", "0", "--layers", "none", "--bisections", "0",
                            "--out", "{out}", *SHORT], out="o", marker="delay_study.json",
            default="results/delay-study", figures=["delay_study.png"],
            bad=["delay-study", "--delays", "x"]),
]
WRITERS = [c for c in COMMANDS if c.out]
ids = lambda cs: [c.name for c in cs]  # noqa: E731


def test_the_table_covers_every_command():
    names = {"list_cmd": "list", "contact_study": "contact-study"}
    assert sorted(c.name for c in COMMANDS) == sorted(names.get(n, n) for n in SUBCOMMANDS)


def _call(cmd, argv, monkeypatch, capsys, diverge=False):
    if cmd.setup is not None:
        cmd.setup(monkeypatch, diverge)
    status = main(argv)
    cap = capsys.readouterr()
    return status, cap.out, cap.err


@pytest.mark.parametrize("cmd", WRITERS, ids=ids(WRITERS))
def test_fresh_then_rerun_without_and_with_force(cmd, tmp_path, monkeypatch, capsys):
    out = tmp_path / cmd.out
    status, _, err = _call(cmd, cmd.args(out, ["--no-figures"] if cmd.figures else []),
                           monkeypatch, capsys)
    assert status == 0, err
    done = cmd.done(out)
    assert done.is_file()
    before = done.read_bytes()
    # without --force: refused, one line naming the target and --force, nothing touched
    status, _, err = _call(cmd, cmd.args(out), monkeypatch, capsys)
    assert status == 2
    assert len(err.strip().splitlines()) == 1, err
    assert str(out) in err and "--force" in err and "Traceback" not in err
    assert done.read_bytes() == before
    # with --force: replaced
    status, _, err = _call(cmd, cmd.args(out, ["--force", "--no-figures"] if cmd.figures
                                         else ["--force"]), monkeypatch, capsys)
    assert status == 0, err
    assert done.is_file()


@pytest.mark.parametrize("cmd", [c for c in WRITERS if c.marker],
                         ids=ids([c for c in WRITERS if c.marker]))
def test_a_half_written_result_is_rerun_without_force(cmd, tmp_path, monkeypatch, capsys):
    # what an interrupt leaves: the command's files without the one it writes last
    out = tmp_path / cmd.out
    argv = cmd.args(out, ["--no-figures"] if cmd.figures else [])
    assert _call(cmd, argv, monkeypatch, capsys)[0] == 0
    cmd.done(out).unlink()
    status, _, err = _call(cmd, argv, monkeypatch, capsys)
    assert status == 0, err
    assert cmd.done(out).is_file()


@pytest.mark.parametrize("cmd", WRITERS, ids=ids(WRITERS))
def test_default_output_path(cmd, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = [a for a in cmd.argv if a not in ("--out", "{out}")]
    status, _, err = _call(cmd, argv + (["--no-figures"] if cmd.figures else []), monkeypatch,
                           capsys)
    assert status == 0, err
    assert cmd.done(tmp_path / cmd.default).is_file()


@pytest.mark.parametrize("cmd", [c for c in WRITERS if c.figures],
                         ids=ids([c for c in WRITERS if c.figures]))
def test_no_figures_removes_the_figures_of_an_earlier_result(cmd, tmp_path, monkeypatch,
                                                            capsys):
    out = tmp_path / cmd.out
    assert _call(cmd, cmd.args(out), monkeypatch, capsys)[0] == 0
    for name in cmd.figures:
        assert (out / name).is_file(), name
    status, _, err = _call(cmd, cmd.args(out, ["--force", "--no-figures"]), monkeypatch, capsys)
    assert status == 0, err
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*.png")) == []
    assert cmd.done(out).is_file()


@pytest.mark.parametrize("cmd", WRITERS, ids=ids(WRITERS))
def test_a_target_that_cannot_be_written_is_status_4(cmd, tmp_path, monkeypatch, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("a regular file, so nothing can be created under it\n")
    out = blocker / cmd.out
    status, outtext, err = _call(cmd, cmd.args(out, ["--no-figures"] if cmd.figures else []),
                                 monkeypatch, capsys)
    assert status == 4, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bilateral: cannot write "), err
    assert str(blocker) in lines[0] and ".tmp" not in lines[0]


def test_a_file_that_cannot_be_written_is_named_not_its_temporary(tmp_path, monkeypatch,
                                                                 capsys):
    import bilateral.results

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied", str(tmp_path / "o" / ".x.abc.tmp"))

    monkeypatch.setattr(bilateral.results.tempfile, "mkstemp", refuse)
    assert main(["run", "paper-fig4", "--out", str(tmp_path / "o"), "--no-figures",
                 *SHORT]) == 4
    err = capsys.readouterr().err
    assert err == f"bilateral: cannot write {tmp_path / 'o' / 'scenario.toml'}: " \
                  "Permission denied\n"
    assert not (tmp_path / "o" / "metrics.json").exists()


@pytest.mark.parametrize("cmd", [c for c in COMMANDS if c.diverged is not None],
                         ids=ids([c for c in COMMANDS if c.diverged is not None]))
def test_a_diverged_run_is_status_3_with_its_result_written(cmd, tmp_path, monkeypatch,
                                                           capsys):
    out = tmp_path / cmd.out
    status, _, err = _call(cmd, cmd.args(out, [*cmd.diverged, "--no-figures"]
                                         if cmd.figures else cmd.diverged),
                           monkeypatch, capsys, diverge=True)
    assert status == 3, err
    assert cmd.done(out).is_file()  # the partial results are kept, marked diverged
    assert "diverged" in cmd.done(out).read_text(encoding="utf-8")


def test_check_says_a_failed_check_with_status_1(capsys):
    # check simulates only with --simulate, and a diverged simulation is then one of its
    # failing checks (sim_status): status 1, not 3 (docs/cli.md)
    assert main(["check", "paper-fig4", "--set", "interaction.alpha_s=-30"]) == 1
    assert main(["check", "paper-fig4", *DIVERGE, "--simulate"]) == 1
    assert "sim_status" in capsys.readouterr().out


@pytest.mark.parametrize("cmd", COMMANDS, ids=ids(COMMANDS))
def test_bad_input_is_status_2_with_one_line(cmd, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    status, out, err = _call(cmd, cmd.bad, monkeypatch, capsys)
    assert status == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bilateral: error: "), err
    assert not (tmp_path / "results").exists()  # nothing written


@pytest.mark.parametrize("cmd", COMMANDS, ids=ids(COMMANDS))
def test_an_interrupt_is_status_130(cmd, tmp_path, monkeypatch, capsys):
    modules = {"list": "list_cmd", "contact-study": "contact_study"}
    module = __import__(f"bilateral.cli.{modules.get(cmd.name, cmd.name)}", fromlist=["run"])

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(module, "run", interrupted)
    status, _, err = _call(cmd, cmd.args(tmp_path / (cmd.out or "x")), monkeypatch, capsys)
    assert status == main_module.EXIT_INTERRUPTED == 130
    assert err == "bilateral: interrupted; no partial result was left looking complete\n"


def test_an_interrupted_reproduction_is_resumed_without_force(tmp_path, monkeypatch, capsys):
    import importlib

    sim_module = importlib.import_module("bilateral.simulate")  # the package exports simulate()
    _short_paper(monkeypatch)
    real, calls = sim_module.simulate, []

    def simulate(scenario, **kwargs):
        calls.append(scenario.name)
        if len(calls) == 3:  # during paper-fig6, after two complete runs
            raise KeyboardInterrupt
        return real(scenario, **kwargs)

    monkeypatch.setattr(sim_module, "simulate", simulate)
    out = tmp_path / "paper"
    assert main(["reproduce", "--out", str(out), "--no-figures"]) == 130
    assert (out / "paper-fig5" / "metrics.json").is_file()
    assert not (out / "summary.json").exists()
    monkeypatch.setattr(sim_module, "simulate", real)
    capsys.readouterr()
    assert main(["reproduce", "--out", str(out), "--no-figures"]) == 0
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert sorted(summary["scenarios"]) == ["paper-fig4", "paper-fig5", "paper-fig6",
                                            "paper-fig7"]


def test_reproduce_does_not_replace_another_scenario_s_run_without_force(tmp_path, capsys):
    # a run subfolder that holds a result of another scenario is not an interrupted
    # reproduction's: refused before anything is removed
    out = tmp_path / "paper"
    assert main(["run", "paper-fig4", "--out", str(out / "paper-fig4"), "--no-figures",
                 *SHORT]) == 0
    capsys.readouterr()
    assert main(["reproduce", "--out", str(out), "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert "paper-fig4/ holds another scenario's result" in err and "--force" in err
    assert (out / "paper-fig4" / "metrics.json").is_file()


def test_the_rows_an_interrupted_run_kept_are_replaced_without_force(tmp_path, capsys):
    # Ctrl-C during `run` keeps the rows computed so far, metrics.json saying "interrupted"
    # (tests/cli/test_interrupt.py): no complete result, so a rerun needs no --force
    out = tmp_path / "o"
    assert main(["run", "paper-fig4", "--out", str(out), "--no-figures", *SHORT]) == 0
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    metrics["status"] = "interrupted"
    (out / "metrics.json").write_text(json.dumps(metrics), encoding="utf-8")
    assert main(["run", "paper-fig4", "--out", str(out), "--no-figures", *SHORT]) == 0
    assert json.loads((out / "metrics.json").read_text(encoding="utf-8"))["status"] == "ok"
