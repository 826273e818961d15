"""Compiled rigid-body kernels of a serial chain: kinematics, RNEA, CRBA, forward dynamics.

Every kernel takes the chain as a :class:`ChainArrays` (a NamedTuple of float64 and int64
arrays, so numba compiles one specialisation for every chain) and a preallocated
:class:`ChainWork`, writes its result into a caller-owned array and allocates nothing.

Frames and conventions (R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008,
chapters 2, 5 and 6):

- Link ``i`` (``i = 0 .. n-1``) carries joint ``i`` at the origin of its frame. At ``q_i = 0``
  the frame of link ``i`` sits at ``ppos[i]`` in the frame of link ``i - 1`` (of the base for
  ``i = 0``), rotated by ``prot[i]`` (columns: the link's axes in the parent's coordinates).
- A revolute joint turns link ``i`` by ``q_i`` [rad] about ``axis[i]`` (a unit vector in link
  ``i``'s frame); a prismatic joint moves it by ``q_i`` [m] along ``axis[i]``.
- Spatial quantities are pairs of 3-vectors in link coordinates: motion ``(w, v)`` (angular
  velocity, velocity of the point at the link origin), force ``(n, f)`` (moment about the link
  origin, force). Link inertias are stored as mass ``m``, first moment ``h = m c`` and rotational
  inertia ``ibar`` about the link origin, all in link coordinates.
- Gravity enters as a base acceleration ``-gravity`` (Featherstone's trick), so ``rnea`` at
  ``qd = qdd = 0`` returns the gravity torques.
- ``armature[i]`` [kg m^2 or kg] adds to ``M_ii`` (rotor inertia); ``damping[i]`` [N m s/rad or
  N s/m] is a viscous joint friction ``-damping qd`` that only :func:`forward_dynamics_into`
  applies (as MuJoCo does); inverse dynamics and the bias forces are those of the rigid bodies
  plus armature.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .jit import kernel

REVOLUTE = 0
PRISMATIC = 1


class ChainArrays(NamedTuple):
    """A serial chain as arrays, the form every kernel takes (built by ``ChainModel.arrays``).

    Attributes
    ----------
    jtype : ndarray of int64, shape (n,)
        ``REVOLUTE`` (0) or ``PRISMATIC`` (1).
    axis : ndarray, shape (n, 3)
        Joint axis, unit, in the link's frame.
    prot : ndarray, shape (n, 3, 3)
        Rotation of link ``i``'s frame in its parent's frame at ``q_i = 0``.
    ppos : ndarray, shape (n, 3)
        Origin of link ``i``'s frame in its parent's frame at ``q_i = 0`` [m].
    mass : ndarray, shape (n,)
        Link masses [kg].
    h : ndarray, shape (n, 3)
        First moments ``m c`` in the link's frame [kg m].
    ibar : ndarray, shape (n, 3, 3)
        Rotational inertia about the link's origin, link axes [kg m^2].
    armature : ndarray, shape (n,)
        Rotor inertia added to ``M_ii`` [kg m^2] (revolute) or [kg] (prismatic).
    damping : ndarray, shape (n,)
        Viscous joint damping [N m s/rad] or [N s/m].
    tool_rot : ndarray, shape (3, 3)
        Rotation of the tool frame in the last link's frame.
    tool_pos : ndarray, shape (3,)
        Origin of the tool frame in the last link's frame [m].
    gravity : ndarray, shape (3,)
        Gravity in the base frame [m/s^2] (zeros without gravity).
    """

    jtype: np.ndarray
    axis: np.ndarray
    prot: np.ndarray
    ppos: np.ndarray
    mass: np.ndarray
    h: np.ndarray
    ibar: np.ndarray
    armature: np.ndarray
    damping: np.ndarray
    tool_rot: np.ndarray
    tool_pos: np.ndarray
    gravity: np.ndarray


class ChainWork(NamedTuple):
    """Scratch arrays of one chain's kernels (see :func:`make_work`); never shared by threads."""

    E: np.ndarray  # (n, 3, 3) parent -> link rotation (transpose of the link's rotation)
    r: np.ndarray  # (n, 3) link origin in parent coordinates [m]
    w: np.ndarray  # (n, 3) angular velocity [rad/s], link coordinates
    v: np.ndarray  # (n, 3) velocity of the link origin [m/s]
    aw: np.ndarray  # (n, 3) spatial acceleration, angular part
    av: np.ndarray  # (n, 3) spatial acceleration, linear part
    fn: np.ndarray  # (n, 3) moment about the link origin
    ff: np.ndarray  # (n, 3) force
    cm: np.ndarray  # (n,) composite mass
    ch: np.ndarray  # (n, 3) composite first moment
    cI: np.ndarray  # (n, 3, 3) composite rotational inertia
    Rw: np.ndarray  # (n, 3, 3) link rotation in the base frame
    pw: np.ndarray  # (n, 3) link origin in the base frame
    M: np.ndarray  # (n, n) mass matrix
    L: np.ndarray  # (n, n) Cholesky factor
    b: np.ndarray  # (n,) bias forces
    y: np.ndarray  # (n,) solve scratch
    zero: np.ndarray  # (n,) zeros
    F: np.ndarray  # (6, 10) regressor columns being moved down the chain
    Y: np.ndarray  # (n, 10 n) full regressor (for the base regressor)
    IA: np.ndarray  # (n, 6, 6) articulated inertias (ABA, .aba)
    pA: np.ndarray  # (n, 6) articulated bias forces
    U: np.ndarray  # (n, 6) I^A S
    cA: np.ndarray  # (n, 6) velocity-product accelerations
    DA: np.ndarray  # (n,) S^T I^A S + armature
    uA: np.ndarray  # (n,) tau - damping qd - S^T p^A
    SA: np.ndarray  # (6, n) joints' motion subspaces in base coordinates


