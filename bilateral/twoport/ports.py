"""Llewellyn's precondition: the poles of ``h11`` and ``h22`` (no poles in the closed right
half plane; for the sampled loop, none on or outside the unit circle).

``h11`` is the master port's impedance with the slave port free (``f_e = 0``, the master's
velocity imposed), ``h22`` the slave port's admittance with the master's velocity held at zero.
Both are the loop with the master's velocity constrained by ``f_h``, so both have as poles the
dynamics left when the output ``v_m`` of the channel ``f_h -> v_m`` (with ``f_e = 0``) is held
at zero: its *zero dynamics*, the invariant zeros of that channel, ``h11 = Y11^-1``. They are
the finite generalised eigenvalues ``z`` of the Rosenbrock pencil::

    [ A - z I   B_h ]
    [ C_v       D   ]          (B_h: the columns of f_h, C_v: the rows of v_m)

of the discrete two-port model (:attr:`~.linearise.LinearLoop.two_port`). Such a zero can be
a mode that ``H`` never shows (cancelled): the common position of both arms is one (with the
master held still the slave settles onto it, ``z = 1``, and no port force depends on where the
pair rests, so ``h11`` is finite at ``w = 0`` as the closed form ``Z_m' - C^2 / Z_s'`` is).
So a candidate on or outside the unit circle counts only if ``H`` grows near it
(:func:`is_pole`: ``|H|`` at distance ``1e-6 |z|`` against ``1e-3 |z|``; a simple pole gives a
ratio of 1000, a cancelled one about 1).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

UNIT_CIRCLE_TOL = 1e-9
"""A pole with ``|z| >= 1 - UNIT_CIRCLE_TOL`` is on or outside the unit circle (closed right
half plane)."""


def port_poles(two_port, m: int | None = None) -> np.ndarray:
    """Poles of ``h11`` and ``h22`` of a discrete two-port model (module doc), shape (k,),
    complex.

    Parameters
    ----------
    two_port : control.StateSpace
        Inputs ``f_h`` (first ``m``), ``f_e``; outputs ``x_m``, ``x_s``, ``v_m``, ``v_s`` of
        ``m`` entries each (:func:`~.linearise.assemble` with the ports open).
    m : int, optional
        Task axes (default: a quarter of the outputs).
    """
    A, B, C, D = (np.asarray(a, dtype=float) for a in (two_port.A, two_port.B, two_port.C,
                                                       two_port.D))
    m = C.shape[0] // 4 if m is None else m
    Bh = B[:, :m]
    Cv, Dv = C[2 * m:3 * m], D[2 * m:3 * m, :m]
    n = A.shape[0]
    P = np.block([[A, Bh], [Cv, Dv]])
    Q = np.zeros_like(P)
    Q[:n, :n] = np.eye(n)
    z = scipy.linalg.eigvals(P, Q)
    return z[np.isfinite(z) & (np.abs(z) < 1e12)]


def _hybrid_at(two_port, z, m):
    from .hybrid import hybrid_from_admittance

    A, B, C, D = (np.asarray(a, dtype=float) for a in (two_port.A, two_port.B, two_port.C,
                                                       two_port.D))
    Y = C @ np.linalg.solve(z * np.eye(A.shape[0]) - A, B) + D
    return hybrid_from_admittance(Y[None, 2 * m:4 * m, :])[0]


def is_pole(two_port, z0: complex, m: int | None = None, hybrid_at=None) -> bool:
    """Whether ``h11`` or ``h22`` grows near ``z0`` (module doc): a pole ``H`` shows.
    ``hybrid_at(z)`` evaluates ``H`` at a complex ``z`` (default: a dense solve on
    ``two_port``)."""
    m = two_port.noutputs // 4 if m is None else m
    out = []
    for eps in (1e-6, 1e-3):
        z = z0 * (1.0 + eps) if abs(z0) > 0 else eps
        try:
            h = _hybrid_at(two_port, z, m) if hybrid_at is None else hybrid_at(z)
        except Exception:   # Y11 singular there: h11 infinite
            return True
        out.append(max(np.linalg.norm(h[:m, :m], 2), np.linalg.norm(h[m:, m:], 2)))
    return bool(out[0] > 10.0 * out[1])


def unstable_port_poles(two_port, m: int | None = None) -> np.ndarray:
    """The poles of ``h11``, ``h22`` on or outside the unit circle that ``H`` shows."""
    z = port_poles(two_port, m)
    cand = z[np.abs(z) >= 1.0 - UNIT_CIRCLE_TOL]
    return np.array([c for c in cand if is_pole(two_port, c, m)], dtype=complex)


def precondition_holds(two_port, m: int | None = None) -> bool:
    """Whether ``h11`` and ``h22`` have no pole on or outside the unit circle."""
    return unstable_port_poles(two_port, m).size == 0


def sparse_unstable_port_poles(delayed, m: int | None = None, k0: int = 6) -> np.ndarray:
    """:func:`unstable_port_poles` of a large two-port with delays (a
    :class:`~.delayed.DelayedLTI`, the ports open) without its dense pencil.

    The channel ``f_h -> v_m`` has no feedthrough (``v_m`` is read from the plant's state at
    the tick) and relative degree one (``C_v B_h``, the velocity a force held over one tick
    gives, is invertible), so its invariant zeros are the eigenvalues of the zero dynamics
    ``P A``, ``P = I - B_h (C_v B_h)^-1 C_v`` (the output held at zero by
    ``f_h = -(C_v B_h)^-1 C_v A x``), apart from ``m`` eigenvalues at 0 that ``P`` adds. ARPACK
    finds those of largest magnitude on the sparse companion matrix (``k0`` of them, doubled
    until the smallest found is inside the unit circle); the candidates on or outside it are
    kept if ``H``, evaluated with the delays as ``z^-d`` at that ``z``, shows them
    (:func:`is_pole`).

    Raises
    ------
    ParameterError
        ``v_m`` has a feedthrough from ``f_h`` or ``C_v B_h`` is singular (no such model is
        built by :func:`~.delay_free.delayed_loop`).
    """
    import scipy.sparse.linalg as spla

    from ..errors import ParameterError
    from .delayed import largest_eigenvalues
    from .hybrid import hybrid_from_admittance

    A, B, C, D = delayed.companion()
    m = delayed.n_y // 4 if m is None else m
    Bh = B[:, :m].toarray()
    Cv = C[2 * m:3 * m]
    if abs(D[2 * m:3 * m, :m]).max() > 0:
        raise ParameterError("two_port: v_m has a feedthrough from f_h; expected none")
    CB = np.asarray(Cv @ Bh)
    if np.linalg.cond(CB) > 1e12:
        raise ParameterError("two_port: C_v B_h is singular; expected relative degree one")
    K = np.linalg.inv(CB)
    n = A.shape[0]

    def zero_dynamics(x):
        ax = A @ x
        return ax - Bh @ (K @ (Cv @ ax))

    op = spla.LinearOperator((n, n), matvec=zero_dynamics, dtype=float)
    k = k0
    while True:
        z = largest_eigenvalues(op, min(k, n - 3), "sparse")
        if np.min(np.abs(z)) < 1.0 - UNIT_CIRCLE_TOL or k >= n - 3:
            break
        k *= 2
    cand = z[np.abs(z) >= 1.0 - UNIT_CIRCLE_TOL]

    def hybrid_at(zc):
        Y = delayed.response(np.array([zc]))[:, 2 * m:4 * m, :]
        return hybrid_from_admittance(Y)[0]

    return np.array([c for c in cand if is_pole(delayed.free, c, m, hybrid_at)],
                    dtype=complex)
