"""What the compiled wall approximates: ``mujoco-wall`` in its MuJoCo scene against the same
scenario with the compiled Kelvin-Voigt plane at the scene's wall (frictionless, 50 kN/m,
20 N s/m) on the paper's closed-form planar 3R (the same arm), 8 s each.

Prints a markdown table (``docs/world.md``, "What the compiled models approximate"):
``python bench/world_contact.py``. Not a timing: the numbers are the physics of the two runs.
"""

from __future__ import annotations

import numpy as np

import bilateral

PLANE = {"kind": "plane", "point": [0.05, 0.0], "normal": [-1.0, 0.0], "law": "kelvin-voigt",
         "stiffness": 50000.0, "damping": 20.0}


def closed_form_twin(overrides=None):
    """``mujoco-wall`` on the paper's closed-form planar 3R (the same arm; the compiled
    contact environments run on it) with the compiled plane at the scene's wall."""
    data = bilateral.load_scenario("mujoco-wall", overrides).resolved()
    data["master"] = {"mass_error": data["master"]["mass_error"]}
    data["slave"] = {}
    data["environment"] = PLANE
    return bilateral.scenario.validate_scenario(data)


def summary(trace) -> dict:
    """Contact figures of a trace of ``mujoco-wall`` (the wall at x = 0.05 m, normal -x)."""
    t, xs, fe = np.ravel(trace["t"]), trace["xs"], trace["fe"]
    touching = fe[:, 0] > 0.0
    onsets = int(np.count_nonzero(touching[1:] & ~touching[:-1]) + touching[0])
    first = float(t[np.argmax(touching)]) if touching.any() else float("nan")
    last = float(t[len(t) - 1 - np.argmax(touching[::-1])]) if touching.any() else float("nan")
    pressing = fe[:, 0] > 0.5
    return {
        "first contact [s]": first,
        "last contact [s]": last,
        "onsets": onsets,
        "time in contact [s]": float(touching.sum() * (t[1] - t[0])),
        "max penetration [mm]": float(max(0.0, (xs[:, 0] - 0.05).max()) * 1e3),
        "mean normal force in contact [N]": float(fe[pressing, 0].mean()),
        "mean tangential / normal force": float(np.mean(np.abs(fe[pressing, 1])
                                                         / fe[pressing, 0])),
        "slave's slide along the wall [mm]": float((xs[pressing, 1].max()
                                                    - xs[pressing, 1].min()) * 1e3),
        "final x_s [mm]": float(xs[-1, 0] * 1e3),
    }


def main() -> None:
    world = bilateral.simulate("mujoco-wall")
    compiled = bilateral.simulate(closed_form_twin())
    a, b = summary(world), summary(compiled)
    print("| `mujoco-wall`, 8 s | MuJoCo world | compiled plane |")
    print("| --- | ---: | ---: |")
    for key in a:
        fa, fb = a[key], b[key]
        fmt = "{:d}" if isinstance(fa, int) else "{:.3g}"
        print(f"| {key} | {fmt.format(fa)} | {fmt.format(fb)} |")


if __name__ == "__main__":
    main()