def make_work(n: int) -> ChainWork:
    """Scratch arrays for a chain of ``n`` joints."""
    return ChainWork(
        np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)),
        np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)),
        np.zeros(n), np.zeros((n, 3)), np.zeros((n, 3, 3)), np.zeros((n, 3, 3)),
        np.zeros((n, 3)), np.zeros((n, n)), np.zeros((n, n)), np.zeros(n), np.zeros(n),
        np.zeros(n), np.zeros((6, 10)), np.zeros((n, 10 * n)),
        np.zeros((n, 6, 6)), np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6)), np.zeros(n),
        np.zeros(n), np.zeros((6, n)),
    )


# ------------------------------------------------------------------------ small pieces


@kernel(inline="always")
def _cross(ax, ay, az, bx, by, bz):
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@kernel(inline="always")
def _world_axis(work, ch, i):
    """Joint ``i``'s axis in the base frame (needs ``link_frames_into``)."""
    R, u = work.Rw, ch.axis
    return (R[i, 0, 0] * u[i, 0] + R[i, 0, 1] * u[i, 1] + R[i, 0, 2] * u[i, 2],
            R[i, 1, 0] * u[i, 0] + R[i, 1, 1] * u[i, 1] + R[i, 1, 2] * u[i, 2],
            R[i, 2, 0] * u[i, 0] + R[i, 2, 1] * u[i, 1] + R[i, 2, 2] * u[i, 2])


@kernel(inline="always")
def _tool_point(work, ch, m, a):
    """Component ``a`` of the tool origin in the base frame (needs ``link_frames_into``)."""
    R, t = work.Rw, ch.tool_pos
    return work.pw[m, a] + R[m, a, 0] * t[0] + R[m, a, 1] * t[1] + R[m, a, 2] * t[2]


