"""Absolute stability of a multi-axis two-port as a structured singular value of its
scattering matrix (the form of Li, Tavakoli and Huang's m-DOF criterion).

With waves of unit reference impedance at each port (port 1 in the units of
:func:`.criteria` 's scaling), ``a = (y + x) / 2`` and ``b = Sigma (y - x) / 2`` for the hybrid
pair ``x = (v_h, f_e)``, ``y = (f_h, -v_e) = H x`` and ``Sigma = diag(I, -I)``, the scattering
matrix is::

    S = Sigma (H - I) (H + I)^-1,        |a|^2 - |b|^2 = Re(x^* H x)

(the power into the two ports). A passive termination of port ``i`` reflects ``a_i = Gamma_i
b_i`` with ``||Gamma_i|| <= 1``, so the two-port is absolutely stable (stable for every pair of
passive, possibly cross-coupled, terminations of ``m`` axes each) iff ``S`` is stable and, at
every frequency, the structured singular value of ``S`` for two full ``m x m`` blocks is at most
one. For two full complex blocks the D-scaled bound is exact (Doyle 1982)::

    mu(S) = min_{d > 0} || diag(I, d I) S diag(I, I / d) ||

This is an independent route to the coupled-axes margin of :func:`.criteria.multiport_margin`
(the S-procedure on the ports' powers): ``mu <= 1`` iff ``d^2 = sigma^2`` weights the ports'
powers to a non-negative sum, which is ``Q(sigma) >= 0``. ``tests/twoport/test_multiport.py``
checks that the two agree.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from .criteria import _scaled


def scattering_from_hybrid(H: np.ndarray) -> np.ndarray:
    """``S = Sigma (H - I) (H + I)^-1`` (module doc), shape (n, 2m, 2m), complex.

    ``H`` (shape (n, 2m, 2m)) in consistent units (port 1 scaled as :func:`.criteria` does, or
    any real reference impedance).
    """
    H = np.asarray(H, dtype=complex)
    k = H.shape[-1]
    m = k // 2
    eye = np.eye(k)
    sigma = np.diag(np.r_[np.ones(m), -np.ones(m)])
    # (H - I)(H + I)^-1 = ((H + I)^-T (H - I)^T)^T
    X = np.swapaxes(np.linalg.solve(np.swapaxes(H + eye, 1, 2), np.swapaxes(H - eye, 1, 2)),
                    1, 2)
    return sigma @ X


_REFERENCES = (1.0, 2.0, 0.5, 3.7, 0.27)


def _scaled_norm(S, m, log_d):
    d = 10.0 ** log_d
    D = np.r_[np.ones(m), d * np.ones(m)]
    return np.linalg.norm(D[:, None] * S / D[None, :], 2)


def scattering_mu(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``mu`` of the scattering matrix for two full ``m x m`` blocks per frequency (module
    doc), and the minimising ``d``; both shape (n,). ``<= 1``: absolutely stable at that
    frequency (with ``S`` stable, which is Llewellyn's precondition on ``h11``, ``h22``)."""
    Hs = _scaled(np.asarray(H, dtype=complex))
    m = Hs.shape[-1] // 2
    # unit reference impedances make S infinite where H + I is singular; H / r is the same
    # two-port with references r at port 1 and 1 / r at port 2, and the verdict does not
    # depend on them: take the first r of a few that leaves H / r + I well conditioned
    eye = np.eye(2 * m)
    for i in range(Hs.shape[0]):
        for r in _REFERENCES:
            if np.linalg.cond(Hs[i] / r + eye) < 1e8:
                Hs[i] = Hs[i] / r
                break
    S = scattering_from_hybrid(Hs)
    mu = np.empty(S.shape[0])
    best = np.empty(S.shape[0])
    grid = np.linspace(-8.0, 8.0, 65)    # log10 d
    for i in range(S.shape[0]):
        vals = [_scaled_norm(S[i], m, g) for g in grid]
        j = int(np.argmin(vals))
        lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]
        res = minimize_scalar(lambda g: _scaled_norm(S[i], m, g), bounds=(lo, hi),
                              method="bounded", options={"xatol": 1e-10})
        if res.fun <= vals[j]:
            mu[i], best[i] = res.fun, 10.0 ** res.x
        else:
            mu[i], best[i] = vals[j], 10.0 ** grid[j]
    return mu, best

