"""Position-position (symmetric PD coupling) bilateral control in task space.

The classic architecture: master and slave are tied by a virtual spring-damper between their
task positions; no force is measured. With ``e = x_s - x_m``::

    u_m = K_p e + K_d (xd_s_est - xd_m) - B_m xd_m        (on the master)
    u_s = -K_p e - K_d (xd_s - xd_m) - B_s xd_s           (on the slave)

and each wrench becomes the arm command under ``compensation`` (see
:data:`bilateral.controllers.common.COMPENSATIONS`): ``"none"`` ``f = u``; ``"coriolis"``
``f = u + Chat_x xd``; ``"inverse-dynamics"`` (default) ``f = Mhat_x M_n^-1 u + Chat_x xd``,
so that with exact models each arm responds to ``u`` as the constant inertia ``M_n``.

The slave-to-master packet carries only ``x_s`` (and ``f_e``, unused here), so the master
estimates ``xd_s_est`` by a backward difference of the received ``x_s`` (half a tick late).

Known answer (tested): with exact models, ``"inverse-dynamics"``, ``B_m = B_s = 0``, no operator
or environment force and ``M_n = m I``, the error obeys ``m edd + 2 K_d ed + 2 K_p e = 0`` and the
midpoint ``(x_m + x_s) / 2`` moves at constant velocity: two equal masses joined by a
spring-damper.

Master and slave pack their parameters alike, by :data:`PARAMS` (listed below, generated from
its declaration). The master's state holds the nominal ``theta`` (logged only), ``x_r = x_m``
and the differentiator's slots (:data:`~.common.RECEIVED`); the slave's is unused.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit
from pydantic import field_validator

from ..plants import initial_task_state
from ..specs import Matrix, Spec, VectorOrScalar, nonnegative3, spd
from .registry import (
    BuiltControllers, ControllerPair, ControllerTable, register_controller_pair,
)
from ..validation import as_matrix3
from .common import (
    COMPENSATION_MODE, MODEL_GROUPS, Compensation, compensation_code, master_state_with_model,
    model_values, nonnegative_diagonal, received_derivatives_into, servo_command_into,
)
from ..modes import UNSET
from .layout import N_SLAVE_STATE, Layout, with_layouts
from .vectors import ZERO3, master_input_views, mv3, slave_input_views, write_master, write_slave

PARAMS = Layout("position-position parameters, master and slave alike", (
    ("kp", 9, "coupling stiffness K_p, 3x3 row-major [N/m] (rotational axis [N m/rad])"),
    ("kd", 9, "coupling damping K_d, 3x3 row-major [N s/m] (rotational axis [N m s/rad])"),
    ("b", 9, "the side's local damping B_m or B_s, diagonal 3x3 row-major [N s/m]"),
    ("M_n_inv", 9, "M_n^-1, 3x3 row-major [1/kg]"),
    *MODEL_GROUPS,
))
"""The packed parameters of either side (``master_packed``, ``slave_packed`` of
:class:`PositionPosition`)."""

_P = PARAMS.offset
_KP, _KD, _B, _MNI = _P["kp"], _P["kd"], _P["b"], _P["M_n_inv"]
_THETA, _KIN = _P["theta"], _P["lengths"]
_SERVO = (_KP, _KD, _B, _MNI, _THETA, _KIN)   # the offsets servo_command_into reads
N_PARAMS = PARAMS.size

COMPENSATION = UNSET  # both steps' mode (COMPENSATION_MODE): unset in the template


@dataclass(frozen=True)
class PositionPosition:
    """Parameters of the position-position pair.

    Parameters
    ----------
    kp : float, array-like (3,) or (3, 3)
        Coupling stiffness ``K_p`` [N/m] (rotational axis [N m/rad]); symmetric positive
        definite.
    kd : float, array-like (3,) or (3, 3)
        Coupling damping ``K_d`` [N s/m]; symmetric positive definite.
    b_m, b_s : float or array-like, shape (3,)
        Local damping ``B_m``, ``B_s`` of each arm [N s/m], diagonal, >= 0.
    compensation : {"none", "coriolis", "inverse-dynamics"}
        How ``u`` becomes the arm command (module doc).
    M_n : float, array-like (3,) or (3, 3)
        Apparent inertia under ``"inverse-dynamics"`` [kg]; symmetric positive definite.
    theta_m, theta_s : array-like, shape (6,)
        Nominal base parameters of master and slave [kg m^2].
    lengths_m, lengths_s : array-like, shape (3,)
        Link lengths [m].

    Attributes
    ----------
    master_packed, slave_packed : ndarray
        Each side's parameters, laid out by :data:`PARAMS`.
    modes : dict of str to int
        The code of :data:`~.common.COMPENSATION_MODE`, both sides'.
    """

    kp: object
    kd: object
    b_m: object
    b_s: object
    compensation: str
    M_n: object
    theta_m: object
    theta_s: object
    lengths_m: object
    lengths_s: object
    master_packed: np.ndarray = field(init=False, repr=False, compare=False)
    slave_packed: np.ndarray = field(init=False, repr=False, compare=False)
    modes: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "modes", {COMPENSATION_MODE.name:
                                           compensation_code(self.compensation)})
        for side, b, theta, lengths in (("master", self.b_m, self.theta_m, self.lengths_m),
                                        ("slave", self.b_s, self.theta_s, self.lengths_s)):
            kp = as_matrix3("kp", self.kp, spd=True)
            kd = as_matrix3("kd", self.kd, spd=True)
            b = nonnegative_diagonal("b_m" if side == "master" else "b_s", b)
            mn = as_matrix3("M_n", self.M_n, spd=True)
            p = PARAMS.pack(kp=kp, kd=kd, b=b, M_n_inv=np.linalg.inv(mn),
                            **model_values(theta, lengths))
            object.__setattr__(self, f"{side}_packed", p)

    def master_initial_state(self, x0, xs0, xds0) -> np.ndarray:
        """Master state at ``t = 0``: nominal ``theta``, ``x_m`` [m], the received ``x_s`` [m]
        and ``xd_s`` [m/s] the differentiator starts from."""
        return master_state_with_model(self.theta_m, x0, xs0, xds0)

    def slave_initial_state(self) -> np.ndarray:
        """Slave state at ``t = 0`` (unused): zeros."""
        return np.zeros(N_SLAVE_STATE)


@njit(cache=True)
def position_position_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the position-position master: writes ``f_m`` and ``a_m`` into ``out``.

    ``a_m`` is ``M_n^-1 u_m`` under ``"inverse-dynamics"`` and 0 otherwise (the slave does not
    use it). The state's :data:`~.common.RECEIVED` slots: the differentiator of the received
    ``x_s``.
    """
    if COMPENSATION == UNSET:
        raise ValueError("a position-position step is a template: bind its mode "
                         "(PositionPosition.modes, bilateral.modes.bind_modes)")
    x, xd, q, qd, _, xs, _ = master_input_views(inputs)
    vs = np.empty(3)
    acc = np.empty(3)
    u = np.empty(3)
    f = np.empty(3)
    received_derivatives_into(state, xs, dt, vs, acc)
    servo_command_into(COMPENSATION, xs, x, vs, xd, q, qd, p, _SERVO, u, f)
    write_master(out, state, f, mv3(p, _MNI, u) if COMPENSATION == 2 else ZERO3, x)


