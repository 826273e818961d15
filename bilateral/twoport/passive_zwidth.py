"""The passivity-based Z-width of a sampled 1-DOF device (Colgate and Brown, ICRA 1994).

A device of mass ``M`` and physical damping ``b`` [N s/m] renders, at the sampling period
``T``, a virtual wall ``F(z) = -H(z) X(z)`` from its sampled position (zero-order hold on the
force). Colgate and Schenkel's condition (as Colgate and Brown use it) makes the device, seen
by the operator, passive iff for every ``theta = w T`` in ``(0, pi]``::

    b  >=  T / (2 (1 - cos theta)) Re[(1 - e^{-j theta}) H(e^{j theta})]

(:func:`required_damping` evaluates the right-hand side and its largest value over a grid of
``theta``, any ``H`` given as a function of ``z``). For the spring and damper of Colgate and
Brown, ``H(z) = K + B (1 - z^-1) / T`` (velocity by the backward difference)::

    (1 - e^{-j theta}) H  =  K (1 - e^{-j theta}) + (B / T) (1 - e^{-j theta})^2
    Re  =  (1 - cos theta) (K - 2 (B / T) cos theta)

so the right-hand side is ``K T / 2 - B cos theta``, largest ``K T / 2 + |B|`` (at
``theta = pi`` for ``B > 0``, towards ``theta -> 0`` for ``B < 0``): the wall is passive iff
``b > K T / 2 + |B|``. The stiffest passive wall of damping ``B`` is thus
``K_max = 2 (b - |B|) / T`` (none when ``|B| >= b``), which halves when the sampling rate does:
the sample rate's effect on the Z-width that the ratio of :mod:`.zwidth` does not show.
:func:`max_passive_stiffness` finds ``K_max`` numerically (bisection on the frequency-wise
test), and the tests hold it to the closed form.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError

N_THETA = 4096
"""Grid of ``theta = w T`` in ``(0, pi]`` (``pi`` included, where a positive wall damping
binds)."""


def spring_damper_wall(K: float, B: float, T: float):
    """``H(z) = K + B (1 - z^-1) / T``: a virtual spring ``K`` [N/m] and damper ``B`` [N s/m]
    on the backward-difference velocity, sampled at ``T`` [s]."""
    return lambda z: K + B * (1.0 - 1.0 / z) / T


def required_damping(wall, T: float, n: int = N_THETA) -> tuple[float, float]:
    """The device damping [N s/m] a wall ``H(z)`` needs to be passive (module doc): the largest
    right-hand side over ``theta = w T`` in ``(0, pi]``, and the ``theta`` [rad] where it is
    found (multiply by ``1 / T`` for rad/s).

    Raises
    ------
    ParameterError
        ``T`` not finite and > 0.
    """
    _check_period(T)
    theta = np.linspace(math.pi / n, math.pi, n)
    z = np.exp(1j * theta)
    # 1 - cos = 2 sin^2(theta / 2) and 1 - e^{-j theta} = 2 j sin(theta / 2) e^{-j theta / 2}:
    # no cancellation at small theta (1 - cos(pi / 4096) would lose 4e-10 to rounding)
    half = np.sin(theta / 2.0)
    diff = 2j * half * np.exp(-0.5j * theta)
    rhs = T / (4.0 * half * half) * np.real(diff * wall(z))
    j = int(np.argmax(rhs))
    return float(rhs[j]), float(theta[j])


def max_passive_stiffness(b: float, T: float, B: float = 0.0) -> float:
    """The stiffest spring [N/m] a device of damping ``b`` [N s/m] renders passively at the
    period ``T`` [s] beside a wall damping ``B`` [N s/m]: bisection on ``K`` of
    :func:`required_damping` (to 1e-12 relative); 0 when even ``K = 0`` is not passive.

    Raises
    ------
    ParameterError
        ``b`` < 0 or not finite, ``T`` not finite and > 0, ``B`` not finite.
    """
    if not (math.isfinite(b) and b >= 0):
        raise ParameterError(f"damping: expected the device's damping b >= 0 [N s/m], got {b}")
    if not math.isfinite(B):
        raise ParameterError(f"wall_damping: expected a finite B [N s/m], got {B}")
    _check_period(T)

    def passive(K):
        return required_damping(spring_damper_wall(K, B, T), T)[0] <= b

    if not passive(0.0):
        return 0.0
    lo, hi = 0.0, 1.0
    while passive(hi):
        lo, hi = hi, 2.0 * hi
    for _ in range(200):   # halves the bracket: 1e-12 relative in 40 steps, or K_max = 0
        if hi - lo <= 1e-12 * hi:
            break
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if passive(mid) else (lo, mid)
    return lo


def closed_form_stiffness(b: float, T: float, B: float = 0.0) -> float:
    """``K_max = 2 (b - |B|) / T`` [N/m] (0 when ``|B| >= b``): Colgate and Brown's bound."""
    return max(0.0, 2.0 * (b - abs(B)) / T)


