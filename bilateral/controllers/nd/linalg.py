"""Small dense linear algebra for the dimension-generic controllers, allocation-free.

The task Jacobian of a non-redundant arm is square (``d x d``, ``d`` at most 6): LU with
partial pivoting factors it once per tick (:func:`lu_factor_into`), and both ``J x = b`` and
``J^T x = b`` are then two triangular solves each.
"""

from __future__ import annotations

from ...robots.chain.jit import kernel


@kernel(inline="always")
def lu_factor_into(A, LU, perm):
    """LU factors of the square ``A`` with partial pivoting: ``A[perm] = L U`` (``L`` unit
    lower, stored below the diagonal of ``LU``). Returns ``min |U_ii| / max |U_ii|`` (0 for a
    singular ``A``), the loop's singularity measure."""
    d = A.shape[0]
    for i in range(d):
        perm[i] = i
        for j in range(d):
            LU[i, j] = A[i, j]
    for k in range(d):
        p, best = k, abs(LU[k, k])
        for i in range(k + 1, d):
            if abs(LU[i, k]) > best:
                p, best = i, abs(LU[i, k])
        if p != k:
            for j in range(d):
                LU[k, j], LU[p, j] = LU[p, j], LU[k, j]
            perm[k], perm[p] = perm[p], perm[k]
        if LU[k, k] != 0.0:
            inv = 1.0 / LU[k, k]
            for i in range(k + 1, d):
                LU[i, k] *= inv
                f = LU[i, k]
                for j in range(k + 1, d):
                    LU[i, j] -= f * LU[k, j]
    lo, hi = abs(LU[0, 0]), abs(LU[0, 0])
    for k in range(1, d):
        lo = min(lo, abs(LU[k, k]))
        hi = max(hi, abs(LU[k, k]))
    return lo / hi if hi > 0.0 else 0.0


@kernel
def lu_solve_into(LU, perm, b, out):
    """``x`` with ``A x = b`` from :func:`lu_factor_into`'s factors, into ``out``."""
    d = LU.shape[0]
    for i in range(d):
        s = b[perm[i]]
        for j in range(i):
            s -= LU[i, j] * out[j]
        out[i] = s
    for i in range(d - 1, -1, -1):
        s = out[i]
        for j in range(i + 1, d):
            s -= LU[i, j] * out[j]
        out[i] = s / LU[i, i]


@kernel
def lu_solve_t_into(LU, perm, b, tmp, out):
    """``x`` with ``A^T x = b`` from :func:`lu_factor_into`'s factors, into ``out`` (``tmp``
    scratch of the same length)."""
    d = LU.shape[0]
    for i in range(d):  # U^T z = b
        s = b[i]
        for j in range(i):
            s -= LU[j, i] * tmp[j]
        tmp[i] = s / LU[i, i]
    for i in range(d - 1, -1, -1):  # L^T w = z
        s = tmp[i]
        for j in range(i + 1, d):
            s -= LU[j, i] * tmp[j]
        tmp[i] = s
    for i in range(d):  # x = P^T w
        out[perm[i]] = tmp[i]


@kernel(inline="always")
def packed_mv(p, off, d, v, i):
    """Row ``i`` of ``A v`` for the ``d x d`` matrix ``A`` row-major at ``p[off:]``."""
    s = 0.0
    for j in range(d):
        s += p[off + i * d + j] * v[j]
    return s
