"""SHA-256 of the traces of the paper's scenarios and of every built-in controller pair (ideal
and delayed channel, substeps, decimated logging, each adaptation law), alone and in one batch.

    python bench/trace_hashes.py > hashes.json      # on two commits; then: diff the two files

Equal hashes mean bit-identical traces. Not a test (hashes of floating-point results can differ
between machines and library versions); a check to run before and after a change of the core.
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
    out = [(name, bilateral.load_scenario(name)) for name in
           ("paper-fig4", "paper-fig5", "paper-fig6", "paper-fig7")]
    for kind in KINDS:
        fig4 = bilateral.load_scenario("paper-fig4", {"simulation.duration": 5.0})
        out.append((f"fig4-{kind}", with_controller(fig4, kind)))
        fig7 = bilateral.load_scenario("paper-fig7", {"simulation.duration": 3.0,
                                                      "channel.kind": "delay",
                                                      "channel.delay": 0.005})
        out.append((f"fig7-{kind}-delay", with_controller(fig7, kind)))
    out.append(("fig4-substeps-logevery", bilateral.load_scenario("paper-fig4", {
        "simulation.substeps": 3, "simulation.log_every": 7,
        "controllers.slave.switching": "saturation"})))
    out.append(("fig4-reference", bilateral.load_scenario(
        "paper-fig4", {"controllers.master.adaptation": "reference"})))
    return out


def digest(trace) -> str:
    return hashlib.sha256(np.ascontiguousarray(trace.data).tobytes()).hexdigest()[:16]


def hashes(alone, batched=()) -> dict:
    """``label -> [digest, status, rows]`` of each ``(label, scenario)`` of ``alone``
    simulated by itself, with ``"batch-same"`` (or ``"batch-DIFFERS:<digest>"``) appended for
    each of ``batched`` (labels of ``alone``) run in one batch."""
    out = {}
    for label, scenario in alone:
        trace = bilateral.simulate(scenario)
        out[label] = [digest(trace), trace.status, trace.n_rows]
    if batched:
        for (label, _), trace in zip(batched, bilateral.simulate_batch(
                [s for _, s in batched], workers=2)):
            out[label].append("batch-same" if digest(trace) == out[label][0]
                              else "batch-DIFFERS:" + digest(trace))
    return out


def main() -> int:
    runs = cases()
    json.dump(hashes(runs, runs), sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
