"""Signal layouts shared by every controller pair and the compiled loop, declared once.

Each layout is a tuple of ``(name, width, meaning)`` groups; the offsets below are generated
from it (numba reads module-level ints as compile-time constants, so a named offset costs
nothing). Nobody indexes these vectors by a literal.

Master controller inputs (float64, ``N_MASTER_IN``): :data:`MASTER_INPUTS`.
Master outputs (``N_MASTER_OUT``): :data:`MASTER_OUTPUTS`.
Slave controller inputs (``N_SLAVE_IN``): :data:`SLAVE_INPUTS`.
Slave outputs (``N_SLAVE_OUT``): :data:`SLAVE_OUTPUTS`.

Controller state arrays have ``N_MASTER_STATE`` and ``N_SLAVE_STATE`` entries; each controller
documents the part it uses. The master state's ``theta`` group is always the parameter
estimate ``theta_hat`` (logged as ``theta_0..5``), its ``xr`` group its reference position
(logged as ``xr``).
"""

from __future__ import annotations

from ..layouts import offsets

MASTER_INPUTS = (
    ("x", 3, "master task pose from home x_m [m, m, rad]"),
    ("xd", 3, "master task velocity xd_m [m/s, m/s, rad/s]"),
    ("q", 3, "master joint angles q_m [rad]"),
    ("qd", 3, "master joint velocities qd_m [rad/s]"),
    ("fh", 3, "operator force f_h [N, N, N m]"),
    ("xs", 3, "slave pose x_s, as received over the channel"),
    ("fe", 3, "environment force f_e, as received over the channel"),
)
MASTER_OUTPUTS = (
    ("fm", 3, "task wrench commanded f_m [N, N, N m]"),
    ("am", 3, "commanded task acceleration a_m, sent to the slave [m/s^2]"),
)
SLAVE_INPUTS = (
    ("x", 3, "slave task pose from home x_s [m, m, rad]"),
    ("xd", 3, "slave task velocity xd_s"),
    ("q", 3, "slave joint angles q_s [rad]"),
    ("qd", 3, "slave joint velocities qd_s [rad/s]"),
    ("fe", 3, "environment force f_e [N, N, N m]"),
    ("xm", 3, "master pose x_m, as received"),
    ("xdm", 3, "master velocity xd_m, as received"),
    ("am", 3, "master's commanded acceleration a_m, as received"),
)
SLAVE_OUTPUTS = (
    ("fs", 3, "task wrench commanded f_s [N, N, N m]"),
    ("S", 3, "sliding variable S [m/s] (zero for controllers without one)"),
)
MASTER_STATE = (
    ("theta", 6, "parameter estimate theta_hat [kg m^2] (logged)"),
    ("xr", 3, "reference position x_r [m] (logged)"),
    ("own", 7, "the controller's own use"),
)
SLAVE_STATE = (
    ("own", 8, "the controller's own use"),
)


_MI, N_MASTER_IN = offsets(MASTER_INPUTS)
_MO, N_MASTER_OUT = offsets(MASTER_OUTPUTS)
_SI, N_SLAVE_IN = offsets(SLAVE_INPUTS)
_SO, N_SLAVE_OUT = offsets(SLAVE_OUTPUTS)
_MS, N_MASTER_STATE = offsets(MASTER_STATE)
_SS, N_SLAVE_STATE = offsets(SLAVE_STATE)

MASTER_IN_X, MASTER_IN_XD, MASTER_IN_Q, MASTER_IN_QD = _MI["x"], _MI["xd"], _MI["q"], _MI["qd"]
MASTER_IN_FH, MASTER_IN_XS, MASTER_IN_FE = _MI["fh"], _MI["xs"], _MI["fe"]
MASTER_OUT_FM, MASTER_OUT_AM = _MO["fm"], _MO["am"]
SLAVE_IN_X, SLAVE_IN_XD, SLAVE_IN_Q, SLAVE_IN_QD = _SI["x"], _SI["xd"], _SI["q"], _SI["qd"]
SLAVE_IN_FE, SLAVE_IN_XM, SLAVE_IN_XDM, SLAVE_IN_AM = _SI["fe"], _SI["xm"], _SI["xdm"], _SI["am"]
SLAVE_OUT_FS, SLAVE_OUT_S = _SO["fs"], _SO["S"]
MASTER_STATE_THETA, MASTER_STATE_XR, MASTER_STATE_OWN = _MS["theta"], _MS["xr"], _MS["own"]
N_THETA_LOGGED = dict((g[0], g[1]) for g in MASTER_STATE)["theta"]