def uncoupled_stiffness_limit(M: float, b: float, T: float, B: float = 0.0) -> float:
    """The stiffest wall [N/m] that leaves the device alone (no operator) stable: the spectral
    radius of ``M xdd + b xd = F``, discretised exactly with the force held
    (``F_k = -K x_k - B (x_k - x_{k-1}) / T``), reaches one (Brent's method, to 1e-9 relative).

    Stability alone is weaker than passivity: for ``B = 0`` the limit exceeds
    :func:`closed_form_stiffness` by about ``b T / (6 M)`` relative (1 + 3.3e-4 for 1 kg,
    2 N s/m, 1 ms), and a damping ``B > 0`` raises it to about ``2 (b + B) / T`` while it lowers
    the passive one to ``2 (b - B) / T``.

    Raises
    ------
    ParameterError
        ``M`` <= 0, ``b`` < 0, or ``T`` not > 0.
    """
    import scipy.linalg
    from scipy.optimize import brentq

    if not (math.isfinite(M) and M > 0):
        raise ParameterError(f"mass: expected a finite value > 0 [kg], got {M}")
    if not (math.isfinite(b) and b >= 0):
        raise ParameterError(f"damping: expected the device's damping b >= 0 [N s/m], got {b}")
    _check_period(T)
    A = np.array([[0.0, 1.0], [0.0, -b / M]])
    E = scipy.linalg.expm(np.block([[A * T, np.array([[0.0], [T / M]])], [np.zeros((1, 3))]]))
    Phi, G = E[:2, :2], E[:2, 2:]

    def radius(K):
        Acl = np.zeros((3, 3))   # (x_k, v_k, x_{k-1})
        Acl[:2, :2] = Phi + G @ np.array([[-K - B / T, 0.0]])
        Acl[:2, 2:] = G * (B / T)
        Acl[2, 0] = 1.0
        return float(np.max(np.abs(np.linalg.eigvals(Acl)))) - 1.0

    # K = 0 leaves the position's mode at z = 1; the smallest K of interest, 1e-9 of the
    # passive bound, moves it inside (or the device is unstable at every K)
    lo = 1e-9 * max(closed_form_stiffness(b, T, 0.0), 1e-300)
    if b == 0.0 or radius(lo) >= 0.0:
        return 0.0
    hi = 2.0 * lo
    while radius(hi) < 0.0:
        lo, hi = hi, 2.0 * hi
    return float(brentq(radius, lo, hi, xtol=1e-12, rtol=1e-9))


def _check_period(T):
    if not (math.isfinite(T) and T > 0):
        raise ParameterError(f"dt: expected a finite sampling period > 0 [s], got {T}")


def passive_z_width(scenario, dts=None) -> list[dict]:
    """The passivity-based Z-width of a 1-DOF mass-damper scenario's master (the device) at
    each period in ``dts`` [s] (default: the scenario's ``dt``).

    The device damping ``b`` is the master's physical ``damping`` (Colgate and Brown's ``b``:
    the plant's, not a controller's). Each row gives ``K_max`` at ``B = 0`` (the Z-width's
    stiff end), and the passivity of the wall the operator meets when the slave is held
    rigidly: the position-position coupling ``K = K_p``, ``B = K_d`` (which the scenario's
    master applies to its own measured velocity, where Colgate and Brown difference the
    position: their bound for that wall, stated as such).

    Returns
    -------
    list of dict
        ``dt``, ``device_damping``, ``k_max`` (numerical), ``k_max_closed_form``,
        ``k_stable_uncoupled`` (:func:`uncoupled_stiffness_limit` with the master's true mass),
        ``wall_k``, ``wall_b``, ``wall_required_damping``, ``wall_passive``.

    Raises
    ------
    ParameterError
        The scenario's arms are not the 1-DOF mass-damper, or a ``dt`` is not > 0.
    """
    from ..robots.mass_damper import NAME, is_mass_damper
    from .onedof_scenario import pair_of

    if not is_mass_damper(scenario):
        raise ParameterError(f"passive_z_width: Colgate and Brown's bound is for the 1-DOF "
                             f"device; expected master.robot = {NAME!r}, got "
                             f"{getattr(scenario.master, 'robot', 'planar3r')!r}")
    pair = pair_of(scenario)
    b = float(scenario.master.damping)
    rows = []
    for dt in (float(scenario.simulation.dt),) if not dts else dts:
        _check_period(dt)
        need, _ = required_damping(spring_damper_wall(pair.K_p, pair.K_d, dt), dt)
        rows.append({"dt": float(dt), "device_damping": b,
                     "k_max": max_passive_stiffness(b, dt),
                     "k_max_closed_form": closed_form_stiffness(b, dt),
                     "k_stable_uncoupled": uncoupled_stiffness_limit(pair.M_m, b, dt),
                     "wall_k": pair.K_p, "wall_b": pair.K_d,
                     "wall_required_damping": need, "wall_passive": bool(b >= need)})
    return rows
