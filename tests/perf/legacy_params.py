"""The controllers' parameter layouts as the reference loop reads them: modes packed as floats.

Until the modes were compiled into the steps (:mod:`bilateral.modes`), the master's adaptation
law and projection and the slave's switching function travelled as float slots of the
parameter arrays. The reference loop (:mod:`.reference_loop`) is kept as it was, so it reads
these layouts, declared here as they were; :func:`legacy_master_params` and
:func:`legacy_slave_params` repack a scenario's arrays and modes into them.
"""

from __future__ import annotations

import numpy as np

from bilateral.controllers import master_impedance as mi
from bilateral.controllers import slave_sliding_mode as sm
from bilateral.controllers.common import IMPEDANCE_GROUPS, MODEL_GROUPS
from bilateral.controllers.layout import Layout
from bilateral.robots.planar3r_kernels import N_THETA

MASTER = Layout("master impedance parameters, modes as floats", (
    *IMPEDANCE_GROUPS,
    ("adaptation", 1, "index of the law in ADAPTATIONS [-]"),
    ("projection", 1, "1 to keep theta_hat in [theta_min, theta_max], 0 not to [-]"),
    ("gamma_inv", N_THETA * N_THETA, "Gamma^-1, 6x6 row-major"),
    ("lam", 9, "lambda, 3x3 row-major [1/s]"),
    ("lambda_r", 9, "Lambda_r, 3x3 row-major [1/s]"),
    ("k_d", 9, "K_D, 3x3 row-major [N s/m]"),
    ("theta_min", N_THETA, "lower bound of the projection box [kg m^2]"),
    ("theta_max", N_THETA, "upper bound of the projection box [kg m^2]"),
    ("lengths", 3, "link lengths [m]"),
))
SLAVE = Layout("sliding-mode impedance parameters, modes as floats", (
    *IMPEDANCE_GROUPS,
    ("k_g", 3, "switching gains [m/s^2]"),
    ("switching", 1, "index of the switching function in SWITCHINGS [-]"),
    ("phi", 1, "boundary-layer width [m/s]"),
    *MODEL_GROUPS,
))

_M, _S = MASTER.offset, SLAVE.offset
_MDI, _BD, _KD = _M["M_d_inv"], _M["B_d"], _M["K_d"]
_MODE, _PROJ = _M["adaptation"], _M["projection"]
_GI, _LAM, _LR, _KDD = _M["gamma_inv"], _M["lam"], _M["lambda_r"], _M["k_d"]
_TMIN, _TMAX, _KIN = _M["theta_min"], _M["theta_max"], _M["lengths"]
_S_MDI, _S_BD, _S_KD, _KG = _S["M_d_inv"], _S["B_d"], _S["K_d"], _S["k_g"]
_SW, _PHI, _THETA, _S_KIN = _S["switching"], _S["phi"], _S["theta"], _S["lengths"]


def _repack(legacy: Layout, layout: Layout, p: np.ndarray, **modes) -> np.ndarray:
    values = {name: p[layout.slice(name)] for name, _, _ in layout.groups}
    return legacy.pack(**values, **modes)


def legacy_master_params(run) -> np.ndarray:
    """The master's parameters of ``run`` (a :class:`~bilateral.simulate.PackedRun` of the
    proposed pair) laid out by :data:`MASTER`."""
    modes = dict(run.modes[0])
    return _repack(MASTER, mi.PARAMS, run.master_params,
                   adaptation=float(modes[mi.ADAPTATION_MODE.name]),
                   projection=float(modes[mi.PROJECTION_MODE.name]))


def legacy_slave_params(run) -> np.ndarray:
    """The slave's parameters of ``run`` laid out by :data:`SLAVE`."""
    return _repack(SLAVE, sm.PARAMS, run.slave_params,
                   switching=float(dict(run.modes[1])[sm.SWITCHING_MODE.name]))
