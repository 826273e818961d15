"""Independent reference evaluations of Section IV, written from the equations, not the code.

Everything here is plain numpy on explicit formulas: the closed loop's right-hand side
(eqs. 5, 6 with the operator and environment), the storage function term by term, and each
printed condition as one line of eigenvalues.
"""

from __future__ import annotations

import numpy as np


def random_spd(rng: np.random.Generator, lo: float, hi: float) -> np.ndarray:
    """A random symmetric positive definite 3x3 matrix with eigenvalues in ``[lo, hi]``."""
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return q @ np.diag(rng.uniform(lo, hi, 3)) @ q.T


def emin(a):
    return np.linalg.eigvalsh(0.5 * (a + a.T)).min()


def emax(a):
    return np.linalg.eigvalsh(0.5 * (a + a.T)).max()


def split(z):
    return z[0:3], z[3:6], z[6:9], z[9:12]


def rhs(z, alpha0, p):
    """``d/dt (x_m, x_s, xd_m, xd_s)`` of eqs. (5), (6) with ``f_h = alpha_0 - alpha_m r_m``,
    ``f_e = alpha_s r_s`` (``p``: dict of gains, ``lam`` a 3x3 matrix)."""
    xm, xs, vm, vs = split(z)
    lam = p["lam"]
    fh = alpha0 - p["alpha_m"] * (vm + lam @ xm)
    fe = p["alpha_s"] * (vs + lam @ xs)
    acc_m = np.linalg.solve(p["M_dm"], fh - fe - p["B_dm"] @ vm - p["K_dm"] @ (xm - xs))
    e, ed = xs - xm, vs - vm
    edd = np.linalg.solve(p["M_ds"], -fe - p["B_ds"] @ ed - p["K_ds"] @ e)
    return np.concatenate([vm, vs, acc_m, acc_m + edd])


def storage(z, p):
    """The paper's ``V`` (state part) term by term, with ``M_de = M_ds`` and the ``e_s`` weight
    ``k lambda + 2 lambda (B_ds - lambda M_ds)``,
    ``k lambda = K_ds - lambda B_ds + lambda^2 M_ds``."""
    xm, xs, vm, vs = split(z)
    lam = p["lam"]
    e, ed = xs - xm, vs - vm
    rm, re = vm + lam @ xm, ed + lam @ e
    d_m = p["B_dm"] - lam @ p["M_dm"]
    d_s = p["B_ds"] - lam @ p["M_ds"]
    k_lam = p["K_ds"] - lam @ p["B_ds"] + lam @ lam @ p["M_ds"]
    return (rm @ p["M_dm"] @ rm + re @ p["M_ds"] @ re + e @ (k_lam + 2 * lam @ d_s) @ e
            + xm @ lam @ (2 * p["alpha_m"] * np.eye(3) + d_m) @ xm
            + 2 * p["alpha_s"] * xs @ lam @ xs)


def quadratic_matrix(f, n=12):
    """The symmetric ``P`` of a quadratic form ``f(z) = z^T P z``, by polarisation (exact)."""
    eye = np.eye(n)
    p = np.empty((n, n))
    for i in range(n):
        p[i, i] = f(eye[i])
    for i in range(n):
        for j in range(i + 1, n):
            p[i, j] = p[j, i] = 0.5 * (f(eye[i] + eye[j]) - p[i, i] - p[j, j])
    return p


def linear_matrix(f, n=12):
    """The matrix of a linear map ``f``, column by column."""
    return np.column_stack([f(col) for col in np.eye(n)])


def direct_conditions(p, delta=0.5):
    """Each printed condition of Section IV as a verdict, straight from the print.

    ``p`` holds 3x3 matrices ``lam, M_dm, ...`` and scalars ``alpha_m, alpha_s``; the reading of
    ``docs/paper-notes.md``: products are symmetrised, ``k lambda^2 = (k lambda) lambda``,
    ``kappa_m = 2 max(0, -alpha_s) (1 + l_max(lambda)^2)``.
    """
    lam, am, as_ = p["lam"], p["alpha_m"], p["alpha_s"]
    d_m = p["B_dm"] - lam @ p["M_dm"]
    d_s = p["B_ds"] - lam @ p["M_ds"]
    k_lam2 = (p["K_ds"] - lam @ p["B_ds"] + lam @ lam @ p["M_ds"]) @ lam
    kappa = min(2 * emin(d_m), 2 * emin(lam @ d_s), 2 * emin(d_s))
    k_min = kappa - 2 * max(0.0, -as_) * (1 + emax(lam) ** 2)
    p_v = quadratic_matrix(lambda z: storage(z, p))
    a = linear_matrix(lambda z: rhs(z, np.zeros(3), p))
    q = -(a.T @ p_v + p_v @ a)
    return {
        "Dm_pd": emin(d_m) > 0,
        "Ds_pd": emin(d_s) > 0,
        "A1": am + emin(d_m) >= emax(p["K_dm"]),
        "A2": am * emin(lam) ** 2 >= emax(lam @ p["K_dm"]),
        "A3": emin(lam @ d_s) + emin(k_lam2) >= 1,
        "B1": emax(p["K_dm"]) <= 2 * am,
        "B2": emax(lam @ p["K_dm"]) <= 2 * am * emin(lam) ** 2,
        "B3": emin(k_lam2) >= 1,
        "B4": k_min > 0,
        "V_pd": emin(p_v) > 0,
        "Q_pd": emin(q) > 0,
    }, {"K_min": k_min, "P_V": p_v, "Q": q, "A": a}
