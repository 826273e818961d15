"""Shared fixtures: the built-in scenarios, their traces (simulated once per session)."""

from __future__ import annotations

import pytest

from bilateral import load_scenario, simulate


@pytest.fixture(scope="session")
def builtin_traces():
    """``name -> (scenario, trace)`` for every paper scenario (about 0.2 s each once compiled)."""
    out = {}
    for name in ("paper-fig4", "paper-fig5", "paper-fig6", "paper-fig7"):
        sc = load_scenario(name)
        out[name] = (sc, simulate(sc))
    return out