@kernel(inline="always")
def joint_transforms_into(q, ch, work):
    """Parent-to-link rotations ``E`` and link origins ``r`` (parent coordinates) at ``q``."""
    E, r = work.E, work.r
    for i in range(q.shape[0]):
        if ch.jtype[i] == REVOLUTE:
            ux, uy, uz = ch.axis[i, 0], ch.axis[i, 1], ch.axis[i, 2]
            c, s = math.cos(q[i]), math.sin(q[i])
            t = 1.0 - c
            if ux == 0.0 and uy == 0.0 and uz == 1.0:
                # the axis is the joint frame's z (every DH joint): Rj = Rz(q), the terms of
                # the general form below that are zero left out (the same numbers)
                j22 = c + t
                for a in range(3):
                    pa0, pa1, pa2 = ch.prot[i, a, 0], ch.prot[i, a, 1], ch.prot[i, a, 2]
                    E[i, 0, a] = pa0 * c + pa1 * s
                    E[i, 1, a] = pa0 * -s + pa1 * c
                    E[i, 2, a] = pa2 * j22
                    r[i, a] = ch.ppos[i, a]
                continue
            # Rodrigues: Rj = c I + s [u]x + t u u^T ; R = P Rj ; E = R^T
            j00, j01, j02 = c + t * ux * ux, t * ux * uy - s * uz, t * ux * uz + s * uy
            j10, j11, j12 = t * ux * uy + s * uz, c + t * uy * uy, t * uy * uz - s * ux
            j20, j21, j22 = t * ux * uz - s * uy, t * uy * uz + s * ux, c + t * uz * uz
            for a in range(3):
                pa0, pa1, pa2 = ch.prot[i, a, 0], ch.prot[i, a, 1], ch.prot[i, a, 2]
                E[i, 0, a] = pa0 * j00 + pa1 * j10 + pa2 * j20
                E[i, 1, a] = pa0 * j01 + pa1 * j11 + pa2 * j21
                E[i, 2, a] = pa0 * j02 + pa1 * j12 + pa2 * j22
                r[i, a] = ch.ppos[i, a]
        else:
            for a in range(3):
                for b in range(3):
                    E[i, b, a] = ch.prot[i, a, b]
                P, u = ch.prot, ch.axis
                r[i, a] = ch.ppos[i, a] + q[i] * (P[i, a, 0] * u[i, 0] + P[i, a, 1] * u[i, 1]
                                                  + P[i, a, 2] * u[i, 2])


@kernel(inline="always")
def _forward_pass(q, qd, qdd, ch, work, with_gravity, transforms=True):
    """Velocities and spatial accelerations of every link (RNEA's outward pass).

    ``transforms=False``: ``work.E``, ``work.r`` already hold the transforms at ``q``.
    """
    n = q.shape[0]
    if transforms:
        joint_transforms_into(q, ch, work)
    E, r, w, v, aw, av = work.E, work.r, work.w, work.v, work.aw, work.av
    gx = -ch.gravity[0] if with_gravity else 0.0
    gy = -ch.gravity[1] if with_gravity else 0.0
    gz = -ch.gravity[2] if with_gravity else 0.0
    pw0 = pw1 = pw2 = 0.0
    pv0 = pv1 = pv2 = 0.0
    pa0 = pa1 = pa2 = 0.0
    pb0, pb1, pb2 = gx, gy, gz
    for i in range(n):
        # moved to link i: w = E w_p ; v = E (v_p + w_p x r) ; same for the accelerations
        cx, cy, cz = _cross(pw0, pw1, pw2, r[i, 0], r[i, 1], r[i, 2])
        tv0, tv1, tv2 = pv0 + cx, pv1 + cy, pv2 + cz
        cx, cy, cz = _cross(pa0, pa1, pa2, r[i, 0], r[i, 1], r[i, 2])
        tb0, tb1, tb2 = pb0 + cx, pb1 + cy, pb2 + cz
        for a in range(3):
            w[i, a] = E[i, a, 0] * pw0 + E[i, a, 1] * pw1 + E[i, a, 2] * pw2
            v[i, a] = E[i, a, 0] * tv0 + E[i, a, 1] * tv1 + E[i, a, 2] * tv2
            aw[i, a] = E[i, a, 0] * pa0 + E[i, a, 1] * pa1 + E[i, a, 2] * pa2
            av[i, a] = E[i, a, 0] * tb0 + E[i, a, 1] * tb1 + E[i, a, 2] * tb2
        sx, sy, sz = ch.axis[i, 0], ch.axis[i, 1], ch.axis[i, 2]
        if ch.jtype[i] == REVOLUTE:
            w[i, 0] += sx * qd[i]
            w[i, 1] += sy * qd[i]
            w[i, 2] += sz * qd[i]
            # A = X A_p + S qdd + V x S qd ; (w, v) x (s qd, 0) = (w x s qd, v x s qd)
            c0, c1, c2 = _cross(w[i, 0], w[i, 1], w[i, 2], sx * qd[i], sy * qd[i], sz * qd[i])
            d0, d1, d2 = _cross(v[i, 0], v[i, 1], v[i, 2], sx * qd[i], sy * qd[i], sz * qd[i])
            aw[i, 0] += sx * qdd[i] + c0
            aw[i, 1] += sy * qdd[i] + c1
            aw[i, 2] += sz * qdd[i] + c2
            av[i, 0] += d0
            av[i, 1] += d1
            av[i, 2] += d2
        else:
            v[i, 0] += sx * qd[i]
            v[i, 1] += sy * qd[i]
            v[i, 2] += sz * qd[i]
            # (w, v) x (0, s qd) = (0, w x s qd)
            d0, d1, d2 = _cross(w[i, 0], w[i, 1], w[i, 2], sx * qd[i], sy * qd[i], sz * qd[i])
            av[i, 0] += sx * qdd[i] + d0
            av[i, 1] += sy * qdd[i] + d1
            av[i, 2] += sz * qdd[i] + d2
        pw0, pw1, pw2 = w[i, 0], w[i, 1], w[i, 2]
        pv0, pv1, pv2 = v[i, 0], v[i, 1], v[i, 2]
        pa0, pa1, pa2 = aw[i, 0], aw[i, 1], aw[i, 2]
        pb0, pb1, pb2 = av[i, 0], av[i, 1], av[i, 2]


