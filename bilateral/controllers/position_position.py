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
from .common import Compensation

from .common import (
    compensated_wrench_into,
    compensation_code,
    master_state_with_model,
    mv,
    pack_matrix,
    pack_model,
    pack_nonnegative_diagonal,
    received_derivatives_into,
)

# packed layout, master and slave alike
_KP, _KD, _B, _MNI = 0, 9, 18, 27
_MODE = 36
_THETA = 37
_KIN = 43
N_PARAMS = 46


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

    def __post_init__(self):
        for side, b, theta, lengths in (("master", self.b_m, self.theta_m, self.lengths_m),
                                        ("slave", self.b_s, self.theta_s, self.lengths_s)):
            p = np.zeros(N_PARAMS)
            pack_matrix(p, _KP, "kp", self.kp)
            pack_matrix(p, _KD, "kd", self.kd)
            pack_nonnegative_diagonal(p, _B, "b_m" if side == "master" else "b_s", b)
            mn = pack_matrix(p, _MNI, "M_n", self.M_n)
            p[_MNI:_MNI + 9] = np.linalg.inv(mn).ravel()
            p[_MODE] = compensation_code(self.compensation)
            pack_model(p, _THETA, _KIN, theta, lengths)
            object.__setattr__(self, f"{side}_packed", p)

    def master_initial_state(self, x0, xs0, xds0) -> np.ndarray:
        """Master state at ``t = 0``: nominal ``theta``, ``x_m`` [m], the received ``x_s`` [m]
        and ``xd_s`` [m/s] the differentiator starts from."""
        return master_state_with_model(self.theta_m, x0, xs0, xds0)

    def slave_initial_state(self) -> np.ndarray:
        """Slave state at ``t = 0`` (unused): zeros."""
        from .layout import N_SLAVE_STATE

        return np.zeros(N_SLAVE_STATE)


@njit(cache=True)
def position_position_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the position-position master: writes ``f_m`` and ``a_m`` into ``out``.

    ``a_m`` is ``M_n^-1 u_m`` under ``"inverse-dynamics"`` and 0 otherwise (the slave does not
    use it). ``state[9:16]``: the differentiator of the received ``x_s``.
    """
    x = inputs[0:3]
    xd = inputs[3:6]
    q = inputs[6:9]
    qd = inputs[9:12]
    xs = inputs[15:18]
    vs = np.empty(3)
    acc = np.empty(3)
    e = np.empty(3)
    ed = np.empty(3)
    u = np.empty(3)
    f = np.empty(3)
    received_derivatives_into(state, xs, dt, vs, acc)
    for i in range(3):
        e[i] = xs[i] - x[i]
        ed[i] = vs[i] - xd[i]
    for i in range(3):
        u[i] = mv(p, _KP, e, i) + mv(p, _KD, ed, i) - mv(p, _B, xd, i)
    mode = int(p[_MODE])
    compensated_wrench_into(mode, q, qd, xd, u, p, _MNI, p[_THETA:_THETA + 6],
                            p[_KIN:_KIN + 3], f)
    for i in range(3):
        out[i] = f[i]
        out[3 + i] = mv(p, _MNI, u, i) if mode == 2 else 0.0
        state[6 + i] = x[i]


@njit(cache=True)
def position_position_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the position-position slave: writes ``f_s`` and ``S = 0`` into ``out``."""
    xs = inputs[0:3]
    xds = inputs[3:6]
    q = inputs[6:9]
    qd = inputs[9:12]
    xm = inputs[15:18]
    xdm = inputs[18:21]
    e = np.empty(3)
    ed = np.empty(3)
    u = np.empty(3)
    f = np.empty(3)
    for i in range(3):
        e[i] = xm[i] - xs[i]
        ed[i] = xdm[i] - xds[i]
    for i in range(3):
        u[i] = mv(p, _KP, e, i) + mv(p, _KD, ed, i) - mv(p, _B, xds, i)
    compensated_wrench_into(int(p[_MODE]), q, qd, xds, u, p, _MNI, p[_THETA:_THETA + 6],
                            p[_KIN:_KIN + 3], f)
    for i in range(3):
        out[i] = f[i]
        out[3 + i] = 0.0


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
                            pair.slave_packed, pair.slave_initial_state(), pair, pair)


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
))