@njit(cache=True)
def position_position_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the position-position slave: writes ``f_s`` and ``S = 0`` into ``out``."""
    if COMPENSATION == UNSET:
        raise ValueError("a position-position step is a template: bind its mode "
                         "(PositionPosition.modes, bilateral.modes.bind_modes)")
    xs, xds, q, qd, _, xm, xdm, _ = slave_input_views(inputs)
    u = np.empty(3)
    f = np.empty(3)
    servo_command_into(COMPENSATION, xm, xs, xdm, xds, q, qd, p, _SERVO, u, f)
    write_slave(out, f, ZERO3)


# ------------------------------------------------------------------ registration


class PositionPositionSpec(Spec):
    """``[controllers.position_position]``: symmetric PD coupling
    (``bilateral.controllers.position_position``).

    ``kp`` coupling stiffness [N/m], ``kd`` coupling damping [N s/m] (scalar, diagonal or 3x3,
    SPD); ``b_m``, ``b_s`` local damping of each arm [N s/m] (>= 0); ``compensation`` how the
    nominal model is used; ``M_n`` apparent inertia under ``"inverse-dynamics"`` [kg]. The
    defaults give the tracking error ``M_n edd + 2 kd ed + 2 kp e = 0`` a natural frequency of
    10 rad/s and damping ratio 1, and the master the damping of the proposed master's target
    impedance (``B_d = 10``), without which the paper's active operator drives it into its
    singularity.
    """

    kp: Matrix = 50.0
    kd: Matrix = 10.0
    b_m: VectorOrScalar = 10.0
    b_s: VectorOrScalar = 0.0
    compensation: Compensation = "inverse-dynamics"
    M_n: Matrix = 1.0

    _m = field_validator("kp", "kd", "M_n")(classmethod(lambda cls, v: spd(v)))
    _b = field_validator("b_m", "b_s")(classmethod(lambda cls, v: nonnegative3(v)))


def build_position_position(scenario, master, slave, interaction) -> BuiltControllers:
    """The position-position pair of ``[controllers.position_position]``."""
    spec = scenario.controllers.position_position
    pair = PositionPosition(spec.kp, spec.kd, spec.b_m, spec.b_s, spec.compensation, spec.M_n,
                            master.nominal.theta, slave.nominal.theta, master.nominal.kin,
                            slave.nominal.kin)
    xm0, xs0, xds0 = initial_task_state(scenario, master, slave)
    return BuiltControllers(pair.master_packed, pair.master_initial_state(xm0, xs0, xds0),
                            pair.slave_packed, pair.slave_initial_state(), pair, pair,
                            master_modes=pair.modes, slave_modes=pair.modes)


POSITION_POSITION = register_controller_pair(ControllerPair(
    name="position-position",
    summary="symmetric PD coupling of the two task positions, no force measured",
    reads={"position_position": None},
    build=build_position_position,
    master_step=position_position_master_step,
    slave_step=position_position_slave_step,
    tables=(ControllerTable("position_position", PositionPositionSpec,
                            "position-position gains"),),
    docs="docs/baselines.md",
    module=__name__,
    master_modes=(COMPENSATION_MODE,),
    slave_modes=(COMPENSATION_MODE,),
))


__doc__ = with_layouts(__doc__, PARAMS)
