"""Short scenario variants shared by the performance-path tests (never timed)."""

from __future__ import annotations

import pytest

import bilateral

# 2 s of the paper's Fig. 4 loop: long enough that the sliding variable chatters, the adaptive
# estimate moves and a delayed channel fills its buffer, short enough to run in a few ms.
SHORT = {"simulation.duration": 2.0}

VARIANTS = {
    "fig4": {},
    "saturation": {"controllers.slave.switching": "saturation"},
    "reference-law": {"controllers.master.adaptation": "reference"},
    "no-adaptation": {"controllers.master.adaptation": "off"},
    "delay": {"channel.kind": "delay", "channel.delay": 0.005},
    "substeps": {"simulation.substeps": 3},
    "log-every": {"simulation.log_every": 7},
    # a strongly non-passive environment drives the slave to its singularity at t = 0.794 s
    "diverges": {"interaction.alpha_s": -10.0},
}


def variant(name: str, **extra) -> bilateral.Scenario:
    """The named variant of ``paper-fig4``, shortened to 2 s, with ``extra`` overrides."""
    return bilateral.load_scenario("paper-fig4", {**SHORT, **VARIANTS[name], **extra})


@pytest.fixture
def make_variant():
    return variant
