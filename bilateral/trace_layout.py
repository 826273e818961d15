"""Column layout of the logged trace (one row per logged control tick).

The compiled loop writes the columns in this order; :class:`bilateral.Trace` names them.
"""

from __future__ import annotations

GROUPS = (
    ("t", 1, "time [s]"),
    ("qm", 3, "master joint angles [rad]"),
    ("qdm", 3, "master joint velocities [rad/s]"),
    ("qs", 3, "slave joint angles [rad]"),
    ("qds", 3, "slave joint velocities [rad/s]"),
    ("xm", 3, "master task position from home (p_x, p_y [m], phi [rad])"),
    ("xs", 3, "slave task position from home"),
    ("vm", 3, "master task velocity [m/s, m/s, rad/s]"),
    ("vs", 3, "slave task velocity"),
    ("fh", 3, "operator force on the master f_h [N, N, N m]"),
    ("fe", 3, "slave force on the environment f_e [N, N, N m]"),
    ("fm", 3, "master command, task wrench applied over the tick [N, N, N m]"),
    ("fs", 3, "slave command, task wrench applied over the tick [N, N, N m]"),
    ("am", 3, "master commanded acceleration sent to the slave [m/s^2]"),
    ("S", 3, "slave sliding variable [m/s]"),
    ("xr", 3, "master reference position (reference-model adaptation) [m]"),
    ("theta", 6, "master parameter estimate theta_hat [kg m^2]"),
)


def _offsets():
    out, col = {}, 0
    for name, width, _ in GROUPS:
        out[name] = col
        col += width
    return out, col


OFFSETS, N_COLUMNS = _offsets()
COL_T = OFFSETS["t"]
COL_QM = OFFSETS["qm"]
COL_QDM = OFFSETS["qdm"]
COL_QS = OFFSETS["qs"]
COL_QDS = OFFSETS["qds"]
COL_XM = OFFSETS["xm"]
COL_XS = OFFSETS["xs"]
COL_VM = OFFSETS["vm"]
COL_VS = OFFSETS["vs"]
COL_FH = OFFSETS["fh"]
COL_FE = OFFSETS["fe"]
COL_FM = OFFSETS["fm"]
COL_FS = OFFSETS["fs"]
COL_AM = OFFSETS["am"]
COL_S = OFFSETS["S"]
COL_XR = OFFSETS["xr"]
COL_THETA = OFFSETS["theta"]


def column_names() -> list[str]:
    """Names of every column: ``t``, then ``<group>_<i>``."""
    names = []
    for name, width, _ in GROUPS:
        names.extend([name] if width == 1 else [f"{name}_{i}" for i in range(width)])
    return names
