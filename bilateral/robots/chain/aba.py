"""Forward dynamics of a serial chain by the articulated-body algorithm (ABA), O(n).

R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, Table 7.1 (section 7.3),
with every spatial quantity in **base coordinates** (Plücker coordinates at the base origin;
Featherstone's sections 2.10 and 7.3 note the algorithm in any one frame), motion ``(w, v)``
(``v`` the velocity of the body-fixed point at the base origin) and force ``(n, f)`` (moment
about the base origin). All the links' transforms are then the identity: the articulated
inertias are added, not transformed, which is what makes this form cheap for a short chain.
The link frames (:func:`~bilateral.robots.chain.kernels.link_frames_into`) give each joint's
motion subspace, ``S_i = (z_i, p_i x z_i)`` (revolute) or ``(0, z_i)`` (prismatic), with
``z_i`` the axis and ``p_i`` the joint's origin in the base frame, and each link's inertia
about the base origin (the rotated ``ibar`` moved by the parallel-axis rule with the first
moment, as in the CRBA of :mod:`.kernels`). Three passes over the chain:

1. outward: ``v_i = v_p + S_i qd_i``, the velocity-product accelerations ``c_i = v_i x S_i
   qd_i``, the link inertias ``I_i`` and bias forces ``p_i = v_i x* I_i v_i``;
2. inward: ``U_i = I^A_i S_i``, ``D_i = S_i^T U_i + armature_i``, ``u_i = tau_i -
   damping_i qd_i - S_i^T p^A_i``; the parent receives ``I^A_i - U_i U_i^T / D_i`` and
   ``p^A_i + I^a_i c_i + U_i u_i / D_i``;
3. outward: ``a'_i = a_p + c_i`` from the base accelerating at ``(0, -gravity)``,
   ``qdd_i = (u_i - U_i^T a'_i) / D_i``, ``a_i = a'_i + S_i qdd_i``.

Armature is a rotor inertia on the joint axis, so it adds to ``D_i`` alone (as it adds to
``M_ii`` in the CRBA); damping is the viscous joint force of
:func:`~bilateral.robots.chain.kernels.forward_dynamics_into`. The same equations as that
function (CRBA, Cholesky and the RNEA's bias forces, O(n^3)) by other operations, so the two
agree to rounding, not to the bit, and this form loses some digits: a link's inertia about
the base origin carries ``m |p|^2`` on top of its own (the PUMA 560's fifth link: 0.22 kg m^2
over 1e-3), so the two differ by up to 9e-13 relative on the PUMA (6e-14 on the planar arm),
where the CRBA path agrees with Pinocchio to 5e-15 (``tests/robots/chain/test_aba.py``). The
dimension-generic loop steps its plant with this one.

Scratch: ``work.IA`` (n, 6, 6), ``work.pA``, ``work.U``, ``work.cA`` (n, 6), ``work.DA``,
``work.uA`` (n,), ``work.SA`` (6, n) of a :class:`~.kernels.ChainWork`, and its link frames
``Rw``, ``pw``.
"""

from __future__ import annotations

import numpy as np

from .jit import kernel
from .kernels import REVOLUTE, _cross, link_frames_into


