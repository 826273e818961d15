"""A discrete-time loop with pure delays, kept as a small delay-free LTI part closed through
``z^-L`` factors.

The sampled teleoperation loop is a small linear system (the plants, the controllers, the
channel's decoders: some tens of states) whose signals cross the channel with constant delays
of ``L`` ticks. Written as one state-space model, each delayed entry is a shift register of
``L`` states, and a 100 ms channel sampled at 1 kHz makes a model of thousands of dense-solved
states. Here the delays stay out of the state::

    x[k+1] = A x[k] + B_w w[k] + B_r r[k]          w: the model's inputs
    y[k]   = C_y x[k] + D_yw w[k] + D_yr r[k]      y: its outputs
    p[k]   = C_p x[k] + D_pw w[k] + D_pr r[k]      p: the signals sent into the delays
    r[k]   = p[k - L]  (entry by entry, L >= 1)    r: the signals received

and at ``z`` the response is the small complex solve (``G`` the delay-free part's transfer
matrix, ``Delta = diag(z^-L)``)::

    p = (I - G_pr Delta)^-1 G_pw w,      y = G_yw w + G_yr Delta p

(:meth:`DelayedLTI.response`), exact for any delay: no Pade approximant, no shift register.
The state-space model with the delays realised as shift registers (:meth:`DelayedLTI.companion`,
:meth:`DelayedLTI.statespace`) is built only where asked: its eigenvalues say whether the loop
is stable, which for a large model :func:`spectral_radius` finds by sparse Arnoldi iteration
(ARPACK, :func:`scipy.sparse.linalg.eigs`) on the sparse companion matrix instead of a dense
eigen-decomposition.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import ParameterError

DENSE_LIMIT = 600
"""Companion models up to this many states are decomposed densely (``numpy.linalg.eigvals``,
the same numbers as the shift-register models of :func:`~.linearise.assemble`); larger ones
by ARPACK."""


@dataclass(frozen=True)
class DelayedLTI:
    """A delay-free discrete LTI part and the delays that close it (module doc).

    Attributes
    ----------
    free : control.StateSpace
        The delay-free part, discrete time (``dt``): inputs ``w`` then ``r``, outputs ``y`` then
        ``p``, named (``r`` and ``p`` entries carry the names of the signals they delay).
    n_w, n_y : int
        Entries of ``w`` and ``y`` (the model's own inputs and outputs).
    lags : tuple of int
        The delay of each ``r`` entry [ticks], each >= 1 (``r[k] = p[k - L]``).
    """

    free: object
    n_w: int
    n_y: int
    lags: tuple

    def __post_init__(self):
        lags = np.asarray(self.lags, dtype=int)
        n_r = self.free.ninputs - self.n_w
        if lags.shape != (n_r,) or n_r != self.free.noutputs - self.n_y:
            raise ParameterError(f"lags: expected one per delayed signal ({n_r}), got "
                                 f"{lags.size}")
        if n_r and np.min(lags) < 1:
            raise ParameterError(f"lags: expected whole numbers of ticks >= 1, got "
                                 f"{int(np.min(lags))}")

    @property
    def dt(self) -> float:
        return float(self.free.dt)

    @property
    def nstates(self) -> int:
        """States of the companion model: the delay-free part's and one per tick of delay."""
        return int(self.free.nstates + np.sum(self.lags, dtype=int))

    @property
    def input_labels(self) -> list:
        return list(self.free.input_labels[:self.n_w])

    @property
    def output_labels(self) -> list:
        return list(self.free.output_labels[:self.n_y])

    def _parts(self):
        A, B, C, D = (np.asarray(m, dtype=float) for m in (self.free.A, self.free.B,
                                                           self.free.C, self.free.D))
        return A, B, C, D

    def response(self, z) -> np.ndarray:
        """The transfer matrix from ``w`` to ``y`` at complex points ``z`` (shape (n,)),
        shape (n, n_y, n_w), complex (module doc)."""
        z = np.atleast_1d(np.asarray(z, dtype=complex))
        A, B, C, D = self._parts()
        nx = A.shape[0]
        eye = np.eye(nx)
        X = np.linalg.solve(z[:, None, None] * eye[None] - A[None], B[None]) if nx else \
            np.zeros((z.size, 0, B.shape[1]))
        G = C[None] @ X + D[None]
        nw, ny = self.n_w, self.n_y
        if G.shape[2] == nw:
            return G[:, :ny, :]
        lags = np.asarray(self.lags, dtype=float)
        Delta = z[:, None] ** (-lags[None, :])          # (n, n_r)
        G_yw, G_yr = G[:, :ny, :nw], G[:, :ny, nw:]
        G_pw, G_pr = G[:, ny:, :nw], G[:, ny:, nw:]
        n_r = lags.size
        loop = np.eye(n_r)[None] - G_pr * Delta[:, None, :]
        p = np.linalg.solve(loop, G_pw)
        return G_yw + (G_yr * Delta[:, None, :]) @ p

    def __call__(self, z) -> np.ndarray:
        """:meth:`response` at ``z``, in python-control's layout ``(n_y, n_w, n)``."""
        return np.moveaxis(self.response(z), 0, -1)

    def companion(self):
        """The delays realised as shift registers: sparse ``(A, B, C, D)`` (CSR) of the
        :attr:`nstates`-state model, states ordered as the delay-free part's, then each
        delayed entry's register, oldest last."""
        A0, B, C, D = self._parts()
        nx, nw, ny = A0.shape[0], self.n_w, self.n_y
        lags = [int(v) for v in self.lags]
        starts = np.concatenate([[0], np.cumsum(lags)]).astype(int)
        n_line = int(starts[-1])
        n = nx + n_line
        oldest = nx + starts[1:] - 1            # the state holding r_e
        newest = nx + starts[:-1]               # the state that receives p_e
        S = sp.csr_matrix((np.ones(len(lags)), (np.arange(len(lags)), oldest)),
                          shape=(len(lags), n))  # r = S x_full
        Bw, Br = B[:, :nw], B[:, nw:]
        Cy, Cp = C[:ny], C[ny:]
        Dyw, Dyr, Dpw, Dpr = D[:ny, :nw], D[:ny, nw:], D[ny:, :nw], D[ny:, nw:]
        E0 = sp.hstack([sp.eye(nx, format="csr"), sp.csr_matrix((nx, n_line))], format="csr")
        top = sp.csr_matrix(A0) @ E0 + sp.csr_matrix(Br) @ S
        send = sp.csr_matrix(Cp) @ E0 + sp.csr_matrix(Dpr) @ S   # p as a function of x_full
        shift_rows, shift_cols = [], []
        for e, L in enumerate(lags):
            for i in range(1, L):
                shift_rows.append(newest[e] + i)
                shift_cols.append(newest[e] + i - 1)
        shift = sp.csr_matrix((np.ones(len(shift_rows)), (shift_rows, shift_cols)), shape=(n, n))
        place = sp.csr_matrix((np.ones(len(lags)), (newest, np.arange(len(lags)))),
                              shape=(n, len(lags)))   # p_e into its register's newest slot
        A = (sp.vstack([top, sp.csr_matrix((n_line, n))], format="csr") + shift
             + place @ send).tocsr()
        Bf = (sp.vstack([sp.csr_matrix(Bw), sp.csr_matrix((n_line, nw))]) +
              place @ sp.csr_matrix(Dpw)).tocsr()
        Cf = (sp.csr_matrix(Cy) @ E0 + sp.csr_matrix(Dyr) @ S).tocsr()
        return A, Bf, Cf, sp.csr_matrix(Dyw)

    def statespace(self, name=None):
        """The companion model as a dense python-control ``StateSpace`` (discrete, ``dt``),
        states named: built only where asked (thousands of states for a long delay)."""
        import control as ct

        A, B, C, D = (m.toarray() for m in self.companion())
        states = list(self.free.state_labels)
        r_names = list(self.free.input_labels[self.n_w:])
        for e, L in enumerate(self.lags):
            states += [f"{r_names[e]}[-{i + 1}]" for i in range(int(L))]
        return ct.ss(A, B, C, D, self.dt, inputs=self.input_labels,
                     outputs=self.output_labels, states=states,
                     name=name or self.free.name)


def spectral_radius(A, method: str = "auto") -> float:
    """Largest eigenvalue magnitude of a square matrix ``A`` (dense or sparse).

    ``method``: ``"dense"`` (``numpy.linalg.eigvals``), ``"sparse"`` (ARPACK: the few
    eigenvalues of largest magnitude, machine tolerance) or ``"auto"`` (dense up to
    :data:`DENSE_LIMIT` states).

    Raises
    ------
    ParameterError
        An unknown ``method``.
    """
    eig = largest_eigenvalues(A, 1, method)
    return float(np.max(np.abs(eig))) if eig.size else 0.0


def largest_eigenvalues(A, k: int, method: str = "auto") -> np.ndarray:
    """The ``k`` eigenvalues of largest magnitude (all of them with ``"dense"``), complex.

    ``A`` is a matrix or, with ``"sparse"``, a ``scipy.sparse.linalg.LinearOperator``. The
    Arnoldi iteration asks for at least 20 eigenvalues with a Krylov space of at least 100
    vectors, to machine tolerance: a delay line's eigenvalues crowd near the unit circle, and
    asking for one alone with 40 vectors did not converge in 5,000 restarts on ``wave-link``
    (20 with 100 vectors: 1.8 s, the spectral radius to 1e-13 of the dense one). If it does not
    converge, the dense decomposition is used instead (so the answer is the eigenvalues, only
    slower).
    """
    if method not in ("auto", "dense", "sparse"):
        raise ParameterError(f"method: expected 'auto', 'dense' or 'sparse', got {method!r}")
    n = A.shape[0]
    if method == "auto":
        method = "dense" if n <= DENSE_LIMIT else "sparse"
    kk = max(k, 20)
    if method == "sparse" and n > kk + 2:
        try:
            ncv = min(n, max(100, 2 * kk + 1))
            z = spla.eigs(A, k=kk, which="LM", ncv=ncv, tol=0.0, maxiter=5000,
                          return_eigenvectors=False)
            return z[np.argsort(-np.abs(z))][:k]
        except spla.ArpackNoConvergence:
            pass
    dense = A.toarray() if sp.issparse(A) else (
        A @ np.eye(n) if isinstance(A, spla.LinearOperator) else np.asarray(A))
    return np.linalg.eigvals(dense)
