"""Small kernels of one control tick, inlined into the loop: the controllers' input vectors
and one logged row (the channel's kernels are the channel's own, :mod:`bilateral.channels`).

Layouts come from one declaration each: the controllers' inputs from
:mod:`bilateral.controllers.layout`, the trace's columns from :mod:`bilateral.trace_layout`.
"""

from __future__ import annotations

from numba import njit

from ..controllers.layout import (
    MASTER_IN_FE, MASTER_IN_FH, MASTER_IN_Q, MASTER_IN_QD, MASTER_IN_X, MASTER_IN_XD,
    MASTER_IN_XS, MASTER_OUT_AM, MASTER_STATE_THETA, MASTER_STATE_XR, N_THETA_LOGGED,
    SLAVE_IN_AM, SLAVE_IN_FE, SLAVE_IN_Q, SLAVE_IN_QD, SLAVE_IN_X, SLAVE_IN_XD, SLAVE_IN_XDM,
    SLAVE_IN_XM, SLAVE_OUT_S,
)
from ..trace_layout import (
    COL_AM, COL_FE, COL_FH, COL_FM, COL_FS, COL_QDM, COL_QDS, COL_QM, COL_QS, COL_S,
    COL_T, COL_THETA, COL_VM, COL_VS, COL_XM, COL_XR, COL_XS,
)


@njit(cache=True, inline="always")
def master_inputs_into(inputs, x, xd, y, fh, buf, rd):
    """The master's input vector: its measurement, its joint state (``y[0:6]``), ``f_h`` and the
    slave's packet ``(x_s, f_e)`` from row ``rd`` of ``buf``."""
    for i in range(3):
        inputs[MASTER_IN_X + i] = x[i]
        inputs[MASTER_IN_XD + i] = xd[i]
        inputs[MASTER_IN_Q + i] = y[i]
        inputs[MASTER_IN_QD + i] = y[3 + i]
        inputs[MASTER_IN_FH + i] = fh[i]
        inputs[MASTER_IN_XS + i] = buf[rd, i]
        inputs[MASTER_IN_FE + i] = buf[rd, 3 + i]


@njit(cache=True, inline="always")
def slave_inputs_into(inputs, x, xd, y, fe, buf, rd):
    """The slave's input vector: its measurement, its joint state (``y[6:12]``), ``f_e`` and
    the master's packet ``(x_m, xd_m, a_m)`` from row ``rd`` of ``buf``."""
    for i in range(3):
        inputs[SLAVE_IN_X + i] = x[i]
        inputs[SLAVE_IN_XD + i] = xd[i]
        inputs[SLAVE_IN_Q + i] = y[6 + i]
        inputs[SLAVE_IN_QD + i] = y[9 + i]
        inputs[SLAVE_IN_FE + i] = fe[i]
        inputs[SLAVE_IN_XM + i] = buf[rd, i]
        inputs[SLAVE_IN_XDM + i] = buf[rd, 3 + i]
        inputs[SLAVE_IN_AM + i] = buf[rd, 6 + i]


@njit(cache=True, inline="always")
def log_estimates(flat, base, mstate):
    """The master's estimate ``theta_hat`` and reference ``x_r`` into the row at ``base``,
    before the tick's update."""
    for i in range(N_THETA_LOGGED):
        flat[base + COL_THETA + i] = mstate[MASTER_STATE_THETA + i]
    for i in range(3):
        flat[base + COL_XR + i] = mstate[MASTER_STATE_XR + i]


@njit(cache=True, inline="always")
def log_row(flat, base, t, y, xm, xs, xdm, xds, fh, fe, mout, sout):
    """The state at ``t_k``, its measurement and the commands applied over the tick into the
    row at ``base``."""
    flat[base + COL_T] = t
    for i in range(3):
        flat[base + COL_QM + i] = y[i]
        flat[base + COL_QDM + i] = y[3 + i]
        flat[base + COL_QS + i] = y[6 + i]
        flat[base + COL_QDS + i] = y[9 + i]
        flat[base + COL_XM + i] = xm[i]
        flat[base + COL_XS + i] = xs[i]
        flat[base + COL_VM + i] = xdm[i]
        flat[base + COL_VS + i] = xds[i]
        flat[base + COL_FH + i] = fh[i]
        flat[base + COL_FE + i] = fe[i]
        flat[base + COL_FM + i] = mout[i]
        flat[base + COL_FS + i] = sout[i]
        flat[base + COL_AM + i] = mout[MASTER_OUT_AM + i]
        flat[base + COL_S + i] = sout[SLAVE_OUT_S + i]
