"""Fixtures for tests that load the plug-in examples of docs/examples (and put every registry
back as it was afterwards, so that other tests see only the built-in parts)."""

from __future__ import annotations

import sys
from contextlib import contextmanager
from pathlib import Path

import pytest

from bilateral import plugins
from bilateral.controllers import CONTROLLER_TABLES
from bilateral.parts import REGISTRIES

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "docs" / "examples").glob("*.py"))


@contextmanager
def examples_loaded():
    """Every example plug-in loaded inside the block; the registries restored after it."""
    registries = [*REGISTRIES.values(), CONTROLLER_TABLES]
    saved = [r.snapshot() for r in registries]
    try:
        yield [plugins.load_plugin(str(path)) for path in EXAMPLES]
    finally:
        for registry, state in zip(registries, saved):
            registry.restore(state)
        for path in EXAMPLES:
            module = plugins._LOADED.pop(str(path), None)
            if module is not None:
                sys.modules.pop(module.__name__, None)


@pytest.fixture(scope="module")
def examples():
    """Every example plug-in loaded for the module's tests."""
    with examples_loaded() as modules:
        yield modules
