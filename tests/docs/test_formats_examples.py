"""The examples of docs/formats.md, run as written: its ``sh`` blocks through the CLI, its
``python`` blocks as doctests (outputs compared), in one folder, in the order of the page; the
``matlab`` block in GNU Octave where it is installed, and its variable names checked against
the file everywhere."""

import doctest
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

from bilateral.cli.main import main

DOC = Path(__file__).resolve().parents[2] / "docs" / "formats.md"
FENCE = re.compile(r"^```(\w+)\n(.*?)^```$", re.M | re.S)


def blocks(lang: str, lines: bool = False) -> list:
    """The bodies of the page's ``lang`` blocks (with ``lines``: ``(first line, body)``)."""
    text = DOC.read_text(encoding="utf-8")
    out = []
    for match in FENCE.finditer(text):
        if match.group(1) == lang:
            first = text.count("\n", 0, match.start(2))
            out.append((first, match.group(2)) if lines else match.group(2))
    return out


def _commands(block: str) -> list[list[str]]:
    out = []
    for line in block.splitlines():
        argv = shlex.split(line, comments=True)
        if argv:
            assert argv[0] == "bilateral", line
            out.append(argv[1:])
    return out


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A folder where the page's sh blocks have been run."""
    import os

    d = tmp_path_factory.mktemp("formats-doc")
    old = os.getcwd()
    os.chdir(d)
    try:
        for block in blocks("sh"):
            for argv in _commands(block):
                assert main(argv) == 0, argv
    finally:
        os.chdir(old)
    return d


def test_the_page_has_examples_of_every_kind():
    assert len(blocks("sh")) >= 1 and len(blocks("python")) >= 8 and len(blocks("matlab")) == 1


def test_python_examples(workdir, monkeypatch):
    monkeypatch.chdir(workdir)
    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    globs: dict = {}  # shared by the blocks, as in one session reading the page
    for i, (first, block) in enumerate(blocks("python", lines=True)):
        test = parser.get_doctest(block, globs, f"formats.md python block {i + 1}", str(DOC),
                                  first)
        assert test.examples, f"block {i + 1} has no >>> example"
        runner.run(test, clear_globs=False)
        globs = test.globs
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed"


def _matlab_names(block: str) -> set:
    return set(re.findall(r"\bs\.(\w+)", block))


def test_matlab_example_names_exist_in_the_file(workdir):
    from scipy.io import loadmat

    m = loadmat(workdir / "results" / "fig4" / "trace.mat")
    names = _matlab_names(blocks("matlab")[0])
    assert {"xm_0", "meta_status", "meta_provenance", "meta_columns"} <= names
    assert names <= set(m), names - set(m)


@pytest.mark.skipif(shutil.which("octave") is None, reason="GNU Octave is not installed")
def test_matlab_example_runs_in_octave(workdir, tmp_path):
    # headless: plot and axis are replaced by functions that check their arguments are numeric
    # columns of one length and draw nothing
    (tmp_path / "plot.m").write_text(
        "function plot(varargin)\n  n = numel(varargin{1});\n"
        "  assert(all(cellfun(@(v) isnumeric(v) && numel(v) == n, varargin)));\nend\n")
    (tmp_path / "axis.m").write_text("function axis(varargin)\nend\n")
    script = (f"warning('off', 'all'); addpath('{tmp_path}');\n" + blocks("matlab")[0]
              + "\nassert(strcmp(s.meta_status, 'ok'));\n"
              "assert(strcmp(prov.scenario, 'paper-fig4'));\n"
              "assert(isequal(size(xm), [2001 3]));\n"
              "assert(strcmp(cols{1}, 't') && strcmp(cols{2}, 'qm_0'));\n")
    proc = subprocess.run(["octave", "--no-gui", "--quiet", "--eval", script], cwd=workdir,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().splitlines()[0] == "ok"
