"""Seeded random joint states for the planar 3R tests."""

from __future__ import annotations

import math

import numpy as np
import pytest


def random_states(rng: np.random.Generator, n: int, qd_max: float = 3.0, min_sin_q2: float = 0.0):
    """``n`` joint states ``(q, qd)``: angles in [-pi, pi), velocities in [-qd_max, qd_max].

    With ``min_sin_q2 > 0`` only states with ``|sin q2| >= min_sin_q2`` are returned (redrawn,
    so the count is exact).
    """
    out = []
    while len(out) < n:
        q = rng.uniform(-math.pi, math.pi, 3)
        qd = rng.uniform(-qd_max, qd_max, 3)
        if abs(math.sin(q[1])) >= min_sin_q2:
            out.append((q, qd))
    return out


@pytest.fixture
def make_states():
    """:func:`random_states`, as a fixture so that test modules need not import this file."""
    return random_states
