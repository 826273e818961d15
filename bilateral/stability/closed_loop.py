"""The ideal closed loop of Section IV: eqs. (5) and (6) with the paper's operator and
environment, as a linear system, and the quadratic forms of its storage function.

Section IV analyses the loop in which the master obeys its target impedance exactly
(eq. 5 with ``eta = 0``) and the slave sits on its sliding surface (``S = 0``, so eq. 6 holds)::

    M_dm xdd_m + B_dm xd_m + K_dm (x_m - x_s) = f_h - f_e
    M_ds edd_s + B_ds ed_s + K_ds e_s         = -f_e
    f_h = alpha_0(t) - alpha_m r_m,   f_e = alpha_s r_s,   r = xd + lambda x

With ``x_bar = (x_m, x_s, xd_m, xd_s)`` (shape (12,), units [m, m, rad] and their rates) this
is the linear system ``x_bar_dot = A x_bar + B alpha_0(t)``.

The state part of the paper's storage function (``theta_tilde`` term left out, see
:mod:`bilateral.stability.storage`) is ``V_x = x_bar^T P_V x_bar``, and along the ideal loop
its derivative is exactly::

    V_x_dot = 2 alpha_0^T r_m - x_bar^T Q x_bar,       r_m = C_r x_bar

when ``lambda`` commutes with ``M_dm, B_dm, M_ds, B_ds, K_ds`` (the derivation needs it; with a
scalar ``lambda`` it always holds). ``docs/paper-notes.md`` derives ``P_V`` and ``Q``;
``tests/stability/test_closed_loop.py`` checks ``A^T P_V + P_V A = -Q`` and ``P_V B = C_r^T``.
"""

from __future__ import annotations

import numpy as np

N_STATE = 12
"""Length of ``x_bar = (x_m, x_s, xd_m, xd_s)``."""

_I = np.eye(3)
_Z = np.zeros((3, 3))
S_XM = np.hstack([_I, _Z, _Z, _Z])
S_XS = np.hstack([_Z, _I, _Z, _Z])
S_VM = np.hstack([_Z, _Z, _I, _Z])
S_VS = np.hstack([_Z, _Z, _Z, _I])
S_E = S_XS - S_XM
S_ED = S_VS - S_VM


def sym(a: np.ndarray) -> np.ndarray:
    """Symmetric part ``(a + a^T) / 2`` of a square matrix."""
    return 0.5 * (a + a.T)


def _form(s1, m, s2):
    """``s1^T m s2 + (s1^T m s2)^T``: the symmetric matrix of ``2 (s1 z)^T m (s2 z)``."""
    a = s1.T @ m @ s2
    return a + a.T


def r_m_matrix(g) -> np.ndarray:
    """``C_r`` with ``r_m = xd_m + lambda x_m = C_r x_bar``, shape (3, 12)."""
    return S_VM + g.lam @ S_XM


def storage_matrix(g) -> np.ndarray:
    """``P_V`` with ``V_x = x_bar^T P_V x_bar``, shape (12, 12), symmetric.

    ``V_x = r_m^T M_dm r_m + r_e^T M_ds r_e + e_s^T (K_ds + lambda D_s) e_s
    + x_m^T lambda (2 alpha_m + D_m) x_m + 2 alpha_s x_s^T lambda x_s`` with
    ``D = B_d - lambda M_d`` and ``r_e = ed_s + lambda e_s``. This is the paper's ``V`` with
    ``M_de = M_ds`` and ``k lambda + 2 lambda (B_ds - lambda M_ds)`` (the print's
    ``k lambda + 2 (B_ds - lambda M_ds)`` agrees for ``lambda = 1``).
    """
    lam = g.lam
    s_rm = S_VM + lam @ S_XM
    s_re = S_ED + lam @ S_E
    w_e = g.K_ds + sym(lam @ g.D_s)
    w_m = sym(lam @ (2.0 * g.alpha_m * _I + g.D_m))
    p = (0.5 * _form(s_rm, g.M_dm, s_rm) + 0.5 * _form(s_re, g.M_ds, s_re)
         + 0.5 * _form(S_E, w_e, S_E) + 0.5 * _form(S_XM, w_m, S_XM)
         + g.alpha_s * _form(S_XS, lam, S_XS))
    return sym(p)


