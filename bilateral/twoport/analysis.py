"""The two-port analysis of a scenario: hybrid matrix, absolute stability, transparency and
Z-width of its loop linearised at an operating point (:mod:`.linearise`).

:func:`analyze` returns an :class:`Analysis`, whose :meth:`Analysis.to_dict` is the JSON of
``bilateral analyze`` and whose :meth:`Analysis.verdicts` is its table. Frequencies are
angular [rad/s]; the discrete model is evaluated at ``z = exp(j w dt)``, so ``w`` must stay
below the Nyquist frequency ``pi / dt``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .criteria import llewellyn, multiport_margin
from .hybrid import (
    check_frequencies, frequency_grid, hybrid_from_admittance, transmitted_impedance,
    transparency_error, z_width,
)
from .linearise import LinearLoop, linearise


@dataclass(frozen=True)
class Analysis:
    """Every frequency-domain quantity of one scenario's linearised loop.

    Attributes
    ----------
    linear : LinearLoop
        The linear models (python-control objects a user can keep using).
    w : ndarray, shape (n,)
        Angular frequencies [rad/s].
    H : ndarray, shape (n, 6, 6), complex
        Hybrid matrix (:mod:`.hybrid` conventions).
    Z_e, Z_t : ndarray, shape (n, 3, 3), complex
        The scenario's linearised environment and the impedance the operator feels [N s/m].
    """

    linear: LinearLoop
    w: np.ndarray
    H: np.ndarray
    Z_e: np.ndarray
    Z_t: np.ndarray
    axes = ("x", "y", "phi")

    def header(self) -> str:
        """The line ``bilateral analyze`` prints above its table."""
        core = self.linear.core
        return (f"{self.scenario.name} ({self.scenario.controllers.kind}), linearised at q = "
                f"{[round(v, 4) for v in core.pose[0]]}; "
                + "; ".join(core.notes or ("no part replaced",)))

    @property
    def scenario(self):
        return self.linear.core.scenario

    def transparency_error(self) -> np.ndarray:
        """``||Z_t - Z_e|| / ||Z_e||`` per frequency [-]."""
        return transparency_error(self.Z_t, self.Z_e)

    def llewellyn(self):
        """Llewellyn's conditions per axis (:func:`.criteria.llewellyn`)."""
        return llewellyn(self.H)

    def multiport_margin(self) -> np.ndarray:
        """The coupled-axes margin per frequency (:func:`.criteria.multiport_margin`)."""
        return multiport_margin(self.H)[0]

    def scattering_mu(self) -> np.ndarray:
        """The structured singular value of the scattering matrix per frequency
        (:func:`.scattering.scattering_mu`; ``<= 1``: the coupled-axes condition holds)."""
        from .scattering import scattering_mu

        return scattering_mu(self.H)[0]

    def z_width(self):
        """``(z_min, z_max, width_db)`` (:func:`.hybrid.z_width`)."""
        return z_width(self.H)

    def unstable_port_poles(self) -> np.ndarray:
        """Poles of ``h11``, ``h22`` on or outside the unit circle (:mod:`.ports`); empty when
        Llewellyn's precondition holds."""
        return self.linear.unstable_port_poles()

    def verdicts(self) -> list[tuple[str, str, str]]:
        """Rows ``(check, value, verdict)`` of the short table. Llewellyn's conditions and the
        coupled-axes criterion hold only with their precondition (``h11``, ``h22`` without
        poles on or outside the unit circle): a frequency-wise test cannot see such a pole."""
        rho = self.linear.spectral_radius()
        ll = self.llewellyn()
        mm = self.multiport_margin()
        te = self.transparency_error()
        _, _, width = self.z_width()
        bad = self.unstable_port_poles()
        pre = bad.size == 0
        rows = [("closed loop (scenario's operator and environment)",
                 f"spectral radius {rho:.6f}", "stable" if rho < 1.0 else "unstable"),
                ("h11, h22 poles inside the unit circle (Llewellyn's precondition)",
                 "none outside" if pre else
                 f"{bad.size} on or outside, largest |z| {np.max(np.abs(bad)):.6g}",
                 "holds" if pre else "fails")]
        for i, axis in enumerate(("x", "y", "phi")):
            j = int(np.argmin(ll.eta[:, i]))
            rows.append((f"Llewellyn, axis {axis}",
                         f"min eta {ll.eta[j, i]:.4g} at {self.w[j]:.4g} rad/s"
                         + ("" if pre else " (precondition fails)"),
                         "holds" if pre and bool(np.all(ll.holds[:, i])) else "fails"))
        j = int(np.argmin(mm))
        rows.append(("coupled axes (m-DOF)", f"min margin {mm[j]:.4g} at {self.w[j]:.4g} rad/s"
                     + ("" if pre else " (precondition fails)"),
                     "holds" if pre and bool(np.all(mm >= -1e-9)) else "fails"))
        mu = self.scattering_mu()
        j = int(np.argmax(mu))
        rows.append(("coupled axes, mu of the scattering matrix (Li, Tavakoli, Huang)",
                     f"max mu {mu[j]:.4g} at {self.w[j]:.4g} rad/s"
                     + ("" if pre else " (precondition fails)"),
                     "holds" if pre and bool(np.all(mu <= 1.0 + 1e-9)) else "fails"))
        rows.append(("transparency error ||Z_t - Z_e|| / ||Z_e||",
                     f"median {np.nanmedian(te):.3g}, max {np.nanmax(te):.3g}", "info"))
        rows.append(("Z-width per axis (rigid over free)",
                     ", ".join(f"{a} {np.min(width[:, i]):.1f} to {np.max(width[:, i]):.1f} dB"
                               for i, a in enumerate(("x", "y", "phi"))), "info"))
        return rows

    def to_dict(self) -> dict:
        """The numbers as plain JSON-compatible data."""
        ll = self.llewellyn()
        mm = self.multiport_margin()
        z_min, z_max, width = self.z_width()
        core = self.linear.core

        def cplx(a):
            a = np.asarray(a)
            return {"re": np.real(a).tolist(), "im": np.imag(a).tolist()}

        diag = lambda a: np.diagonal(a, axis1=1, axis2=2)  # noqa: E731
        h = self.H
        return {
            "scenario": self.scenario.name,
            "controllers": self.scenario.controllers.kind,
            "dt": core.dt,
            "delay_ticks": {"master_to_slave": self.linear.delays[0],
                            "slave_to_master": self.linear.delays[1]},
            "operating_point": {"q_m": list(core.pose[0]), "q_s": list(core.pose[1])},
            "linearisation_notes": list(core.notes),
            "states": {"two_port": self.linear.free_two_port.nstates,
                       "closed_loop": self.linear.free_closed_loop.nstates,
                       "delay_free_two_port": int(self.linear.free_two_port.free.nstates),
                       "delay_free_closed_loop": int(self.linear.free_closed_loop.free.nstates)},
            "closed_loop_spectral_radius": self.linear.spectral_radius(),
            "environment": {"K_e": core.Z_e[0].tolist(), "B_e": core.Z_e[1].tolist()},
            "operator": {"K_h": core.Z_h[0].tolist(), "B_h": core.Z_h[1].tolist()},
            "w": self.w.tolist(),
            "h11_diag": cplx(diag(h[:, :3, :3])), "h12_diag": cplx(diag(h[:, :3, 3:])),
            "h21_diag": cplx(diag(h[:, 3:, :3])), "h22_diag": cplx(diag(h[:, 3:, 3:])),
            "Z_t_diag": cplx(diag(self.Z_t)), "Z_e_diag": cplx(diag(self.Z_e)),
            "transparency_error": np.nan_to_num(self.transparency_error(), nan=-1).tolist(),
            "llewellyn_eta": np.where(np.isfinite(ll.eta), ll.eta, 1e300).tolist(),
            "llewellyn_holds": ll.holds.tolist(),
            "multiport_margin": mm.tolist(),
            "scattering_mu": self.scattering_mu().tolist(),
            "unstable_port_poles": {"re": self.unstable_port_poles().real.tolist(),
                                    "im": self.unstable_port_poles().imag.tolist()},
            "z_width_db": width.tolist(),
            "verdicts": [{"check": c, "value": v, "verdict": r} for c, v, r in self.verdicts()],
        }


