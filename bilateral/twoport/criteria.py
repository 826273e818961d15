"""Absolute stability of a two-port from its hybrid matrix, frequency by frequency.

A two-port is *absolutely stable* when it stays stable coupled to every passive operator and
every passive environment. Two tests, both on ``H(jw)`` (:mod:`.hybrid` for the conventions):

**Llewellyn (1952), one axis.** With its port immittances ``h11``, ``h22`` free of poles in the
right half plane (checked separately, on the state-space model), the axis is absolutely stable
iff at every frequency ``Re h11 >= 0``, ``Re h22 >= 0`` and::

    eta = (2 Re h11 Re h22 - Re(h12 h21)) / |h12 h21|  >=  1

(:func:`llewellyn`, applied to the diagonal entries of each axis: exact only when the axes do
not couple, which is why the multi-axis test below exists).

**Several axes at once (m-DOF).** Terminating the slave port by any passive ``Z_e`` leaves the
operator a passive ``Z_t`` iff, for every ``(v_h, f_e)``,
``Re(v_h^* f_h) >= 0`` whenever ``Re(v_e^* f_e) >= 0``. By the S-procedure (lossless for one
constraint on complex vectors) that holds iff some ``sigma > 0`` makes::

    Q(sigma) = [[ He(h11)                      , (h12 / sigma + sigma h21^*) / 2 ],
                [ (h12 / sigma + sigma h21^*)^* / 2 , He(h22)                     ]]

positive semidefinite, ``He(X) = (X + X^*) / 2``. :func:`multiport_margin` returns
``max_sigma lambda_min(Q(sigma))`` after scaling the ports to one unit (``>= 0``: holds). For
``m = 1`` minimising over ``sigma`` gives back Llewellyn's inequality exactly (tested); for
``m > 1`` it is the coupled-axes condition that Li, Tavakoli and Huang (2014) show per-axis
Llewellyn tests cannot replace. :mod:`.scattering` reaches the same condition as the
structured singular value of the scattering matrix (the form of that paper's criterion), and
``tests/twoport/test_multiport.py`` checks both on cases evaluated by hand.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.optimize import minimize_scalar

from .hybrid import blocks


class LlewellynResult(NamedTuple):
    """Llewellyn's quantities per frequency and axis, each shape (n, m)."""

    re_h11: np.ndarray
    re_h22: np.ndarray
    eta: np.ndarray
    holds: np.ndarray


def llewellyn(H: np.ndarray) -> LlewellynResult:
    """Llewellyn's conditions on the diagonal entries of every axis of ``H`` (n, 2m, 2m)."""
    h11, h12, h21, h22 = (np.diagonal(b, axis1=1, axis2=2) for b in blocks(np.asarray(H)))
    p = h12 * h21
    num = 2.0 * h11.real * h22.real - p.real
    mag = np.abs(p)
    with np.errstate(divide="ignore", invalid="ignore"):
        eta = np.where(mag > 0, num / mag, np.where(num >= 0, np.inf, -np.inf))
    # a relative tolerance of 1e-9 on the sums: ideal transparency sits exactly at eta = 1
    holds = ((h11.real >= -1e-9 * np.abs(h11)) & (h22.real >= -1e-9 * np.abs(h22))
             & (eta >= 1.0 - 1e-9))
    return LlewellynResult(h11.real, h22.real, eta, holds)


def _scaled(H: np.ndarray) -> np.ndarray:
    """``H`` with port 1 in units of ``rho`` [N s/m], ``rho = sqrt(|h11| / |h22|)`` (spectral
    norms): ``h11 / rho``, ``h22 rho``; ``h12``, ``h21`` are dimensionless already."""
    h11, h12, h21, h22 = blocks(H)
    a = np.linalg.norm(h11, 2, axis=(1, 2))
    d = np.linalg.norm(h22, 2, axis=(1, 2))
    rho = np.sqrt(np.where((a > 0) & (d > 0), a / np.where(d > 0, d, 1.0), 1.0))
    r = rho[:, None, None]
    return np.block([[h11 / r, h12], [h21, h22 * r]])


def _lambda_min(h11, h12, h21, h22, sigma):
    he11 = 0.5 * (h11 + h11.conj().T)
    he22 = 0.5 * (h22 + h22.conj().T)
    off = 0.5 * (h12 / sigma + sigma * h21.conj().T)
    Q = np.block([[he11, off], [off.conj().T, he22]])
    return np.linalg.eigvalsh(Q)[0]


def multiport_margin(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``max_sigma lambda_min(Q(sigma))`` per frequency (see the module doc), and the
    maximising ``sigma``; both shape (n,). The margin is >= 0 where the coupled-axes condition
    holds (to the search's accuracy, about 1e-9 relative)."""
    Hs = _scaled(np.asarray(H, dtype=complex))
    margin = np.empty(Hs.shape[0])
    best = np.empty(Hs.shape[0])
    grid = np.linspace(-8.0, 8.0, 65)   # log10 sigma; the optimum of m = 1 is |h12| / |h21|
    for i in range(Hs.shape[0]):
        h11, h12, h21, h22 = (b[0] for b in blocks(Hs[i:i + 1]))
        vals = [_lambda_min(h11, h12, h21, h22, 10.0 ** g) for g in grid]
        j = int(np.argmax(vals))
        lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]
        res = minimize_scalar(lambda g: -_lambda_min(h11, h12, h21, h22, 10.0 ** g),
                              bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-10})
        if -res.fun >= vals[j]:
            margin[i], best[i] = -res.fun, 10.0 ** res.x
        else:
            margin[i], best[i] = vals[j], 10.0 ** grid[j]
    return margin, best
