"""The stages of one classical RK4 step, shared by the chain loop and a world run's master.

:func:`rk4_stages` is a template: its global ``stage_deriv(t, y, a, b, w, dy)`` is bound to the
derivative of the plant it integrates (:func:`bilateral.loop.nd.run.plant_deriv` with ``a, b =
plant, forces``; :func:`bilateral.world.tick.master_deriv` with ``a, b = arm_m, op``), so each
caller compiles its own copy (:mod:`bilateral.loop.nd.assembly`,
:mod:`bilateral.world.assembly`) and both integrate with the same arithmetic.
"""

from __future__ import annotations

stage_deriv = None  # bound per plant


def rk4_stages(ts, h, m, a, b, w):
    """Stages 2 to 4 and the update of one classical RK4 step of length ``h`` [s] from time
    ``ts`` [s] of the first ``m`` entries of ``w.y`` (in place), stage 1 given in ``w.k1``;
    ``w.yt``, ``w.k2``, ``w.k3``, ``w.k4`` are its buffers. Allocation-free."""
    y, yt, k1, k2, k3, k4 = w.y, w.yt, w.k1, w.k2, w.k3, w.k4
    for i in range(m):
        yt[i] = y[i] + 0.5 * h * k1[i]
    stage_deriv(ts + 0.5 * h, yt, a, b, w, k2)
    for i in range(m):
        yt[i] = y[i] + 0.5 * h * k2[i]
    stage_deriv(ts + 0.5 * h, yt, a, b, w, k3)
    for i in range(m):
        yt[i] = y[i] + h * k3[i]
    stage_deriv(ts + h, yt, a, b, w, k4)
    for i in range(m):
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