@kernel(inline="always")
def aba_forward_dynamics_into(q, qd, tau, ch, work, out, frames=True):
    """Joint accelerations ``qdd = M^-1 (tau - C qd - g - damping qd)`` by the ABA, (n,).

    Returns False if a joint's articulated inertia ``D_i`` is not positive (the chain has no
    inertia about that joint; ``out`` then holds NaN), as
    :func:`~bilateral.robots.chain.kernels.forward_dynamics_into` does for ``M``.
    ``frames=False``: ``work.Rw``, ``work.pw`` already hold the link frames at ``q``
    (:func:`~bilateral.robots.chain.kernels.link_frames_into`).
    """
    n = q.shape[0]
    if frames:
        link_frames_into(q, ch, work)
    Rw, pw = work.Rw, work.pw
    IA, pA, U, cA, DA, uA, Sx = work.IA, work.pA, work.U, work.cA, work.DA, work.uA, work.SA
    B = ch.ibar
    # ---- pass 1: velocities, c_i, link inertias about the base origin, bias forces
    w0 = w1 = w2 = v0 = v1 = v2 = 0.0
    for i in range(n):
        px, py, pz = pw[i, 0], pw[i, 1], pw[i, 2]
        u0, u1, u2 = ch.axis[i, 0], ch.axis[i, 1], ch.axis[i, 2]
        zx = Rw[i, 0, 0] * u0 + Rw[i, 0, 1] * u1 + Rw[i, 0, 2] * u2
        zy = Rw[i, 1, 0] * u0 + Rw[i, 1, 1] * u1 + Rw[i, 1, 2] * u2
        zz = Rw[i, 2, 0] * u0 + Rw[i, 2, 1] * u1 + Rw[i, 2, 2] * u2
        if ch.jtype[i] == REVOLUTE:
            s0, s1, s2 = zx, zy, zz
            s3, s4, s5 = _cross(px, py, pz, zx, zy, zz)
        else:
            s0 = s1 = s2 = 0.0
            s3, s4, s5 = zx, zy, zz
        Sx[0, i], Sx[1, i], Sx[2, i], Sx[3, i], Sx[4, i], Sx[5, i] = s0, s1, s2, s3, s4, s5
        t = qd[i]
        s0, s1, s2, s3, s4, s5 = s0 * t, s1 * t, s2 * t, s3 * t, s4 * t, s5 * t
        w0, w1, w2, v0, v1, v2 = w0 + s0, w1 + s1, w2 + s2, v0 + s3, v1 + s4, v2 + s5
        # c = (w, v) x (s_w, s_v) = (w x s_w, w x s_v + v x s_w)
        c0, c1, c2 = _cross(w0, w1, w2, s0, s1, s2)
        d0, d1, d2 = _cross(w0, w1, w2, s3, s4, s5)
        e0, e1, e2 = _cross(v0, v1, v2, s0, s1, s2)
        cA[i, 0], cA[i, 1], cA[i, 2] = c0, c1, c2
        cA[i, 3], cA[i, 4], cA[i, 5] = d0 + e0, d1 + e1, d2 + e2
        # inertia about the base origin: rotational Rw ibar Rw^T + parallel axis,
        # first moment hw = Rw h + m p ; I = [[Io, [hw]x], [[hw]x^T, m 1]]
        m = ch.mass[i]
        h0, h1, h2 = ch.h[i, 0], ch.h[i, 1], ch.h[i, 2]
        hr0 = Rw[i, 0, 0] * h0 + Rw[i, 0, 1] * h1 + Rw[i, 0, 2] * h2
        hr1 = Rw[i, 1, 0] * h0 + Rw[i, 1, 1] * h1 + Rw[i, 1, 2] * h2
        hr2 = Rw[i, 2, 0] * h0 + Rw[i, 2, 1] * h1 + Rw[i, 2, 2] * h2
        hp = hr0 * px + hr1 * py + hr2 * pz
        pp = px * px + py * py + pz * pz
        for a in range(3):
            # T = ibar Rw^T, row a of Rw T
            t0 = B[i, a, 0] * Rw[i, 0, 0] + B[i, a, 1] * Rw[i, 0, 1] + B[i, a, 2] * Rw[i, 0, 2]
            t1 = B[i, a, 0] * Rw[i, 1, 0] + B[i, a, 1] * Rw[i, 1, 1] + B[i, a, 2] * Rw[i, 1, 2]
            t2 = B[i, a, 0] * Rw[i, 2, 0] + B[i, a, 1] * Rw[i, 2, 1] + B[i, a, 2] * Rw[i, 2, 2]
            IA[i, 3, a] = t0  # scratch: column a of ibar Rw^T, rows 3..5
            IA[i, 4, a] = t1
            IA[i, 5, a] = t2
        for a in range(3):
            pa = px if a == 0 else (py if a == 1 else pz)
            ha = hr0 if a == 0 else (hr1 if a == 1 else hr2)
            for b in range(a, 3):
                pb = px if b == 0 else (py if b == 1 else pz)
                hb = hr0 if b == 0 else (hr1 if b == 1 else hr2)
                s = (Rw[i, a, 0] * IA[i, 3 + b, 0] + Rw[i, a, 1] * IA[i, 3 + b, 1]
                     + Rw[i, a, 2] * IA[i, 3 + b, 2])
                s += -pa * hb - ha * pb - m * pa * pb
                if a == b:
                    s += 2.0 * hp + m * pp
                IA[i, a, b] = s
                IA[i, b, a] = s
        g0, g1, g2 = hr0 + m * px, hr1 + m * py, hr2 + m * pz
        for a in range(3):
            for b in range(3):
                IA[i, 3 + a, 3 + b] = m if a == b else 0.0
        IA[i, 0, 3], IA[i, 0, 4], IA[i, 0, 5] = 0.0, -g2, g1
        IA[i, 1, 3], IA[i, 1, 4], IA[i, 1, 5] = g2, 0.0, -g0
        IA[i, 2, 3], IA[i, 2, 4], IA[i, 2, 5] = -g1, g0, 0.0
        for a in range(3):
            for b in range(3):
                IA[i, 3 + b, a] = IA[i, a, 3 + b]
        # momentum (k, l) = I (w, v) = (Io w + hw x v, m v - hw x w);
        # bias (w, v) x* (k, l) = (w x k + v x l, w x l)
        c0, c1, c2 = _cross(g0, g1, g2, v0, v1, v2)
        d0, d1, d2 = _cross(g0, g1, g2, w0, w1, w2)
        k0 = IA[i, 0, 0] * w0 + IA[i, 0, 1] * w1 + IA[i, 0, 2] * w2 + c0
        k1 = IA[i, 1, 0] * w0 + IA[i, 1, 1] * w1 + IA[i, 1, 2] * w2 + c1
        k2 = IA[i, 2, 0] * w0 + IA[i, 2, 1] * w1 + IA[i, 2, 2] * w2 + c2
        l0, l1, l2 = m * v0 - d0, m * v1 - d1, m * v2 - d2
        a0, a1, a2 = _cross(w0, w1, w2, k0, k1, k2)
        b0, b1, b2 = _cross(v0, v1, v2, l0, l1, l2)
        e0, e1, e2 = _cross(w0, w1, w2, l0, l1, l2)
        pA[i, 0], pA[i, 1], pA[i, 2] = a0 + b0, a1 + b1, a2 + b2
        pA[i, 3], pA[i, 4], pA[i, 5] = e0, e1, e2
    # ---- pass 2: articulated inertias, inward (no transforms: one frame)
    for i in range(n - 1, -1, -1):
        s0, s1, s2, s3, s4, s5 = Sx[0, i], Sx[1, i], Sx[2, i], Sx[3, i], Sx[4, i], Sx[5, i]
        for a in range(6):
            U[i, a] = (IA[i, a, 0] * s0 + IA[i, a, 1] * s1 + IA[i, a, 2] * s2
                       + IA[i, a, 3] * s3 + IA[i, a, 4] * s4 + IA[i, a, 5] * s5)
        d = (U[i, 0] * s0 + U[i, 1] * s1 + U[i, 2] * s2 + U[i, 3] * s3 + U[i, 4] * s4
             + U[i, 5] * s5 + ch.armature[i])
        if not d > 0.0:
            for j in range(n):
                out[j] = np.nan
            return False
        DA[i] = d
        uA[i] = (tau[i] - ch.damping[i] * qd[i]
                 - (pA[i, 0] * s0 + pA[i, 1] * s1 + pA[i, 2] * s2 + pA[i, 3] * s3
                    + pA[i, 4] * s4 + pA[i, 5] * s5))
        if i == 0:
            break
        # I^a = I^A - U U^T / D ; p^a = p^A + I^a c + U u / D ; both added to the parent's
        ud = uA[i] / d
        for a in range(6):
            ua = U[i, a] / d
            s = pA[i, a] + U[i, a] * ud
            for b in range(6):
                x = IA[i, a, b] - ua * U[i, b]
                s += x * cA[i, b]
                IA[i - 1, a, b] += x
            pA[i - 1, a] += s
    # ---- pass 3: accelerations, outward, from the base's (0, -gravity)
    a0 = a1 = a2 = 0.0
    a3, a4, a5 = -ch.gravity[0], -ch.gravity[1], -ch.gravity[2]
    for i in range(n):
        a0, a1, a2 = a0 + cA[i, 0], a1 + cA[i, 1], a2 + cA[i, 2]
        a3, a4, a5 = a3 + cA[i, 3], a4 + cA[i, 4], a5 + cA[i, 5]
        qdd = (uA[i] - (U[i, 0] * a0 + U[i, 1] * a1 + U[i, 2] * a2 + U[i, 3] * a3
                        + U[i, 4] * a4 + U[i, 5] * a5)) / DA[i]
        out[i] = qdd
        a0, a1, a2 = a0 + Sx[0, i] * qdd, a1 + Sx[1, i] * qdd, a2 + Sx[2, i] * qdd
        a3, a4, a5 = a3 + Sx[3, i] * qdd, a4 + Sx[4, i] * qdd, a5 + Sx[5, i] * qdd
    return True
