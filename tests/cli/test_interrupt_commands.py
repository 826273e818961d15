"""Ctrl-C in ``batch``, ``compare`` and ``reproduce`` keeps every run that finished, leaves the
folder half-written (``docs/cli.md``: a rerun replaces it without ``--force``) and exits 130;
their progress line appears on a terminal only.

The interrupt is delivered as Ctrl-C delivers it, ``SIGINT`` to this process, from the progress
callback that the command passes to the simulation (spans made small so that a run has many)."""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import subprocess
import sys
import time

import pytest

import bilateral
from bilateral.cli import progress as progress_module
from bilateral.cli.main import main
from bilateral.loop import spans


def _interrupt_when(monkeypatch, cls_name, when):
    """Replace ``progress.<cls_name>`` by a subclass that sends SIGINT to this process once
    ``when(self, done, total)`` is true."""
    base = getattr(progress_module, cls_name)

    class Interrupting(base):
        sent = False

        def __call__(self, done, total):
            super().__call__(done, total)
            if not Interrupting.sent and when(self, done, total):
                Interrupting.sent = True
                os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(progress_module, cls_name, Interrupting)
    return base


def _rows(path):
    return list(csv.DictReader(io.StringIO(path.read_text(encoding="utf-8"))))


def test_an_interrupted_batch_keeps_its_finished_runs_and_a_rerun_replaces_it(
        tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(spans, "SPAN_STEPS", 400)
    # --max-memory 0.001: every run a chunk of its own; the third run (2 s = 2000 ticks, in
    # spans of 400) is interrupted after its second span, the fourth never starts
    argv = ["batch", "paper-fig4", "--sweep", "simulation.duration=0.2,0.3,2.0,0.25",
            "--max-memory", "0.001", "--workers", "1", "--out", str(tmp_path / "b")]
    plain = _interrupt_when(monkeypatch, "RunsProgress", lambda p, done, total: p.chunks == 3
                            and done == 800)
    assert main(argv) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "the 2 of 4 runs that finished" in err, err
    rows = _rows(tmp_path / "b" / "batch.csv")
    assert [r["status"] for r in rows] == ["ok", "ok", "interrupted", "interrupted"]
    assert [r["steps"] for r in rows[2:]] == ["800", "0"]  # rows logged (log_every 1)
    assert float(rows[2]["t_fail"]) == 0.8 and rows[2]["rms_position_error_norm"] == ""
    # the finished runs' metrics are those of the runs alone
    for row, duration in zip(rows[:2], (0.2, 0.3)):
        trace = bilateral.simulate(bilateral.load_scenario(
            "paper-fig4", {"simulation.duration": duration}))
        assert float(row["rms_position_error_norm"]) == bilateral.compute_metrics(
            trace)["rms_position_error_norm"]
    manifest = json.loads((tmp_path / "b" / "batch.json").read_text(encoding="utf-8"))
    assert manifest["status"] == "interrupted" and manifest["finished_runs"] == [0, 1]
    # half-written: the same command again, without --force, completes it
    monkeypatch.setattr(progress_module, "RunsProgress", plain)
    assert main(argv) == 0
    rows = _rows(tmp_path / "b" / "batch.csv")
    assert [r["status"] for r in rows] == ["ok"] * 4
    manifest = json.loads((tmp_path / "b" / "batch.json").read_text(encoding="utf-8"))
    assert manifest["status"] == "complete" and "finished_runs" not in manifest
    # and a complete batch is refused without --force, as before
    assert main(argv) == 2


def test_sigint_stops_a_long_batch_within_two_seconds_keeping_the_finished_runs(tmp_path):
    bilateral.simulate(bilateral.load_scenario("paper-fig4", {"simulation.duration": 0.01}))
    out = tmp_path / "long"
    proc = subprocess.Popen(
        [sys.executable, "-c", "from bilateral.cli.main import entry; entry()", "batch",
         "paper-fig4", "--sweep", "simulation.duration=0.5,0.5,400000", "--workers", "2",
         "--set", "simulation.log_every=1000", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=dict(os.environ), text=True)
    time.sleep(6.0)  # past start-up and the cached loop's loading, inside the simulation
    assert proc.poll() is None
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    elapsed = time.perf_counter() - sent
    assert proc.returncode == 130, err
    # a span of ticks is about 0.25 s; measuring and writing the kept runs takes the rest
    assert elapsed < 2.0, elapsed
    rows = _rows(out / "batch.csv")
    assert [r["status"] for r in rows] == ["ok", "ok", "interrupted"], err
    assert json.loads((out / "batch.json").read_text(encoding="utf-8"))["status"] == \
        "interrupted"
    assert "the 2 of 3 runs that finished" in err and err.count("\n") == 1, err


COMPARE = ["compare", "paper-fig4", "--controllers", "proposed,model-based", "--uncertainty",
           "0,0.3", "--set", "simulation.duration=0.5"]


def test_an_interrupted_comparison_keeps_its_finished_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(spans, "SPAN_STEPS", 100)
    out = tmp_path / "c"
    # interrupted in the third run (proposed at u = 0.3), after the level u = 0 is complete
    plain = _interrupt_when(monkeypatch, "Progress",
                            lambda p, done, total: "run 3 of 4" in p.label and done >= 200)
    assert main([*COMPARE, "--out", str(out)]) == 130
    # one line besides the warning that the levels replace paper-fig4's own mass errors
    err = "".join(line for line in capsys.readouterr().err.splitlines(keepends=True)
                  if not line.startswith("bilateral: warning:"))
    assert err.count("\n") == 1, err
    assert "during proposed at u = 0.3 (run 3 of 4); kept the 2 finished runs" in err, err
    assert "figures for u = 0;" in err and "no comparison.json" in err
    assert not (out / "comparison.json").exists()
    rows = _rows(out / "comparison.csv")
    assert [(r["controller"], r["uncertainty"]) for r in rows] == [("proposed", "0.0"),
                                                                 ("model-based", "0.0")]
    assert "Interrupted: 2 of 4 runs finished" in (out / "comparison.md").read_text("utf-8")
    assert sorted(p.name for p in (out / "scenarios").iterdir()) == [
        "model-based_u0.00.toml", "proposed_u0.00.toml"]
    assert sorted(p.name for p in out.glob("*.png")) == ["force_error_u0.00.png",
                                                          "tracking_error_u0.00.png"]
    # half-written: the same command, without --force, completes it
    monkeypatch.setattr(progress_module, "Progress", plain)
    assert main([*COMPARE, "--out", str(out), "--no-figures"]) == 0
    assert len(_rows(out / "comparison.csv")) == 4 and not list(out.glob("*.png"))


def test_an_interrupted_reproduction_keeps_its_finished_runs(tmp_path, monkeypatch, capsys):
    from tests.cli.test_policy import _short_paper

    _short_paper(monkeypatch)
    monkeypatch.setattr(spans, "SPAN_STEPS", 100)
    out = tmp_path / "paper"
    _interrupt_when(monkeypatch, "Progress",
                    lambda p, done, total: "paper-fig6" in p.label and done >= 200)
    assert main(["reproduce", "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert ("interrupted during paper-fig6; kept the 2 finished runs in "
            f"{out} (paper-fig4, paper-fig5, with their figures), paper-fig6/ holds the rows "
            "computed (metrics.json: status interrupted); no summary.json") in err, err
    assert (out / "fig4_position.png").is_file() and (out / "fig5_error.png").is_file()
    assert not (out / "fig6_velocity.png").exists() and not (out / "summary.json").exists()
    for name in ("paper-fig4", "paper-fig5"):
        m = json.loads((out / name / "metrics.json").read_text(encoding="utf-8"))
        assert m["status"] == "ok"
    m = json.loads((out / "paper-fig6" / "metrics.json").read_text(encoding="utf-8"))
    assert m["status"] == "interrupted" and m["steps"] == 200
    assert not (out / "paper-fig7").exists()


class _Terminal(io.StringIO):
    def __init__(self, tty):
        super().__init__()
        self.tty = tty

    def isatty(self):
        return self.tty


@pytest.mark.parametrize("tty", [True, False])
def test_progress_of_several_runs_shows_on_a_terminal_only(tty, monkeypatch):
    monkeypatch.setattr(progress_module, "SHOW_AFTER_S", 0.0)
    monkeypatch.setattr(progress_module, "REFRESH_S", 0.0)
    monkeypatch.setattr(progress_module, "_NOTICE_GIVEN", [True])  # no compile notice timer
    stream = _Terminal(tty)
    with progress_module.Progress("compare", stream=stream) as p:
        each = p.run(2, 4, "proposed, u = 0.3")
        each(100, 1000)
        time.sleep(0.01)
        each(600, 1000)
    text = stream.getvalue()
    if not tty:
        assert text == ""
        return
    assert "compare: run 2 of 4 (proposed, u = 0.3)" in text
    assert "60.0 % of 1,000 ticks" in text and "s left" in text
    assert text.endswith("\r")  # the line is cleared at the end


@pytest.mark.parametrize("tty", [True, False])
def test_batch_progress_counts_the_runs_done_on_a_terminal_only(tty, monkeypatch):
    monkeypatch.setattr(progress_module, "SHOW_AFTER_S", 0.0)
    monkeypatch.setattr(progress_module, "REFRESH_S", 0.0)
    monkeypatch.setattr(progress_module, "_NOTICE_GIVEN", [True])
    stream = _Terminal(tty)
    with progress_module.RunsProgress("batch", [100, 300, 1000, 50], stream=stream) as p:
        p.chunk(0, 2)(100, 300)
        p(300, 300)
        p.chunk(2, 2)
        time.sleep(0.01)
        p(500, 1000)
    text = stream.getvalue()
    if not tty:
        assert text == ""
        return
    # after 500 ticks of the second chunk: runs 0, 1 and the 50-tick run 3 are done
    assert "batch: 3 of 4 runs done; chunk 2,  50.0 % of 1,000 ticks" in text
    assert "s left" in text


def test_the_cli_shows_progress_when_stderr_is_a_terminal(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(spans, "SPAN_STEPS", 100)
    monkeypatch.setattr(progress_module, "SHOW_AFTER_S", 0.0)
    monkeypatch.setattr(progress_module, "REFRESH_S", 0.0)
    argv = ["batch", "paper-fig4", "--sweep", "simulation.duration=0.2,0.3", "--workers", "1"]
    assert main([*argv, "--out", str(tmp_path / "plain")]) == 0
    assert "runs done" not in capsys.readouterr().err  # captured stderr is no terminal
    monkeypatch.setattr(progress_module, "enabled", lambda stream=None: True)
    assert main([*argv, "--out", str(tmp_path / "tty")]) == 0
    assert "batch: 1 of 2 runs done" in capsys.readouterr().err


def test_quiet_silences_progress_even_on_a_terminal(monkeypatch):
    assert progress_module.enabled(_Terminal(True)) and not progress_module.enabled(
        _Terminal(False))
    monkeypatch.setattr(progress_module, "QUIET", True)
    assert not progress_module.enabled(_Terminal(True))
