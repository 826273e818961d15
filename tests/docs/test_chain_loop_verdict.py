"""The 6-DOF section of docs/performance.md (``make bench``, bench/chain_loop.py) states the
goal's verdict from the run's own numbers: met only when the rate and both ratios reach it."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))

import chain_loop  # noqa: E402


def _result(rate, pin_ratio, mj_ratio):
    python = {"cpu_ticks_per_s": 1.0, "ticks_per_s": 1.0, "compiled_speedup": 1.0,
              "plant_cpu_s_per_tick": 2e-5}
    return {"compiled": {"cpu_ticks_per_s": rate, "ticks_per_s": rate, "ticks": 2000,
                         "cpu_rounds": [0.02, 0.02, 0.02]},
            "pinocchio": {**python, "compiled_speedup_cpu": pin_ratio},
            "mujoco": {**python, "compiled_speedup_cpu": mj_ratio},
            "load_average": [0.5, 0.7]}


def test_the_verdict_is_met_only_when_every_goal_is_reached():
    goal, x = chain_loop.GOAL_TICKS_PER_S, chain_loop.GOAL_SPEEDUP
    assert chain_loop.verdict(_result(goal, x, x)).count("not met") == 0
    assert chain_loop.verdict(_result(goal - 1, x, x)).count("not met") == 1
    assert chain_loop.verdict(_result(goal, x, x - 0.01)).count("not met") == 1
    assert chain_loop.verdict(_result(goal - 1, x - 0.01, x)).count("not met") == 2


def test_the_section_holds_the_table_the_numbers_and_the_verdict():
    res = _result(83_550.0, 7.7, 5.4)
    text = "\n".join(chain_loop.section(res))
    assert text.startswith("## Chain arms: the 6-DOF pair\n")
    assert "| compiled (loop alone by CPU; `bilateral.simulate` by wall) | 83,550 |" in text
    assert "7.7x and 5.4x" in text and "83,550 ticks/s against 100,000: not met" in text
    assert "the median of 3 calls of 2,000 ticks" in text
