"""Position-force bilateral control in task space.

The slave is a position servo on the master's task position; the master reflects the measured
environment force, scaled by ``k_f``. With ``f_e`` the force of the slave on the environment
(the environment pushes back on the slave with ``-f_e``)::

    f_m = -k_f f_e - B_m xd_m                                       (master)
    u_s = K_p (x_m - x_s) + K_d (xd_m - xd_s)                       (slave)
    f_s = compensated(u_s)   (``"none"``, ``"coriolis"`` or ``"inverse-dynamics"``, see
                              :data:`bilateral.controllers.common.COMPENSATIONS`)

The master uses no model: in steady state the operator holds ``f_h = k_f f_e``. Known answer
(tested): with ``f_e = 0`` and ``B_m = 0`` the master command is zero and the master arm moves
exactly as the free arm under the operator's force alone.

The master's packed parameters are laid out by :data:`MASTER_PARAMS`, the slave's by
:data:`SLAVE_PARAMS` (both listed below, generated from their declarations). The master's state
holds the nominal ``theta`` (logged only) and ``x_r = x_m``; the slave's is unused.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit
from pydantic import field_validator

from ..plants import initial_task_state
from ..specs import Matrix, Spec, VectorOrScalar, finite, nonnegative3, spd
from .registry import (
    BuiltControllers, ControllerPair, ControllerTable, register_controller_pair,
)
from ..validation import as_array, as_matrix3
from .common import (
    COMPENSATION_MODE, MODEL_GROUPS, Compensation, compensation_code, master_state_with_model,
    model_values, nonnegative_diagonal, servo_command_into,
)
from ..modes import UNSET
from .layout import N_SLAVE_STATE, Layout, with_layouts
from .vectors import (
    ZERO3, master_input_values, mv3, scale3, slave_input_views, sub3, write_master, write_slave,
)

MASTER_PARAMS = Layout("position-force master parameters", (
    ("k_f", 1, "force-scaling gain k_f [-]"),
    ("b", 9, "the master's local damping B_m, diagonal 3x3 row-major [N s/m]"),
))
"""The master's packed parameters (``master_packed`` of :class:`PositionForce`)."""

SLAVE_PARAMS = Layout("position-force slave parameters", (
    ("kp", 9, "position gain K_p, 3x3 row-major [N/m] (rotational axis [N m/rad])"),
    ("kd", 9, "velocity gain K_d, 3x3 row-major [N s/m] (rotational axis [N m s/rad])"),
    ("M_n_inv", 9, "M_n^-1, 3x3 row-major [1/kg]"),
    *MODEL_GROUPS,
))
"""The slave's packed parameters (``slave_packed`` of :class:`PositionForce`)."""

_M_KF, _M_B = MASTER_PARAMS.offset["k_f"], MASTER_PARAMS.offset["b"]
N_MASTER_PARAMS = MASTER_PARAMS.size
_P = SLAVE_PARAMS.offset
_KP, _KD, _MNI = _P["kp"], _P["kd"], _P["M_n_inv"]
_THETA, _KIN = _P["theta"], _P["lengths"]
_SERVO = (_KP, _KD, -1, _MNI, _THETA, _KIN)   # servo_command_into's offsets: no damping term
N_SLAVE_PARAMS = SLAVE_PARAMS.size

COMPENSATION = UNSET  # the slave step's mode (COMPENSATION_MODE): unset in the template


@dataclass(frozen=True)
class PositionForce:
    """Parameters of the position-force pair.

    Parameters
    ----------
    kp : float, array-like (3,) or (3, 3)
        Slave position gain ``K_p`` [N/m] (rotational axis [N m/rad]); symmetric positive
        definite.
    kd : float, array-like (3,) or (3, 3)
        Slave velocity gain ``K_d`` [N s/m]; symmetric positive definite.
    k_f : float
        Force-scaling gain [-]: the master applies ``-k_f f_e``. 1 reflects the force as
        measured; 0 leaves the master free.
    b_m : float or array-like, shape (3,)
        Local damping of the master [N s/m], diagonal, >= 0.
    compensation : {"none", "coriolis", "inverse-dynamics"}
        How the slave's ``u_s`` becomes its command.
    M_n : float, array-like (3,) or (3, 3)
        The slave's apparent inertia under ``"inverse-dynamics"`` [kg]; symmetric positive
        definite.
    theta_m, theta_s : array-like, shape (6,)
        Nominal base parameters [kg m^2] (the master's is only logged).
    lengths_s : array-like, shape (3,)
        The slave's link lengths [m].

    Attributes
    ----------
    master_packed, slave_packed : ndarray
        Each side's parameters, laid out by :data:`MASTER_PARAMS`, :data:`SLAVE_PARAMS`.
    modes : dict of str to int
        The code of :data:`~.common.COMPENSATION_MODE` (the slave's).
    """

    kp: object
    kd: object
    k_f: float
    b_m: object
    compensation: str
    M_n: object
    theta_m: object
    theta_s: object
    lengths_s: object
    master_packed: np.ndarray = field(init=False, repr=False, compare=False)
    slave_packed: np.ndarray = field(init=False, repr=False, compare=False)
    modes: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "modes", {COMPENSATION_MODE.name:
                                           compensation_code(self.compensation)})
        pm = MASTER_PARAMS.pack(k_f=float(as_array("k_f", self.k_f, ())),
                                b=nonnegative_diagonal("b_m", self.b_m))
        kp = as_matrix3("kp", self.kp, spd=True)
        kd = as_matrix3("kd", self.kd, spd=True)
        mn = as_matrix3("M_n", self.M_n, spd=True)
        ps = SLAVE_PARAMS.pack(kp=kp, kd=kd, M_n_inv=np.linalg.inv(mn),
                               **model_values(self.theta_s, self.lengths_s))
        object.__setattr__(self, "master_packed", pm)
        object.__setattr__(self, "slave_packed", ps)

    def master_initial_state(self, x0) -> np.ndarray:
        """Master state at ``t = 0``: the nominal ``theta`` (logged only), ``x_m`` [m]."""
        return master_state_with_model(self.theta_m, x0)

    def slave_initial_state(self) -> np.ndarray:
        """Slave state at ``t = 0`` (unused): zeros."""
        return np.zeros(N_SLAVE_STATE)


