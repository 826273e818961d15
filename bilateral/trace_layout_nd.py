"""Trace columns of the dimension-generic loop, generated from the arms' dimensions.

The groups are those of :data:`bilateral.trace_layout.GROUPS` with the widths as functions of
the master's and slave's joint counts, the task dimension and the master's number of base
parameters; the paper's columns are the instance ``(3, 3, 3, 6)`` (tested).
"""

from __future__ import annotations

from .layouts import offsets


def groups_for(n_m: int, n_s: int, d: int, n_theta: int) -> tuple:
    """``(name, width, meaning)`` of every trace group for arms of ``n_m`` and ``n_s`` joints,
    a task of ``d`` dimensions and ``n_theta`` logged parameter estimates."""
    return (
        ("t", 1, "time [s]"),
        ("qm", n_m, "master joint positions [rad or m]"),
        ("qdm", n_m, "master joint velocities [rad/s or m/s]"),
        ("qs", n_s, "slave joint positions [rad or m]"),
        ("qds", n_s, "slave joint velocities [rad/s or m/s]"),
        ("xm", d, "master task coordinates from home [m, rad]"),
        ("xs", d, "slave task coordinates from home"),
        ("vm", d, "master task velocity [m/s, rad/s]"),
        ("vs", d, "slave task velocity"),
        ("fh", d, "operator force on the master f_h [N, N m]"),
        ("fe", d, "slave force on the environment f_e [N, N m]"),
        ("fm", d, "master command, task wrench applied over the tick [N, N m]"),
        ("fs", d, "slave command, task wrench applied over the tick [N, N m]"),
        ("am", d, "master commanded acceleration sent to the slave [m/s^2, rad/s^2]"),
        ("S", d, "slave sliding variable [m/s, rad/s]"),
        ("xr", d, "master reference position [m, rad]"),
        ("theta", n_theta, "master parameter estimate theta_hat (base parameters)"),
    )


def column_offsets(n_m: int, n_s: int, d: int, n_theta: int) -> tuple[dict[str, int], int]:
    """``({group: first column}, number of columns)``."""
    return offsets(groups_for(n_m, n_s, d, n_theta))


def column_names_for(n_m: int, n_s: int, d: int, n_theta: int) -> list[str]:
    """``t``, then ``<group>_<i>`` for every column (``xm_0`` also for a group of width one,
    as on a 1-DOF axis: a group is read as shape (n, width), never squeezed)."""
    names = []
    for name, width, _ in groups_for(n_m, n_s, d, n_theta):
        names.extend([name] if name == "t" else [f"{name}_{i}" for i in range(width)])
    return names
