"""Status codes of a run and the divergence checks of the plant state."""

from __future__ import annotations

import math

from numba import njit

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_SINGULAR_MASTER = 2
STATUS_SINGULAR_SLAVE = 3
STATUS_SPEED = 4
STATUS_MESSAGES = {
    STATUS_OK: "ok",
    STATUS_NONFINITE: "the state became NaN or infinite",
    STATUS_SINGULAR_MASTER: "the master arm reached its singularity (|sin q2| below tolerance)",
    STATUS_SINGULAR_SLAVE: "the slave arm reached its singularity (|sin q2| below tolerance)",
    STATUS_SPEED: "a joint speed exceeded max_joint_speed",
}


@njit(cache=True)
def check_state(y, max_speed, sing_tol):
    """``STATUS_*`` of the plant state ``y`` (array or 12-tuple)."""
    for i in range(12):
        if not math.isfinite(y[i]):
            return STATUS_NONFINITE
    if abs(math.sin(y[1])) < sing_tol:
        return STATUS_SINGULAR_MASTER
    if abs(math.sin(y[7])) < sing_tol:
        return STATUS_SINGULAR_SLAVE
    for i in range(3):
        if abs(y[3 + i]) > max_speed or abs(y[9 + i]) > max_speed:
            return STATUS_SPEED
    return STATUS_OK


@njit(cache=True)
def check_measured(y, sin_q2_m, sin_q2_s, max_speed, sing_tol):
    """:func:`check_state` with ``sin q2`` of both arms already computed (bit-identical)."""
    for i in range(12):
        if not math.isfinite(y[i]):
            return STATUS_NONFINITE
    if abs(sin_q2_m) < sing_tol:
        return STATUS_SINGULAR_MASTER
    if abs(sin_q2_s) < sing_tol:
        return STATUS_SINGULAR_SLAVE
    for i in range(3):
        if abs(y[3 + i]) > max_speed or abs(y[9 + i]) > max_speed:
            return STATUS_SPEED
    return STATUS_OK

