"""A trace file is written whole or not at all."""

import os

import pytest

from bilateral import read_trace, write_trace
from bilateral.trace_io import FORMATS, trace_file_name


@pytest.mark.parametrize("fmt", list(FORMATS))
def test_interrupted_write_leaves_the_previous_file_and_no_temporary(tmp_path, run_trace,
                                                                     monkeypatch, fmt):
    path = tmp_path / trace_file_name(fmt)
    short = type(run_trace)(run_trace.data[:5].copy(), columns=list(run_trace.columns))
    write_trace(short, path)
    before = path.read_bytes()

    def interrupted(fd):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "fsync", interrupted)  # the data is in the temporary file only
    with pytest.raises(KeyboardInterrupt):
        write_trace(run_trace, path)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]
    assert read_trace(path).n_rows == 5


@pytest.mark.parametrize("fmt", list(FORMATS))
def test_interrupted_first_write_leaves_nothing(tmp_path, run_trace, monkeypatch, fmt):
    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_trace(run_trace, tmp_path / trace_file_name(fmt))
    assert list(tmp_path.iterdir()) == []