def default_band(dt: float) -> tuple[float, float]:
    """``(0.1 rad/s, 0.9 pi / dt)``: up to 90 % of the Nyquist frequency."""
    return 0.1, 0.9 * math.pi / dt


def analyze(scenario, *, pose=None, w=None, w_min=None, w_max=None, points: int = 200
            ) -> Analysis:
    """Linearise a validated scenario and compute its two-port quantities.

    Parameters
    ----------
    scenario : Scenario
    pose : array-like, shape (3,), optional
        Joint angles of both arms at the operating point [rad] (default: the scenario's
        initial angles).
    w : array-like, optional
        Angular frequencies [rad/s]; else ``points`` log-spaced from ``w_min`` to ``w_max``
        (default :func:`default_band`).

    Raises
    ------
    ParameterError
        A bad frequency range (empty, negative, above Nyquist), a part without linearisation,
        a singular operating point, or a two-port without a master impedance.
    """
    from ..robots.mass_damper import is_mass_damper

    if is_mass_damper(scenario):   # linear plants: the closed form is the analysis
        from .onedof_scenario import analyze_onedof

        if pose is not None:
            raise ParameterError(f"pose: the 1-DOF mass-damper pair is linear and has no "
                                 f"operating point; expected none, got {list(pose)}")
        return analyze_onedof(scenario, w=w, w_min=w_min, w_max=w_max, points=points)
    lin = linearise(scenario, pose)
    lo, hi = default_band(lin.dt)
    if w is None:
        w = frequency_grid(lo if w_min is None else w_min, hi if w_max is None else w_max,
                           points)
    w = check_frequencies(w)
    nyquist = math.pi / lin.dt
    if np.max(w) >= nyquist:
        raise ParameterError(f"w_max: expected below the Nyquist frequency pi/dt = "
                             f"{nyquist:.6g} rad/s, got {np.max(w):.6g}")
    H = hybrid_from_admittance(lin.admittance(w))
    Z_e = lin.environment_impedance(w)
    return Analysis(lin, w, H, Z_e, transmitted_impedance(H, Z_e))
