"""Shared arms and seeded random states for the planar 3R tests."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bilateral.robots import Planar3R


def random_arm(rng: np.random.Generator, link_model: str = "rod") -> Planar3R:
    """An arm with masses in [0.2, 5] kg and lengths in [0.1, 1.5] m, drawn from ``rng``."""
    return Planar3R(
        masses=tuple(rng.uniform(0.2, 5.0, 3)),
        lengths=tuple(rng.uniform(0.1, 1.5, 3)),
        link_model=link_model,
    )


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


@pytest.fixture(params=["rod", "point"])
def paper_arm(request) -> Planar3R:
    """The paper's arm, ``m = (1, 1, 1)`` kg, ``l = (0.8, 0.8, 0.3)`` m, for each link model."""
    return Planar3R(link_model=request.param)


@pytest.fixture
def make_arm():
    """:func:`random_arm`, as a fixture so that test modules need not import this file."""
    return random_arm


@pytest.fixture
def make_states():
    """:func:`random_states`, as a fixture."""
    return random_states
