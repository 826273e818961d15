"""The inverse dynamics as a linear function of the inertial parameters, and its base set.

Standard parameters. Link ``i`` has ten, in its own frame and about its own origin (the order
of Pinocchio's ``Inertia.toDynamicParameters``)::

    pi_i = (m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz)

with ``I`` the rotational inertia about the link origin (not the centre of mass). Newton-Euler
is linear in them (W. Khalil, E. Dombre, *Modeling, Identification and Control of Robots*,
2002, ch. 9; Featherstone 2008, sec. 5.3), so ``tau = Y(q, qd, qdd) pi`` with ``Y`` of shape
``(n, 10 n)``. Armature is not a column: ``tau = Y pi + armature * qdd``.

Base parameters (M. Gautier, W. Khalil, "Direct calculation of minimum set of inertial
parameters of serial robots", IEEE TRA 6(3), 1990; numerically as in M. Gautier, "Numerical
calculation of the base inertial parameters of robots", J. Robotic Systems 8(4), 1991). Some
columns of ``Y`` are zero or linear combinations of others for every motion, so ``pi`` is not
identifiable; the base set is a basis of the identifiable combinations:

1. stack ``Y`` at ``N`` random states (``q`` inside the joint limits, ``qd``, ``qdd`` standard
   normal; seeded, so the set is reproducible) into ``W``, shape ``(N n, 10 n)``, and scale
   each column to unit norm;
2. QR without pivoting, ``W = Q R``, in the standard order (link 1 first; within a link
   ``m, mx, my, mz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz``): ``|R_kk|`` is what column ``k`` adds to
   the span of the columns before it, so column ``k`` is a base column when ``|R_kk| > tol``
   (``tol = 1e-8``; dependent columns come out at ``1e-14 .. 1e-16``, base ones above
   ``1e-4`` on every built-in robot, and the gap is reported). This keeps the first
   independent parameters and regroups later ones into them, as Gautier and Khalil's rules
   do (for the planar arm: ``Izz1 + l1^2 (m2 + m3)``);
3. the other columns depend on the base ones: ``W_d = W_b beta``, ``beta`` by least squares
   (exact to round-off);
4. base parameters ``theta = pi_b + beta pi_d`` and base regressor ``Y_b = Y[:, base]``, so
   ``Y_b theta = Y pi`` for every motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .jit import kernel
from .kernels import REVOLUTE, _cross, _forward_pass

N_LINK_PARAMETERS = 10
PARAMETER_NAMES = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
BASE_TOL = 1e-8
"""Relative threshold on the pivots of the QR of stacked regressors (see the module text)."""


@kernel(inline="always")
def _link_columns_into(i, work):
    """The 10 columns of link ``i``'s parameters as spatial forces in its own frame, into
    ``work.F`` (rows: moment, force; needs :func:`_forward_pass`)."""
    w, v, aw, av, F = work.w, work.v, work.aw, work.av, work.F
    w0, w1, w2 = w[i, 0], w[i, 1], w[i, 2]
    x0, x1, x2 = _cross(w0, w1, w2, v[i, 0], v[i, 1], v[i, 2])
    ac0, ac1, ac2 = av[i, 0] + x0, av[i, 1] + x1, av[i, 2] + x2  # classical acceleration
    al0, al1, al2 = aw[i, 0], aw[i, 1], aw[i, 2]
    # column m: (0, ac)
    F[0, 0] = F[1, 0] = F[2, 0] = 0.0
    F[3, 0], F[4, 0], F[5, 0] = ac0, ac1, ac2
    # columns h_k: moment e_k x ac ; force al x e_k + w x (w x e_k)
    for k in range(3):
        e0 = 1.0 if k == 0 else 0.0
        e1 = 1.0 if k == 1 else 0.0
        e2 = 1.0 if k == 2 else 0.0
        m0, m1, m2 = _cross(e0, e1, e2, ac0, ac1, ac2)
        a0, a1, a2 = _cross(al0, al1, al2, e0, e1, e2)
        b0, b1, b2 = _cross(w0, w1, w2, e0, e1, e2)
        c0, c1, c2 = _cross(w0, w1, w2, b0, b1, b2)
        F[0, 1 + k], F[1, 1 + k], F[2, 1 + k] = m0, m1, m2
        F[3, 1 + k], F[4, 1 + k], F[5, 1 + k] = a0 + c0, a1 + c1, a2 + c2
    # columns (Ixx, Ixy, Iyy, Ixz, Iyz, Izz): moment L(al) + w x L(w) ; force 0
    for p in range(6):
        if p == 0:
            la0, la1, la2, lw0, lw1, lw2 = al0, 0.0, 0.0, w0, 0.0, 0.0
        elif p == 1:
            la0, la1, la2, lw0, lw1, lw2 = al1, al0, 0.0, w1, w0, 0.0
        elif p == 2:
            la0, la1, la2, lw0, lw1, lw2 = 0.0, al1, 0.0, 0.0, w1, 0.0
        elif p == 3:
            la0, la1, la2, lw0, lw1, lw2 = al2, 0.0, al0, w2, 0.0, w0
        elif p == 4:
            la0, la1, la2, lw0, lw1, lw2 = 0.0, al2, al1, 0.0, w2, w1
        else:
            la0, la1, la2, lw0, lw1, lw2 = 0.0, 0.0, al2, 0.0, 0.0, w2
        c0, c1, c2 = _cross(w0, w1, w2, lw0, lw1, lw2)
        F[0, 4 + p], F[1, 4 + p], F[2, 4 + p] = la0 + c0, la1 + c1, la2 + c2
        F[3, 4 + p] = F[4, 4 + p] = F[5, 4 + p] = 0.0


@kernel
def regressor_into(q, qd, qdd, ch, work, out):
    """Regressor ``Y`` with ``Y pi = M qdd + C qd + g`` (no armature), shape (n, 10 n)."""
    n = q.shape[0]
    _forward_pass(q, qd, qdd, ch, work, True)
    E, r, F = work.E, work.r, work.F
    for j in range(n):
        for k in range(10 * n):
            out[j, k] = 0.0
    for i in range(n):
        _link_columns_into(i, work)
        # project on joint i, then move the columns down the chain to every joint j < i
        j = i
        while True:
            for k in range(10):
                if ch.jtype[j] == REVOLUTE:
                    val = ch.axis[j, 0] * F[0, k] + ch.axis[j, 1] * F[1, k] + ch.axis[j, 2] * F[2, k]
                else:
                    val = ch.axis[j, 0] * F[3, k] + ch.axis[j, 1] * F[4, k] + ch.axis[j, 2] * F[5, k]
                out[j, 10 * i + k] = val
            if j == 0:
                break
            for k in range(10):
                f0 = E[j, 0, 0] * F[3, k] + E[j, 1, 0] * F[4, k] + E[j, 2, 0] * F[5, k]
                f1 = E[j, 0, 1] * F[3, k] + E[j, 1, 1] * F[4, k] + E[j, 2, 1] * F[5, k]
                f2 = E[j, 0, 2] * F[3, k] + E[j, 1, 2] * F[4, k] + E[j, 2, 2] * F[5, k]
                c0, c1, c2 = _cross(r[j, 0], r[j, 1], r[j, 2], f0, f1, f2)
                n0 = E[j, 0, 0] * F[0, k] + E[j, 1, 0] * F[1, k] + E[j, 2, 0] * F[2, k] + c0
                n1 = E[j, 0, 1] * F[0, k] + E[j, 1, 1] * F[1, k] + E[j, 2, 1] * F[2, k] + c1
                n2 = E[j, 0, 2] * F[0, k] + E[j, 1, 2] * F[1, k] + E[j, 2, 2] * F[2, k] + c2
                F[0, k], F[1, k], F[2, k], F[3, k], F[4, k], F[5, k] = n0, n1, n2, f0, f1, f2
            j -= 1


@kernel
def base_regressor_into(q, qd, qdd, ch, base_columns, work, out):
    """Base regressor ``Y_b = Y[:, base_columns]``, shape (n, b), with ``Y_b theta = Y pi``.

    Only the base columns are computed (``base_columns`` ascending, as
    :func:`find_base_parameters` gives them), each by the same operations as in
    :func:`regressor_into`, so the numbers are those of ``Y[:, base_columns]`` to the bit.
    """
    n = q.shape[0]
    _forward_pass(q, qd, qdd, ch, work, True)
    E, r, F, ax = work.E, work.r, work.F, ch.axis
    b = base_columns.shape[0]
    c = 0
    for i in range(n):
        stop = c
        while stop < b and base_columns[stop] < 10 * (i + 1):
            stop += 1
        if stop == c:
            continue
        _link_columns_into(i, work)
        for kk in range(c, stop):
            k = base_columns[kk] - 10 * i
            for j in range(i + 1, n):
                out[j, kk] = 0.0
            n0, n1, n2, f0, f1, f2 = F[0, k], F[1, k], F[2, k], F[3, k], F[4, k], F[5, k]
            j = i
            while True:
                if ch.jtype[j] == REVOLUTE:
                    out[j, kk] = ax[j, 0] * n0 + ax[j, 1] * n1 + ax[j, 2] * n2
                else:
                    out[j, kk] = ax[j, 0] * f0 + ax[j, 1] * f1 + ax[j, 2] * f2
                if j == 0:
                    break
                # to the parent: n_p = E^T n + r x (E^T f) ; f_p = E^T f
                t0 = E[j, 0, 0] * f0 + E[j, 1, 0] * f1 + E[j, 2, 0] * f2
                t1 = E[j, 0, 1] * f0 + E[j, 1, 1] * f1 + E[j, 2, 1] * f2
                t2 = E[j, 0, 2] * f0 + E[j, 1, 2] * f1 + E[j, 2, 2] * f2
                c0, c1, c2 = _cross(r[j, 0], r[j, 1], r[j, 2], t0, t1, t2)
                m0 = E[j, 0, 0] * n0 + E[j, 1, 0] * n1 + E[j, 2, 0] * n2 + c0
                m1 = E[j, 0, 1] * n0 + E[j, 1, 1] * n1 + E[j, 2, 1] * n2 + c1
                m2 = E[j, 0, 2] * n0 + E[j, 1, 2] * n1 + E[j, 2, 2] * n2 + c2
                n0, n1, n2, f0, f1, f2 = m0, m1, m2, t0, t1, t2
                j -= 1
        c = stop


def standard_parameters(mass, h, ibar) -> np.ndarray:
    """``pi`` (10 n,) from masses (n,), first moments (n, 3) and origin inertias (n, 3, 3)."""
    n = mass.shape[0]
    pi = np.empty(10 * n)
    for i in range(n):
        I = ibar[i]
        pi[10 * i:10 * i + 10] = (mass[i], h[i, 0], h[i, 1], h[i, 2], I[0, 0], I[0, 1],
                                  I[1, 1], I[0, 2], I[1, 2], I[2, 2])
    return pi


def parameter_names(n: int) -> tuple[str, ...]:
    """Names of the standard parameters, ``m1, mx1, ..., Izz<n>`` (links numbered from 1)."""
    return tuple(f"{p}{i + 1}" for i in range(n) for p in PARAMETER_NAMES)


@dataclass(frozen=True)
class BaseParameters:
    """A base-parameter set of one chain (see the module docstring).

    Attributes
    ----------
    columns : ndarray of int64, shape (b,)
        Indices of the base columns in the standard regressor.
    dependent : ndarray of int64, shape (10 n - b,)
        The other columns.
    beta : ndarray, shape (b, 10 n - b)
        ``Y[:, dependent] = Y[:, columns] beta``.
    pivots : ndarray, shape (10 n,)
        ``|R_kk|`` of the QR of the column-scaled stacked regressor, in the standard order.
    samples : int
        Number of random states stacked.
    """

    columns: np.ndarray
    dependent: np.ndarray
    beta: np.ndarray
    pivots: np.ndarray
    samples: int

    @property
    def count(self) -> int:
        """Number of base parameters ``b``."""
        return int(self.columns.shape[0])

    def theta(self, pi: np.ndarray) -> np.ndarray:
        """Base parameters ``theta = pi_b + beta pi_d`` of standard parameters ``pi``."""
        return pi[self.columns] + self.beta @ pi[self.dependent]

    def expressions(self, names, digits: int = 4) -> list[str]:
        """Each base parameter as a readable combination, e.g. ``Izz2 + 0.1866 m3``."""
        out = []
        for k, col in enumerate(self.columns):
            terms = [names[col]]
            for j, dep in enumerate(self.dependent):
                c = self.beta[k, j]
                if abs(c) > 1e-10:
                    sign = "-" if c < 0 else "+"
                    mag = abs(c)
                    coef = "" if abs(mag - 1.0) < 1e-10 else f"{mag:.{digits}g} "
                    terms.append(f"{sign} {coef}{names[dep]}")
            out.append(" ".join(terms))
        return out


def find_base_parameters(ch, lower, upper, work, samples: int | None = None,
                         seed: int = 0) -> BaseParameters:
    """Base parameters of chain ``ch`` by QR of stacked random regressors.

    Parameters
    ----------
    ch : ChainArrays
    lower, upper : ndarray, shape (n,)
        Joint limits [rad or m]; infinite limits sample ``[-pi, pi]`` (revolute) or
        ``[-1, 1]`` m (prismatic).
    work : ChainWork
    samples : int, optional
        Random states stacked; default ``max(20, 10 n)`` (``W`` has then ``10 n^2`` rows or
        more for ``10 n`` columns).
    seed : int
        Seed of the state generator.
    """
    from scipy.linalg import qr

    n = ch.mass.shape[0]
    samples = max(20, 10 * n) if samples is None else samples
    rng = np.random.default_rng(seed)
    span = np.where(ch.jtype == REVOLUTE, np.pi, 1.0)
    lo = np.where(np.isfinite(lower), lower, -span)
    hi = np.where(np.isfinite(upper), upper, span)
    W = np.empty((samples * n, 10 * n))
    Y = np.empty((n, 10 * n))
    for s in range(samples):
        q = rng.uniform(lo, hi)
        regressor_into(q, rng.standard_normal(n), rng.standard_normal(n), ch, work, Y)
        W[s * n:(s + 1) * n] = Y
    scale = np.linalg.norm(W, axis=0)
    Ws = W / np.where(scale > 0, scale, 1.0)
    R = qr(Ws, mode="r")[0]
    pivots = np.abs(np.diag(R))  # |R_kk|: what column k adds to the span of columns < k
    base = pivots > BASE_TOL
    columns = np.flatnonzero(base).astype(np.int64)
    dependent = np.flatnonzero(~base).astype(np.int64)
    beta = np.linalg.lstsq(W[:, columns], W[:, dependent], rcond=None)[0]
    return BaseParameters(columns, dependent, np.ascontiguousarray(beta), pivots, samples)
