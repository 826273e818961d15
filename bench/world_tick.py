"""Cost per tick of the slave in a MuJoCo world next to the compiled slave, in one run.

``mujoco-wall`` (the planar 3R slave in the built-in scene ``planar3r-wall``, 8 RK4 substeps
per 1 kHz tick) timed, in alternating rounds (medians):

- **compiled slave**: the same scenario without ``[slave.world]`` (the slave integrated by the
  dimension-generic loop; no wall: the compiled walls run on the closed form only),
  ``bilateral.simulate``'s loop time;
- **closed form with the compiled wall**: the same arms in the paper's closed-form loop with
  the Kelvin-Voigt plane at the scene's wall (``bench/world_contact.py``), for scale;
- **MuJoCo slave**: ``bilateral.simulate`` on ``mujoco-wall`` (Python-driven per tick), its
  loop time;
- its parts, each timed alone over the same number of ticks: the compiled part of a tick
  (one resumption of :func:`bilateral.world.tick.world_ticks`: both measurements, channel,
  controllers, the master's RK4, a logged row), and MuJoCo's ``mj_step(nstep = substeps)``
  plus ``mj_forward`` from Python.

Prints a markdown table (``docs/performance.md``, "The slave in a MuJoCo world"):
``python bench/world_tick.py [--ticks 2000] [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

import bilateral
from bilateral.loop.nd.packing import loop_args
from bilateral.world.driver import pack_world, start
from world_contact import closed_form_twin



def _compiled(ticks: int) -> float:
    sc = bilateral.load_scenario("mujoco-wall", {"simulation.duration": ticks / 1000.0})
    return bilateral.simulate(sc.replace(**{"slave.world": None})).wall_time_s / ticks


def _closed_form(ticks: int) -> float:
    sc = closed_form_twin({"simulation.duration": ticks / 1000.0})
    return bilateral.simulate(sc).wall_time_s / ticks


def _world(ticks: int) -> float:
    sc = bilateral.load_scenario("mujoco-wall", {"simulation.duration": ticks / 1000.0})
    return bilateral.simulate(sc).wall_time_s / ticks


def _parts(ticks: int) -> tuple[float, float]:
    import mujoco

    sc = bilateral.load_scenario("mujoco-wall", {"simulation.duration": ticks / 1000.0})
    world = pack_world(sc)
    grid, plant, forces, ctrl, chan, work = loop_args(world.run)
    data, mj, adr = start(world)
    log = np.empty((world.run.n_rows, len(world.run.columns)))
    gen = world.tick(grid, plant, forces, ctrl, chan, log, work, mj, adr)
    next(gen)
    t0 = time.perf_counter()
    for _ in range(ticks - 1):
        next(gen)
    compiled = (time.perf_counter() - t0) / (ticks - 1)
    model, n = world.scene.model, world.run.substeps
    t0 = time.perf_counter()
    for _ in range(ticks):
        mujoco.mj_step(model, data, n)
        mujoco.mj_forward(model, data)
    return compiled, (time.perf_counter() - t0) / ticks


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    _compiled(50), _closed_form(50), _world(50), _parts(50)  # compile and load first
    rows = {"compiled": [], "closed": [], "world": [], "tick": [], "mujoco": []}
    for _ in range(args.repeat):
        rows["compiled"].append(_compiled(args.ticks))
        rows["closed"].append(_closed_form(args.ticks))
        rows["world"].append(_world(args.ticks))
        tick, mj = _parts(args.ticks)
        rows["tick"].append(tick)
        rows["mujoco"].append(mj)
    med = {k: statistics.median(v) * 1e6 for k, v in rows.items()}
    print(f"load average {os.getloadavg()[0]:.1f}, {args.ticks} ticks, medians of "
          f"{args.repeat} rounds\n")
    print("| slave | per tick [us] | x compiled |")
    print("| --- | ---: | ---: |")
    print(f"| compiled (dimension-generic loop, free) | {med['compiled']:.1f} | 1 |")
    print(f"| compiled (closed-form loop, compiled wall) | {med['closed']:.1f} | "
          f"{med['closed'] / med['compiled']:.2f} |")
    print(f"| MuJoCo world (Python-driven per tick) | {med['world']:.1f} | "
          f"{med['world'] / med['compiled']:.2f} |")
    print(f"| of which: compiled part of the tick | {med['tick']:.1f} | "
          f"{med['tick'] / med['compiled']:.2f} |")
    print(f"| of which: `mj_step` x 8 + `mj_forward` | {med['mujoco']:.1f} | "
          f"{med['mujoco'] / med['compiled']:.2f} |")
    rest = med["world"] - med["tick"] - med["mujoco"]
    print(f"| of which: the Python loop (the rest) | {rest:.1f} | "
          f"{rest / med['compiled']:.2f} |")


if __name__ == "__main__":
    main()
