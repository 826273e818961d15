"""The examples in the docstrings of the export and figure modules run and print what they say."""

import doctest
import importlib

import pytest


@pytest.mark.parametrize("module", ["bilateral.trace_io", "bilateral.metrics_result",
                                    "bilateral.plots"])
def test_docstring_examples(module):
    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0, result
