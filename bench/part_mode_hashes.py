"""SHA-256 of the traces of the human-arm operator's modes and of every contact law: its
minimum-jerk reaches and recorded path, every contact law on one plane, the tissue block, one
law on several surfaces and several laws at once, on the planar loop; the operator's modes on
chain arms too (the dimension-generic loop) and with the slave in a MuJoCo world; the planar
cases alone and in one batch.

    python bench/part_mode_hashes.py > part-hashes.json   # on two trees; then: diff the files

Equal hashes mean bit-identical traces (:mod:`bench.trace_hashes` is the same check for the
paper's scenarios and every controller pair). Not a test: hashes of floating-point results can
differ between machines and library versions. The recorded path is written to a temporary
file whose contents are fixed here.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import numpy as np
from trace_hashes import hashes  # bench/ (the script's folder)

import bilateral

FREE = {"environment": {"kind": "paper"}, "interaction.alpha_s": 0.0}
REACHES = {"kind": "human-arm", "targets": [[0.08, 0.0], [0.0, 0.02]], "reach_time": 0.8,
           "dwell": 0.3}
HUNT_CROSSLEY = {"kind": "plane", "point": [0.05, 0.0], "normal": [-1.0, 0.0],
                 "law": "hunt-crossley", "stiffness": 2.0e6, "damping": 6.0e5,
                 "exponent": 1.5}
TISSUE_LAW = {"kind": "plane", "point": [0.05, 0.0], "normal": [-1.0, 0.0], "law": "tissue",
              "stiffness": 3000.0, "damping": 0.5, "stiffening": 150.0}
TWO_WALLS = {"kind": "surfaces", "surfaces": [
    {"point": [0.05, 0.0], "normal": [-1.0, 0.0], "law": "kelvin-voigt", "stiffness": 5.0e4,
     "damping": 20.0},
    {"point": [0.0, 0.03], "normal": [0.0, -1.0], "law": "kelvin-voigt", "stiffness": 2.0e4,
     "damping": 10.0}]}
CHAIN = {"master.robot": "planar3r-chain", "slave.robot": "planar3r-chain"}


def write_path(folder: Path) -> str:
    """A recorded path (a reach out to 6 cm and back, with a sideways wobble), as CSV."""
    t = np.linspace(0.0, 2.5, 126)
    x = 0.06 * np.sin(np.pi * t / 2.5) ** 2
    y = 0.01 * np.sin(2.0 * np.pi * t)
    phi = 0.02 * np.sin(np.pi * t)
    path = folder / "path.csv"
    path.write_text("t,x,y,phi\n" + "\n".join(f"{a:.6f},{b:.9f},{c:.9f},{d:.9f}"
                                              for a, b, c, d in zip(t, x, y, phi)) + "\n")
    return str(path)


def cases(path: str) -> tuple[list, list]:
    """``(planar cases, other cases)``, each a list of ``(label, scenario)``."""
    load = bilateral.load_scenario
    short = {"simulation.duration": 3.0}
    recorded = {"kind": "human-arm", "path": path}
    planar = [
        ("plane-kelvin-voigt", load("contact-wall", short)),
        ("plane-hunt-crossley", load("contact-wall", {**short, "environment": HUNT_CROSSLEY})),
        ("plane-tissue-law", load("contact-wall", {**short, "environment": TISSUE_LAW})),
        ("tissue", load("contact-wall", {**short, "environment": {"kind": "tissue"}})),
        ("surfaces-mixed", load("contact-wall", {**short, "environment": {"kind": "surfaces"}})),
        ("surfaces-one-law", load("contact-wall", {**short, "environment": TWO_WALLS})),
        ("human-arm-reaches-free", load("contact-wall", {**short, **FREE,
                                                         "operator": REACHES})),
        ("human-arm-reaches-plane", load("contact-wall", {**short, "operator": REACHES})),
        ("human-arm-path-surfaces", load("contact-wall", {
            **short, "operator": recorded, "environment": {"kind": "surfaces"}})),
    ]
    chain = {**CHAIN, "simulation.duration": 2.0}
    other = [  # the contact environments check the slave's pose on the planar arm only
        ("chain-human-arm-reaches", load("contact-wall", {**chain, **FREE,
                                                          "operator": REACHES})),
        ("chain-human-arm-path", load("contact-wall", {**chain, **FREE,
                                                       "operator": recorded})),
        ("world-paper", load("mujoco-wall", {"simulation.duration": 1.0})),
        ("world-human-arm-reaches", load("mujoco-wall", {"simulation.duration": 1.0,
                                                         "operator": REACHES})),
        ("world-human-arm-path", load("mujoco-wall", {"simulation.duration": 1.0,
                                                      "operator": recorded})),
    ]
    return planar, other


def main() -> int:
    with tempfile.TemporaryDirectory() as folder:
        planar, other = cases(write_path(Path(folder)))
        out = hashes(planar + other, planar)
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