@kernel(inline="always")
def _rnea_core(q, qd, qdd, ch, work, with_gravity, out, transforms=True):
    n = q.shape[0]
    _forward_pass(q, qd, qdd, ch, work, with_gravity, transforms)
    w, v, aw, av, fn, ff = work.w, work.v, work.aw, work.av, work.fn, work.ff
    B = ch.ibar
    for i in range(n):
        m = ch.mass[i]
        hx, hy, hz = ch.h[i, 0], ch.h[i, 1], ch.h[i, 2]
        # I A = (ibar a_w + h x a_v, m a_v - h x a_w)
        c0, c1, c2 = _cross(hx, hy, hz, av[i, 0], av[i, 1], av[i, 2])
        d0, d1, d2 = _cross(hx, hy, hz, aw[i, 0], aw[i, 1], aw[i, 2])
        n0 = B[i, 0, 0] * aw[i, 0] + B[i, 0, 1] * aw[i, 1] + B[i, 0, 2] * aw[i, 2] + c0
        n1 = B[i, 1, 0] * aw[i, 0] + B[i, 1, 1] * aw[i, 1] + B[i, 1, 2] * aw[i, 2] + c1
        n2 = B[i, 2, 0] * aw[i, 0] + B[i, 2, 1] * aw[i, 1] + B[i, 2, 2] * aw[i, 2] + c2
        f0, f1, f2 = m * av[i, 0] - d0, m * av[i, 1] - d1, m * av[i, 2] - d2
        # momentum I V = (k, p) ; V x* I V = (w x k + v x p, w x p)
        c0, c1, c2 = _cross(hx, hy, hz, v[i, 0], v[i, 1], v[i, 2])
        d0, d1, d2 = _cross(hx, hy, hz, w[i, 0], w[i, 1], w[i, 2])
        k0 = B[i, 0, 0] * w[i, 0] + B[i, 0, 1] * w[i, 1] + B[i, 0, 2] * w[i, 2] + c0
        k1 = B[i, 1, 0] * w[i, 0] + B[i, 1, 1] * w[i, 1] + B[i, 1, 2] * w[i, 2] + c1
        k2 = B[i, 2, 0] * w[i, 0] + B[i, 2, 1] * w[i, 1] + B[i, 2, 2] * w[i, 2] + c2
        p0, p1, p2 = m * v[i, 0] - d0, m * v[i, 1] - d1, m * v[i, 2] - d2
        a0, a1, a2 = _cross(w[i, 0], w[i, 1], w[i, 2], k0, k1, k2)
        b0, b1, b2 = _cross(v[i, 0], v[i, 1], v[i, 2], p0, p1, p2)
        e0, e1, e2 = _cross(w[i, 0], w[i, 1], w[i, 2], p0, p1, p2)
        fn[i, 0], fn[i, 1], fn[i, 2] = n0 + a0 + b0, n1 + a1 + b1, n2 + a2 + b2
        ff[i, 0], ff[i, 1], ff[i, 2] = f0 + e0, f1 + e1, f2 + e2
    E, r = work.E, work.r
    for i in range(n - 1, -1, -1):
        if ch.jtype[i] == REVOLUTE:
            t = ch.axis[i, 0] * fn[i, 0] + ch.axis[i, 1] * fn[i, 1] + ch.axis[i, 2] * fn[i, 2]
        else:
            t = ch.axis[i, 0] * ff[i, 0] + ch.axis[i, 1] * ff[i, 1] + ch.axis[i, 2] * ff[i, 2]
        out[i] = t + ch.armature[i] * qdd[i]
        if i > 0:
            # to the parent: n_p += E^T n + r x (E^T f) ; f_p += E^T f
            tf0 = E[i, 0, 0] * ff[i, 0] + E[i, 1, 0] * ff[i, 1] + E[i, 2, 0] * ff[i, 2]
            tf1 = E[i, 0, 1] * ff[i, 0] + E[i, 1, 1] * ff[i, 1] + E[i, 2, 1] * ff[i, 2]
            tf2 = E[i, 0, 2] * ff[i, 0] + E[i, 1, 2] * ff[i, 1] + E[i, 2, 2] * ff[i, 2]
            c0, c1, c2 = _cross(r[i, 0], r[i, 1], r[i, 2], tf0, tf1, tf2)
            for a in range(3):
                fn[i - 1, a] += (E[i, 0, a] * fn[i, 0] + E[i, 1, a] * fn[i, 1]
                                 + E[i, 2, a] * fn[i, 2])
            fn[i - 1, 0] += c0
            fn[i - 1, 1] += c1
            fn[i - 1, 2] += c2
            ff[i - 1, 0] += tf0
            ff[i - 1, 1] += tf1
            ff[i - 1, 2] += tf2