def dissipation_matrix(g) -> np.ndarray:
    """``Q`` with ``V_x_dot = 2 alpha_0^T r_m - x_bar^T Q x_bar`` on the ideal loop, (12, 12).

    ``x_bar^T Q x_bar = 2 alpha_m (|xd_m|^2 + |lambda x_m|^2) + 2 alpha_s (|xd_s|^2 +
    |lambda x_s|^2) + 2 xd_m^T D_m xd_m + 2 ed_s^T D_s ed_s + 2 e_s^T lambda K_ds e_s
    - 2 xd_m^T K_dm e_s - 2 x_m^T lambda K_dm e_s`` (no Young's inequality applied).
    """
    lam = g.lam
    lam2 = lam @ lam
    q = (g.alpha_m * (_form(S_VM, _I, S_VM) + _form(S_XM, lam2, S_XM))
         + g.alpha_s * (_form(S_VS, _I, S_VS) + _form(S_XS, lam2, S_XS))
         + _form(S_VM, g.D_m, S_VM) + _form(S_ED, g.D_s, S_ED)
         + _form(S_E, sym(lam @ g.K_ds), S_E)
         - _form(S_VM, g.K_dm, S_E) - _form(S_XM, lam @ g.K_dm, S_E))
    return sym(q)


def state_matrices(g) -> tuple[np.ndarray, np.ndarray]:
    """``(A, B)`` of the ideal loop ``x_bar_dot = A x_bar + B alpha_0``, shapes (12, 12), (12, 3).

    ``A`` [1/s, 1/s^2 blocks]; ``B`` [1/kg]: ``alpha_0`` [N] drives ``xdd_m`` and ``xdd_s``
    equally through ``M_dm^-1``.
    """
    lam = g.lam
    mdi = np.linalg.inv(g.M_dm)
    msi = np.linalg.inv(g.M_ds)
    f_h = -g.alpha_m * (S_VM + lam @ S_XM)          # f_h without alpha_0
    f_e = g.alpha_s * (S_VS + lam @ S_XS)
    acc_m = mdi @ (f_h - f_e - g.B_dm @ S_VM - g.K_dm @ (S_XM - S_XS))
    acc_e = -msi @ (f_e + g.B_ds @ S_ED + g.K_ds @ S_E)
    a = np.vstack([S_VM, S_VS, acc_m, acc_m + acc_e])
    b = np.vstack([_Z, _Z, mdi, mdi])
    return a, b


