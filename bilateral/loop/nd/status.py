"""Status codes of the dimension-generic loop: those of :mod:`bilateral.loop.status` for the
state and speeds, and the chain arms' own causes (a singular task Jacobian, a joint limit)."""

from __future__ import annotations

import math


from ...robots.chain.jit import kernel
from ..status import STATUS_NONFINITE, STATUS_OK, STATUS_SPEED

STATUS_SINGULAR_TASK_MASTER = 5
STATUS_SINGULAR_TASK_SLAVE = 6
STATUS_LIMIT_MASTER = 7
STATUS_LIMIT_SLAVE = 8

ND_STATUS_MESSAGES = {
    STATUS_OK: "ok",
    STATUS_NONFINITE: "the state became NaN or infinite",
    STATUS_SPEED: "a joint speed exceeded max_joint_speed",
    STATUS_SINGULAR_TASK_MASTER: "the master arm reached a singularity of its task Jacobian "
                                 "(smallest LU pivot below 1e-3 of the largest)",
    STATUS_SINGULAR_TASK_SLAVE: "the slave arm reached a singularity of its task Jacobian "
                                "(smallest LU pivot below 1e-3 of the largest)",
    STATUS_LIMIT_MASTER: "a master joint left its limits",
    STATUS_LIMIT_SLAVE: "a slave joint left its limits",
}

SINGULAR_PIVOT = 1e-3
"""Smallest LU pivot of the task Jacobian, relative to the largest, that the loop accepts."""


@kernel
def check_nd_state(y, n_m, lower_m, upper_m, lower_s, upper_s, max_speed):
    """``STATUS_*`` of the plant state ``y = (q_m, qd_m, q_s, qd_s)``: finite, joint speeds
    below ``max_speed``, joints inside their limits."""
    for i in range(y.shape[0]):
        if not math.isfinite(y[i]):
            return STATUS_NONFINITE
    n_s = (y.shape[0] - 2 * n_m) // 2
    for i in range(n_m):
        if abs(y[n_m + i]) > max_speed:
            return STATUS_SPEED
        if y[i] < lower_m[i] or y[i] > upper_m[i]:
            return STATUS_LIMIT_MASTER
    for i in range(n_s):
        if abs(y[2 * n_m + n_s + i]) > max_speed:
            return STATUS_SPEED
        if y[2 * n_m + i] < lower_s[i] or y[2 * n_m + i] > upper_s[i]:
            return STATUS_LIMIT_SLAVE
    return STATUS_OK