# ------------------------------------------------------------------------ dynamics


@kernel
def inverse_dynamics_into(q, qd, qdd, ch, work, out):
    """Joint forces ``tau = M(q) qdd + C(q, qd) qd + g(q)`` (RNEA), shape (n,) [N m or N]."""
    _rnea_core(q, qd, qdd, ch, work, True, out)


@kernel
def bias_forces_into(q, qd, ch, work, out):
    """Bias forces ``C(q, qd) qd + g(q)`` (RNEA with ``qdd = 0``), shape (n,)."""
    _rnea_core(q, qd, work.zero, ch, work, True, out)


@kernel
def gravity_forces_into(q, ch, work, out):
    """Gravity forces ``g(q)`` (RNEA with ``qd = qdd = 0``), shape (n,)."""
    _rnea_core(q, work.zero, work.zero, ch, work, True, out)


@kernel
def coriolis_forces_into(q, qd, ch, work, out):
    """Coriolis and centrifugal forces ``C(q, qd) qd`` (RNEA without gravity), shape (n,)."""
    _rnea_core(q, qd, work.zero, ch, work, False, out)


@kernel
def mass_matrix_into(q, ch, work, out):
    """Joint-space mass matrix ``M(q)`` (CRBA, Featherstone Table 6.2) plus armature, (n, n)."""
    joint_transforms_into(q, ch, work)
    _crba_core(q.shape[0], ch, work, out)