def output_matrices(g) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``name -> (C, D)`` with ``y = C x_bar + D alpha_0`` for the signals of the ideal loop.

    Names: ``x_m, x_s, v_m, v_s, e`` (``e_s``) and ``a_m`` (the master's commanded acceleration,
    ``= xdd_m`` on the ideal loop), ``u0`` (the slave's command before switching,
    ``a_m - M_ds^-1 (B_ds ed_s + K_ds e_s + f_e)``, ``= xdd_s`` on the ideal loop).
    Each ``C`` has shape (3, 12) and ``D`` shape (3, 3).
    """
    a, b = state_matrices(g)
    return {
        "x_m": (S_XM, _Z), "x_s": (S_XS, _Z), "v_m": (S_VM, _Z), "v_s": (S_VS, _Z),
        "e": (S_E, _Z), "a_m": (a[6:9], b[6:9]), "u0": (a[9:12], b[9:12]),
        "x_bar": (np.eye(N_STATE), np.zeros((N_STATE, 3))),
    }


def slowest_rate(g) -> float:
    """Decay rate of the slowest mode of the ideal loop, ``min -Re eig(A)`` [1/s].

    Negative or zero when the ideal loop is not asymptotically stable.
    """
    a, _ = state_matrices(g)
    return float(np.min(-np.linalg.eigvals(a).real))


def _alpha0_arrays(amplitude, frequency, phase, bias):
    return tuple(np.broadcast_to(np.asarray(v, dtype=float), (3,)).copy()
                 for v in (amplitude, frequency, phase, bias))


def steady_state_peaks(g, amplitude=1.0, frequency=1.0, phase=0.0, bias=0.0,
                       names=None) -> dict:
    """Steady-state peaks of the ideal loop's signals under ``alpha_0 = A sin(w t + p) + b``.

    Parameters
    ----------
    g : StabilityGains
        Gains and interaction parameters.
    amplitude, frequency, phase, bias : float or array-like, shape (3,)
        ``alpha_0`` per task axis [N], [rad/s], [rad], [N].
    names : iterable of str, optional
        Which signals of :func:`output_matrices` (default all).

    Returns
    -------
    dict
        For every name: ``name`` -> per-component peak, ndarray shape (3,) (shape (12,) for
        ``x_bar``), and ``name + "_norm"`` -> the peak of the Euclidean norm (float). Exact
        when every axis has the same frequency; otherwise the sum of the per-frequency peaks
        (an upper bound). ``inf`` when ``A`` is not Hurwitz.
    """
    amp, freq, ph, bias_ = _alpha0_arrays(amplitude, frequency, phase, bias)
    a, b = state_matrices(g)
    outputs = output_matrices(g)
    if names is not None:
        outputs = {k: outputs[k] for k in names}
    out = {}
    if np.max(np.linalg.eigvals(a).real) >= 0:
        for name, (c, _) in outputs.items():
            out[name] = np.full(c.shape[0], np.inf)
            out[name + "_norm"] = np.inf
        return out
    static_state = np.linalg.solve(-a, b) @ bias_
    phasors = []
    for w in np.unique(freq):
        axes = freq == w
        resp = np.linalg.solve(1j * w * np.eye(N_STATE) - a, b[:, axes])
        drive = amp[axes] * np.exp(1j * ph[axes])
        phasors.append((resp @ drive, axes, drive))
    for name, (c, d) in outputs.items():
        static = c @ static_state + d @ bias_
        comp = np.abs(static)
        norm = float(np.linalg.norm(static))
        for state, axes, drive in phasors:
            phasor = c @ state + d[:, axes] @ drive
            comp = comp + np.abs(phasor)
            gram = np.stack([phasor.real, phasor.imag])
            norm += float(np.sqrt(max(np.linalg.eigvalsh(gram @ gram.T).max(), 0.0)))
        out[name] = comp
        out[name + "_norm"] = norm
    return out


def ideal_response(g, z0, duration, dt=1e-2, amplitude=1.0, frequency=1.0, phase=0.0,
                   bias=0.0) -> tuple[np.ndarray, dict]:
    """Trajectory of the ideal loop from ``x_bar(0) = z0`` under ``alpha_0(t)``.

    The state transition over each step of ``dt`` [s] is exact (matrix exponential) with
    ``alpha_0`` held at its mid-step value, so the error against the continuous loop is second
    order in ``dt``.

    Returns
    -------
    t : ndarray, shape (n,)
        Times [s].
    signals : dict
        ``name -> ndarray, shape (n, 3)`` (``(n, 12)`` for ``x_bar``) for every name of
        :func:`output_matrices`.
    """
    from scipy.linalg import expm

    amp, freq, ph, bias_ = _alpha0_arrays(amplitude, frequency, phase, bias)
    a, b = state_matrices(g)
    n = int(np.ceil(duration / dt)) + 1
    t = np.arange(n) * dt
    aug = np.zeros((N_STATE + 3, N_STATE + 3))
    aug[:N_STATE, :N_STATE] = a * dt
    aug[:N_STATE, N_STATE:] = b * dt
    e = expm(aug)
    phi, gam = e[:N_STATE, :N_STATE], e[:N_STATE, N_STATE:]
    # alpha_0 at the midpoint of each step: second-order accurate in dt for smooth alpha_0
    tm = t + 0.5 * dt
    alpha = amp * np.sin(np.outer(tm, freq) + ph) + bias_
    z = np.empty((n, N_STATE))
    z[0] = np.asarray(z0, dtype=float)
    alpha_t = amp * np.sin(np.outer(t, freq) + ph) + bias_
    with np.errstate(over="ignore", invalid="ignore"):  # an unstable loop overflows: callers
        for k in range(n - 1):                          # check the result is finite
            z[k + 1] = phi @ z[k] + gam @ alpha[k]
        signals = {name: z @ c.T + alpha_t @ d.T for name, (c, d) in output_matrices(g).items()}
    return t, signals
