"""SHA-256 of the traces of the dimension-generic loop (chain arms): every controller pair for
chain arms, both built-in chain scenarios, the pose and the position task, gravity, substeps,
decimated logging, a delayed channel, each adaptation law, a 3-vector operator and
environment adapted to the loop, the 1-DOF task (mass-damper) and the scaled (mapped) channel.

    python bench/nd_trace_hashes.py > nd-hashes.json   # on two commits; then: diff the files

Equal hashes mean bit-identical traces: the check that a change of the loop's kernels kept
its numbers (:mod:`bench.trace_hashes` is the same check for the planar paper loop). Not a
test (hashes of floating-point results can differ between machines and library versions).
"""

from __future__ import annotations

import hashlib
import json
import sys

import numpy as np

import bilateral
from bilateral.compare import with_controller

KINDS = ("proposed", "model-based", "position-position", "position-force", "four-channel")


def cases() -> list[tuple[str, bilateral.Scenario]]:
    load = bilateral.load_scenario
    out = [("puma560-fig4", load("puma560-fig4", {"simulation.duration": 2.0})),
           ("haptic3-puma560", load("haptic3-puma560", {"simulation.duration": 2.0}))]
    for kind in KINDS:
        out.append((f"puma-{kind}", with_controller(
            load("puma560-fig4", {"simulation.duration": 1.0}), kind)))
        out.append((f"haptic-{kind}-delay", with_controller(load("haptic3-puma560", {
            "simulation.duration": 1.0, "channel.kind": "delay", "channel.delay": 0.005}),
            kind)))
    out.append(("puma-adaptation-off", load("puma560-fig4", {
        "simulation.duration": 1.0, "controllers.master.adaptation": "off"})))
    out.append(("puma-gravity-substeps-logevery", load("puma560-fig4", {
        "simulation.duration": 1.0, "simulation.substeps": 3, "simulation.log_every": 7,
        "master.gravity": True, "slave.gravity": True,
        "controllers.slave.switching": "saturation"})))
    out.append(("mass-damper-pp", load("mass-damper-pp", {"simulation.duration": 1.0})))
    out.append(("haptic3-puma560-scaled", load("haptic3-puma560-scaled",
                                                {"simulation.duration": 1.0})))
    out.append(("planar3r-chain-fig4", load("paper-fig4", {
        "simulation.duration": 2.0, "master.robot": "planar3r-chain",
        "slave.robot": "planar3r-chain"})))
    out.append(("planar3r-chain-fig7", load("paper-fig7", {
        "simulation.duration": 2.0, "master.robot": "planar3r-chain",
        "slave.robot": "planar3r-chain"})))
    return out


def digest(trace) -> str:
    return hashlib.sha256(np.ascontiguousarray(trace.data).tobytes()).hexdigest()[:16]


def main() -> int:
    out = {}
    for label, scenario in cases():
        trace = bilateral.simulate(scenario)
        out[label] = [digest(trace), trace.status, trace.n_rows]
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