@kernel(inline="always")
def _crba_core(n, ch, work, out):
    """CRBA on the transforms already in ``work.E``, ``work.r``."""
    E, r, cm, chh, cI = work.E, work.r, work.cm, work.ch, work.cI
    for i in range(n):
        cm[i] = ch.mass[i]
        for a in range(3):
            chh[i, a] = ch.h[i, a]
            for b in range(3):
                cI[i, a, b] = ch.ibar[i, a, b]
    for i in range(n - 1, 0, -1):
        # composite inertia of link i moved to its parent's frame and added there
        m = cm[i]
        rx, ry, rz = r[i, 0], r[i, 1], r[i, 2]
        h0 = E[i, 0, 0] * chh[i, 0] + E[i, 1, 0] * chh[i, 1] + E[i, 2, 0] * chh[i, 2]
        h1 = E[i, 0, 1] * chh[i, 0] + E[i, 1, 1] * chh[i, 1] + E[i, 2, 1] * chh[i, 2]
        h2 = E[i, 0, 2] * chh[i, 0] + E[i, 1, 2] * chh[i, 1] + E[i, 2, 2] * chh[i, 2]
        hr = h0 * rx + h1 * ry + h2 * rz
        rr = rx * rx + ry * ry + rz * rz
        for a in range(3):
            ra = rx if a == 0 else (ry if a == 1 else rz)
            ha = h0 if a == 0 else (h1 if a == 1 else h2)
            for b in range(3):
                rb = rx if b == 0 else (ry if b == 1 else rz)
                hb = h0 if b == 0 else (h1 if b == 1 else h2)
                # E^T I E
                s = 0.0
                for c in range(3):
                    s += E[i, c, a] * (cI[i, c, 0] * E[i, 0, b] + cI[i, c, 1] * E[i, 1, b]
                                       + cI[i, c, 2] * E[i, 2, b])
                # parallel axis with a first moment: 2 (h.r) 1 - r h^T - h r^T + m (r.r 1 - r r^T)
                s += -ra * hb - ha * rb - m * ra * rb
                if a == b:
                    s += 2.0 * hr + m * rr
                cI[i - 1, a, b] += s
        chh[i - 1, 0] += h0 + m * rx
        chh[i - 1, 1] += h1 + m * ry
        chh[i - 1, 2] += h2 + m * rz
        cm[i - 1] += m
    for i in range(n - 1, -1, -1):
        sx, sy, sz = ch.axis[i, 0], ch.axis[i, 1], ch.axis[i, 2]
        hx, hy, hz = chh[i, 0], chh[i, 1], chh[i, 2]
        if ch.jtype[i] == REVOLUTE:
            # I (s, 0) = (ibar s, s x h)
            n0 = cI[i, 0, 0] * sx + cI[i, 0, 1] * sy + cI[i, 0, 2] * sz
            n1 = cI[i, 1, 0] * sx + cI[i, 1, 1] * sy + cI[i, 1, 2] * sz
            n2 = cI[i, 2, 0] * sx + cI[i, 2, 1] * sy + cI[i, 2, 2] * sz
            f0, f1, f2 = _cross(sx, sy, sz, hx, hy, hz)
        else:
            # I (0, s) = (h x s, m s)
            n0, n1, n2 = _cross(hx, hy, hz, sx, sy, sz)
            f0, f1, f2 = cm[i] * sx, cm[i] * sy, cm[i] * sz
        if ch.jtype[i] == REVOLUTE:
            out[i, i] = sx * n0 + sy * n1 + sz * n2 + ch.armature[i]
        else:
            out[i, i] = sx * f0 + sy * f1 + sz * f2 + ch.armature[i]
        j = i
        while j > 0:
            tf0 = E[j, 0, 0] * f0 + E[j, 1, 0] * f1 + E[j, 2, 0] * f2
            tf1 = E[j, 0, 1] * f0 + E[j, 1, 1] * f1 + E[j, 2, 1] * f2
            tf2 = E[j, 0, 2] * f0 + E[j, 1, 2] * f1 + E[j, 2, 2] * f2
            c0, c1, c2 = _cross(r[j, 0], r[j, 1], r[j, 2], tf0, tf1, tf2)
            tn0 = E[j, 0, 0] * n0 + E[j, 1, 0] * n1 + E[j, 2, 0] * n2 + c0
            tn1 = E[j, 0, 1] * n0 + E[j, 1, 1] * n1 + E[j, 2, 1] * n2 + c1
            tn2 = E[j, 0, 2] * n0 + E[j, 1, 2] * n1 + E[j, 2, 2] * n2 + c2
            n0, n1, n2, f0, f1, f2 = tn0, tn1, tn2, tf0, tf1, tf2
            j -= 1
            if ch.jtype[j] == REVOLUTE:
                val = ch.axis[j, 0] * n0 + ch.axis[j, 1] * n1 + ch.axis[j, 2] * n2
            else:
                val = ch.axis[j, 0] * f0 + ch.axis[j, 1] * f1 + ch.axis[j, 2] * f2
            out[i, j] = val
            out[j, i] = val


