"""How the master's adaptation laws compare on one scenario: the impedance they achieve.

The master's job is its target impedance (eq. 2). The residual
``M_dm xdd_m + B_dm xd_m + K_dm (x_m - x_s) - (f_h - f_e)`` is zero for an exact model; this
module measures its RMS after the transient for each adaptation law.
"""

from __future__ import annotations

import numpy as np

from .metrics import compute_metrics, impedance_residual
from .validation import as_matrix3
from .plants import build_arm

LAWS = (
    ("off", {}),
    ("paper", {}),
    ("reference", {}),
    # faster adaptation (the update uses Gamma^-1 = 100)
    ("paper, gamma = 0.01", {"controllers.master.adaptation": "paper",
                             "controllers.master.gamma": 0.01}),
    ("reference, gamma = 0.01", {"controllers.master.adaptation": "reference",
                                 "controllers.master.gamma": 0.01}),
    # the reference law's feedback K_D alone: estimates frozen by an enormous Gamma
    ("reference, estimates frozen", {"controllers.master.adaptation": "reference",
                                     "controllers.master.gamma": 1e12}),
)


def master_impedance_error(trace, t_from: float = 5.0) -> np.ndarray:
    """RMS per axis of the master's eq. (2) residual for ``t >= t_from`` [N, N, N m]."""
    spec = trace.scenario.controllers.master
    res = impedance_residual(trace, as_matrix3("M_d", spec.M_d), as_matrix3("B_d", spec.B_d),
                             as_matrix3("K_d", spec.K_d))
    keep = trace.t[1:-1] >= t_from
    return np.sqrt(np.mean(res[keep] ** 2, axis=0))


def adaptation_study(scenario, laws=LAWS, t_from: float = 5.0) -> list[dict]:
    """Simulate ``scenario`` with each adaptation law; one row of numbers per law."""
    from .simulate import simulate

    rows = []
    for law, extra in laws:
        trace = simulate(scenario.replace(**({"controllers.master.adaptation": law} | extra
                                             if not extra else extra)))
        m = compute_metrics(trace)
        theta_true = build_arm(trace.scenario.master).true.theta
        rows.append({
            "adaptation": law,
            "status": trace.status,
            "impedance_error": master_impedance_error(trace, t_from).tolist()
            if trace.status == "ok" else None,
            "rms_position_error_norm": m["rms_position_error_norm"],
            "theta_final_over_true": (trace["theta"][-1] / theta_true).tolist(),
        })
    return rows