@njit(cache=True)
def position_force_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the force-reflecting master: writes ``f_m`` and ``a_m = 0`` into ``out``."""
    x, xd, _, _, _, _, fe = master_input_values(inputs)
    write_master(out, state, sub3(scale3(-p[_M_KF], fe), mv3(p, _M_B, xd)), ZERO3, x)


@njit(cache=True)
def position_force_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the position-servo slave: writes ``f_s`` and ``S = 0`` into ``out``."""
    if COMPENSATION == UNSET:
        raise ValueError("the position-force slave step is a template: bind its mode "
                         "(PositionForce.modes, bilateral.modes.bind_modes)")
    xs, xds, q, qd, _, xm, xdm, _ = slave_input_views(inputs)
    u = np.empty(3)
    f = np.empty(3)
    servo_command_into(COMPENSATION, xm, xs, xdm, xds, q, qd, p, _SERVO, u, f)
    write_slave(out, f, ZERO3)


# ------------------------------------------------------------------ registration


class PositionForceSpec(Spec):
    """``[controllers.position_force]``: position servo slave, force-reflecting master
    (``bilateral.controllers.position_force``).

    ``kp`` [N/m], ``kd`` [N s/m] the slave's PD gains (SPD); ``k_f`` force scaling [-] (the
    master applies ``-k_f f_e``); ``b_m`` the master's local damping [N s/m] (>= 0);
    ``compensation``, ``M_n`` [kg] as for position-position (slave only). The defaults give the
    slave's servo ``M_n edd + kd ed + kp e = 0`` 10 rad/s and damping ratio 1, and the master
    the proposed master's damping ``B_d = 10`` (as for position-position).
    """

    kp: Matrix = 100.0
    kd: Matrix = 20.0
    k_f: float = 1.0
    b_m: VectorOrScalar = 10.0
    compensation: Compensation = "inverse-dynamics"
    M_n: Matrix = 1.0

    _m = field_validator("kp", "kd", "M_n")(classmethod(lambda cls, v: spd(v)))
    _b = field_validator("b_m")(classmethod(lambda cls, v: nonnegative3(v)))
    _f = field_validator("k_f")(classmethod(lambda cls, v: finite(v)))


def build_position_force(scenario, master, slave, interaction) -> BuiltControllers:
    """The position-force pair of ``[controllers.position_force]``."""
    spec = scenario.controllers.position_force
    pair = PositionForce(spec.kp, spec.kd, spec.k_f, spec.b_m, spec.compensation, spec.M_n,
                         master.nominal.theta, slave.nominal.theta, slave.nominal.kin)
    xm0, _, _ = initial_task_state(scenario, master, slave)
    return BuiltControllers(pair.master_packed, pair.master_initial_state(xm0),
                            pair.slave_packed, pair.slave_initial_state(), pair, pair,
                            slave_modes=pair.modes)


POSITION_FORCE = register_controller_pair(ControllerPair(
    name="position-force",
    summary="position servo slave, force-reflecting master",
    reads={"position_force": None},
    build=build_position_force,
    master_step=position_force_master_step,
    slave_step=position_force_slave_step,
    tables=(ControllerTable("position_force", PositionForceSpec, "position-force gains"),),
    docs="docs/baselines.md",
    module=__name__,
    slave_modes=(COMPENSATION_MODE,),
))


__doc__ = with_layouts(__doc__, MASTER_PARAMS, SLAVE_PARAMS)