@kernel(inline="always")
def cholesky_solve_into(M, L, b, y, out):
    """Solve ``M x = b`` for symmetric positive definite ``M`` by Cholesky; ``x`` into ``out``.

    Returns False (``out`` untouched) if ``M`` is not positive definite.
    """
    n = M.shape[0]
    for j in range(n):
        s = M[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        if not s > 0.0:
            return False
        d = math.sqrt(s)
        L[j, j] = d
        for i in range(j + 1, n):
            s = M[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / d
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = y[i]
        for k in range(i + 1, n):
            s -= L[k, i] * out[k]
        out[i] = s / L[i, i]
    return True


@kernel
def forward_dynamics_into(q, qd, tau, ch, work, out, transforms=True):
    """Joint accelerations ``qdd = M^-1 (tau - C qd - g - damping qd)``, shape (n,).

    Cholesky of the CRBA mass matrix. Returns False if ``M`` was not positive definite
    (``out`` then holds NaN), so that a caller can stop with a cause instead of a NaN.
    ``transforms=False``: ``work.E``, ``work.r`` already hold the joint transforms at ``q``
    (from :func:`link_frames_into`, say), and are not computed again.
    """
    n = q.shape[0]
    if transforms:
        joint_transforms_into(q, ch, work)  # once for both passes
    _crba_core(n, ch, work, work.M)
    _rnea_core(q, qd, work.zero, ch, work, True, work.b, False)
    for i in range(n):
        work.b[i] = tau[i] - work.b[i] - ch.damping[i] * qd[i]
    ok = cholesky_solve_into(work.M, work.L, work.b, work.y, out)
    if not ok:
        for i in range(n):
            out[i] = np.nan
    return ok


# ------------------------------------------------------------------------ kinematics


@kernel(inline="always")
def link_frames_into(q, ch, work, transforms=True):
    """Rotation ``Rw[i]`` and origin ``pw[i]`` of every link in the base frame (and the joint
    transforms ``work.E``, ``work.r`` they are made of; ``transforms=False``: those are
    already at ``q``)."""
    n = q.shape[0]
    if transforms:
        joint_transforms_into(q, ch, work)
    E, r, Rw, pw = work.E, work.r, work.Rw, work.pw
    for i in range(n):
        if i == 0:
            for a in range(3):
                pw[0, a] = r[0, a]
                for b in range(3):
                    Rw[0, a, b] = E[0, b, a]
        else:
            for a in range(3):
                pw[i, a] = pw[i - 1, a] + (Rw[i - 1, a, 0] * r[i, 0] + Rw[i - 1, a, 1] * r[i, 1]
                                           + Rw[i - 1, a, 2] * r[i, 2])
                for b in range(3):
                    Rw[i, a, b] = (Rw[i - 1, a, 0] * E[i, b, 0] + Rw[i - 1, a, 1] * E[i, b, 1]
                                   + Rw[i - 1, a, 2] * E[i, b, 2])


@kernel(inline="always")
def tool_pose_into(q, ch, work, rot, pos, frames=True):
    """Tool frame in the base frame: rotation ``rot`` (3, 3) and origin ``pos`` (3,) [m].

    ``frames=False``: ``work`` already holds the link frames at ``q``
    (:func:`link_frames_into`); the same for :func:`jacobian_into` and :func:`jdot_qd_into`.
    """
    n = q.shape[0]
    if frames:
        link_frames_into(q, ch, work)
    m = n - 1
    R = work.Rw
    for a in range(3):
        pos[a] = _tool_point(work, ch, m, a)
        for b in range(3):
            rot[a, b] = (R[m, a, 0] * ch.tool_rot[0, b] + R[m, a, 1] * ch.tool_rot[1, b]
                         + R[m, a, 2] * ch.tool_rot[2, b])


@kernel(inline="always")
def jacobian_into(q, ch, work, pos, out, frames=True):
    """Geometric Jacobian of the tool origin, base frame, rows ``(v; w)``, shape (6, n).

    ``out[:3] qd`` is the tool origin's velocity [m/s], ``out[3:] qd`` the tool's angular
    velocity [rad/s], both in base coordinates (Pinocchio's ``LOCAL_WORLD_ALIGNED``, MuJoCo's
    ``mj_jac`` at the tool point). ``pos`` (3,) receives the tool origin [m].
    """
    n = q.shape[0]
    if frames:
        link_frames_into(q, ch, work)
    for a in range(3):
        pos[a] = _tool_point(work, ch, n - 1, a)
    for i in range(n):
        zx, zy, zz = _world_axis(work, ch, i)
        if ch.jtype[i] == REVOLUTE:
            c0, c1, c2 = _cross(zx, zy, zz, pos[0] - work.pw[i, 0], pos[1] - work.pw[i, 1],
                                pos[2] - work.pw[i, 2])
            out[0, i], out[1, i], out[2, i] = c0, c1, c2
            out[3, i], out[4, i], out[5, i] = zx, zy, zz
        else:
            out[0, i], out[1, i], out[2, i] = zx, zy, zz
            out[3, i] = out[4, i] = out[5, i] = 0.0


@kernel(inline="always")
def jdot_qd_into(q, qd, ch, work, out, frames=True):
    """``Jdot qd``, shape (6,): the tool origin's classical acceleration (base frame) and its
    angular acceleration when ``qdd = 0``, so that ``(a; alpha) = J qdd + Jdot qd``."""
    n = q.shape[0]
    if frames:
        link_frames_into(q, ch, work)
    # world-frame recursion over the link origins (classical, not spatial, accelerations)
    w0 = w1 = w2 = 0.0  # angular velocity of the parent
    al0 = al1 = al2 = 0.0  # angular acceleration of the parent
    a0 = a1 = a2 = 0.0  # acceleration of the parent's origin
    px = py = pz = 0.0  # parent's origin
    for i in range(n):
        zx, zy, zz = _world_axis(work, ch, i)
        dx, dy, dz = work.pw[i, 0] - px, work.pw[i, 1] - py, work.pw[i, 2] - pz
        # origin of link i: a_p + al_p x d + w_p x (w_p x d) (+ prismatic Coriolis 2 w_p x z qd)
        c0, c1, c2 = _cross(al0, al1, al2, dx, dy, dz)
        e0, e1, e2 = _cross(w0, w1, w2, dx, dy, dz)
        f0, f1, f2 = _cross(w0, w1, w2, e0, e1, e2)
        a0, a1, a2 = a0 + c0 + f0, a1 + c1 + f1, a2 + c2 + f2
        if ch.jtype[i] == REVOLUTE:
            g0, g1, g2 = _cross(w0, w1, w2, zx * qd[i], zy * qd[i], zz * qd[i])
            al0, al1, al2 = al0 + g0, al1 + g1, al2 + g2
            w0, w1, w2 = w0 + zx * qd[i], w1 + zy * qd[i], w2 + zz * qd[i]
        else:
            g0, g1, g2 = _cross(w0, w1, w2, zx * qd[i], zy * qd[i], zz * qd[i])
            a0, a1, a2 = a0 + 2.0 * g0, a1 + 2.0 * g1, a2 + 2.0 * g2
        px, py, pz = work.pw[i, 0], work.pw[i, 1], work.pw[i, 2]
    m = n - 1
    R = work.Rw
    dx = R[m, 0, 0] * ch.tool_pos[0] + R[m, 0, 1] * ch.tool_pos[1] + R[m, 0, 2] * ch.tool_pos[2]
    dy = R[m, 1, 0] * ch.tool_pos[0] + R[m, 1, 1] * ch.tool_pos[1] + R[m, 1, 2] * ch.tool_pos[2]
    dz = R[m, 2, 0] * ch.tool_pos[0] + R[m, 2, 1] * ch.tool_pos[1] + R[m, 2, 2] * ch.tool_pos[2]
    c0, c1, c2 = _cross(al0, al1, al2, dx, dy, dz)
    e0, e1, e2 = _cross(w0, w1, w2, dx, dy, dz)
    f0, f1, f2 = _cross(w0, w1, w2, e0, e1, e2)
    out[0], out[1], out[2] = a0 + c0 + f0, a1 + c1 + f1, a2 + c2 + f2
    out[3], out[4], out[5] = al0, al1, al2
