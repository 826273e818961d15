"""Z-width against the sample rate and the delay (Colgate and Brown 1994; as a two-port range,
Hashtrudi-Zaad and Salcudean 2001).

For each control period ``dt`` and one-way delay ``T`` the scenario's loop is linearised again
(:mod:`.linearise`, the delay as ``z^-d``: :mod:`.delay_free`), and at each frequency of a
band the range of impedances the operator can feel is taken from ``H``
(:func:`.hybrid.z_width`): from free motion (``Z_e = 0``) to a rigid
environment (``Z_e -> infinity``). A row also says whether the loop with the scenario's own
operator and environment is stable, and whether the two-port is absolutely stable over the band
(the coupled-axes criterion), since a range the loop cannot render stably is no range at all.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from .criteria import multiport_margin
from .hybrid import check_frequencies, hybrid_from_admittance, z_width
from .delay_free import delayed_loop
from .delayed import spectral_radius
from .linearise import linearise_core


def z_width_sweep(scenario, dts, delays, w, pose=None) -> list[dict]:
    """Z-width rows for every ``dt`` in ``dts`` [s] and delay in ``delays`` [s].

    Each delay must be a whole number of the ``dt`` it is paired with (``round(T / dt)``
    ticks, within 1e-6).

    Returns
    -------
    list of dict
        ``dt``, ``delay``, ``ticks``, ``z_width_db_min``, ``z_width_db_max`` (over ``w`` and
        the axes) and the frequencies where they occur, ``w_at_min``, ``w_at_max`` [rad/s],
        ``closed_loop_spectral_radius``, ``closed_loop_stable`` (it is < 1),
        ``absolutely_stable``.

    Notes
    -----
    The width is a ratio at each frequency, not a passivity test: for a PD coupling it grows
    without bound as ``w -> 0`` (``z_max`` keeps the coupling's spring ``K_p / (j w)``,
    ``z_min`` does not: ``|z_max / z_min| -> K_p / (w (b_m + b_s + ...))``), so its maximum
    sits at the band's lowest frequency and is set by the gains alone, the same for every
    ``dt`` and axis; the sample rate shows in the two stability columns
    (``docs/analysis.md``, "The Z-width sweep").

    Raises
    ------
    ParameterError
        A ``dt`` <= 0, a delay < 0 or not a whole number of ticks, a bad band.
    """
    w = check_frequencies(w)
    rows = []
    for dt in dts:
        if not (np.isfinite(dt) and dt > 0):
            raise ParameterError(f"dt: expected a finite value > 0 [s], got {dt}")
        if np.max(w) >= np.pi / dt:
            raise ParameterError(f"w: expected below the Nyquist frequency pi/dt = "
                                 f"{np.pi / dt:.6g} rad/s of dt = {dt:g} s, got {np.max(w):g}")
        core = linearise_core(scenario.replace(**{"simulation.dt": float(dt)}), pose)
        for delay in delays:
            ticks = delay / dt
            if not (np.isfinite(delay) and delay >= 0) or abs(ticks - round(ticks)) > 1e-6 * max(1, ticks):
                raise ParameterError(f"delay: expected a whole number >= 0 of dt = {dt:g} s, "
                                     f"got {delay}")
            d = int(round(ticks))
            resp = delayed_loop(core, d, d, False).response(np.exp(1j * w * dt))
            H = hybrid_from_admittance(resp[:, 6:12])
            _, _, width = z_width(H)
            rho = spectral_radius(delayed_loop(core, d, d, True).companion()[0])
            lo, hi = np.unravel_index(np.argmin(width), width.shape), np.unravel_index(
                np.argmax(width), width.shape)
            rows.append({"dt": float(dt), "delay": float(delay), "ticks": d,
                         "z_width_db_min": float(np.min(width)),
                         "z_width_db_max": float(np.max(width)),
                         "w_at_min": float(w[lo[0]]), "w_at_max": float(w[hi[0]]),
                         "closed_loop_spectral_radius": float(rho),
                         "closed_loop_stable": bool(rho < 1.0),
                         "absolutely_stable": bool(np.all(multiport_margin(H)[0] >= -1e-9))})
    return rows
