"""Packed signal layouts shared by every controller pair and the compiled loop.

Master controller inputs (float64, 21)::

    [0:3] x_m [m, m, rad]   [3:6] xd_m   [6:9] q_m [rad]   [9:12] qd_m [rad/s]
    [12:15] f_h [N, N, N m] [15:18] x_s received   [18:21] f_e received

Master outputs (6): ``[0:3] f_m`` task wrench commanded [N, N, N m], ``[3:6] a_m`` commanded
task acceleration sent to the slave [m/s^2].

Slave controller inputs (24)::

    [0:3] x_s  [3:6] xd_s  [6:9] q_s  [9:12] qd_s  [12:15] f_e
    [15:18] x_m received   [18:21] xd_m received   [21:24] a_m received

Slave outputs (6): ``[0:3] f_s`` task wrench commanded, ``[3:6] S`` sliding variable [m/s]
(zero for controllers without one).

Controller state arrays have ``N_MASTER_STATE`` and ``N_SLAVE_STATE`` entries; each controller
documents the part it uses. ``[0:6]`` of the master state is always the parameter estimate
``theta_hat`` (logged as ``theta_0..5``), ``[6:9]`` its reference position (logged as ``xr``).
"""

N_MASTER_IN = 21
N_MASTER_OUT = 6
N_SLAVE_IN = 24
N_SLAVE_OUT = 6
N_MASTER_STATE = 16
N_SLAVE_STATE = 8
