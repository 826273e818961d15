"""Lawrence's four-channel bilateral architecture in task space, transparency-optimal gains.

**Local linearisation.** Each arm is first made linear by inverse dynamics on its nominal model,
with its measured external force::

    f_m = Mhat_m(q_m) M_n^-1 (tau_m + f_h) + Chat_m xd_m - f_h   ->  M_n xdd_m = tau_m + f_h
    f_s = Mhat_s(q_s) M_n^-1 (tau_s - f_e) + Chat_s xd_s + f_e   ->  M_n xdd_s = tau_s - f_e

(exact with exact models), so both arms are the impedances ``Z_m = Z_s = M_n s`` of Lawrence
(1993) with the project's sign convention (``f_h`` pushes the master, ``f_e`` is what the slave
applies to the environment).

**Channels** (Lawrence 1993; local force feedback ``C_5``, ``C_6`` as in Hashtrudi-Zaad and
Salcudean 2002), in velocities ``V`` and forces ``F``::

    tau_m = -C_m V_m - C_4 V_s + C_6 F_h - C_2 F_e
    tau_s =  C_1 V_m - C_s V_s + C_3 F_h - C_5 F_e

with the local position controllers ``C_m = B_m + K_m / s``, ``C_s = B_s + K_s / s`` and the
transparency-optimal choice ``C_1 = Z_s + C_s``, ``C_4 = -(Z_m + C_m)``, ``C_2 = 1 + C_6``,
``C_3 = 1 + C_5`` (``C_5 = C_6 = 0``: Lawrence's ``C_2 = C_3 = 1``). In the time domain::

    a_m = xdd_s_est + M_n^-1 [B_m (xd_s_est - xd_m) + K_m (x_s - x_m) + (1 + C_6)(f_h - f_e)]
    a_s = a_m + M_n^-1 [B_s (xd_m - xd_s) + K_s (x_m - x_s) + (1 + C_5)(f_h - f_e)]

and then ``(Z_s + C_s)(V_s - V_m) = (1 + C_5)(F_h - F_e)``,
``(Z_m + C_m)(V_m - V_s) = (1 + C_6)(F_h - F_e)``: the error obeys::

    [(2 + C_5 + C_6) M_n s^2 + ((1 + C_6) B_s + (1 + C_5) B_m) s
     + (1 + C_6) K_s + (1 + C_5) K_m] e = 0

(for ``C_5 = C_6 = 0``: ``2 M_n edd + (B_m + B_s) ed + (K_m + K_s) e = 0``), so ``e -> 0`` and
``f_h -> f_e``: perfect transparency, the operator feels the environment and nothing else.

**What the sampled loop does.** In continuous time these equations leave the common motion
with zero inertia (``f_h = f_e`` becomes an algebraic constraint): the ideal four-channel system
is a differential-algebraic one. The master cannot see the slave's present acceleration; it
differentiates the received ``x_s`` twice (backward differences: ``xd_s_est`` half a tick late,
``xdd_s_est`` about one tick late). That delay closes the algebraic loop causally and leaves, in
place of the missing inertia, a jerk term of order ``M_n dt``: the common motion then rings at
about ``sqrt((2 + C_5 + C_6)(alpha_m + alpha_s) / (1.5 M_n dt))`` rad/s, lightly damped
(about 63 rad/s on ``paper-fig5`` at 1 kHz with the defaults, see ``docs/baselines.md``). When the
nominal masses *over*-estimate the true ones, the acceleration loop gains more than one and
diverges within a fraction of a second: this architecture needs a model that errs on the light
side (the plants of the paper's scenarios are heavier than the model).

**Channel packet.** The slave needs ``M_n a_m + C_3 f_h``; the master-to-slave packet carries
``(x_m, xd_m, a)``, so the master sends ``a = a_m + M_n^-1 C_3 f_h`` in the acceleration slot
(logged as ``am``): the ``C_1`` acceleration part and the ``C_3`` force channel together, in
acceleration units. With ``c5 = -1`` (``C_3 = 0``, the three-channel transparent variant) it is
``a_m`` itself.

**Layouts.** Master and slave pack their parameters alike, by :data:`PARAMS` (listed below,
generated from its declaration). The master's state holds the nominal ``theta`` (logged only),
``x_r = x_m`` and the differentiator's slots (:data:`~.common.RECEIVED`); the slave's is unused.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit
import math

from pydantic import field_validator, model_validator

from ..plants import initial_task_state
from ..specs import Matrix, Spec, spd
from .registry import (
    BuiltControllers, ControllerPair, ControllerTable, register_controller_pair,
)

from ..errors import ParameterError
from ..validation import as_array, as_matrix3
from .common import (
    MODEL_GROUPS, differences_into, master_state_with_model, model_of, model_values,
    model_wrench_into, mv, received_derivatives_into,
)
from .layout import N_SLAVE_STATE, Layout, with_layouts
from .vectors import (
    ZERO3, add3, master_input_views, mv3, scale3, slave_input_views, sub3, write_master,
    write_slave,
)

PARAMS = Layout("four-channel parameters, master and slave alike", (
    ("K", 9, "the side's local stiffness K_m or K_s, 3x3 row-major [N/m] (rotational axis "
             "[N m/rad])"),
    ("B", 9, "the side's local damping B_m or B_s, 3x3 row-major [N s/m] (rotational axis "
             "[N m s/rad])"),
    ("M_n", 9, "apparent inertia M_n of both linearised arms, 3x3 row-major [kg]"),
    ("M_n_inv", 9, "M_n^-1, 3x3 row-major [1/kg]"),
    ("c5", 1, "local force feedback C_5 of the slave, on f_e [-]"),
    ("c6", 1, "local force feedback C_6 of the master, on f_h [-]"),
    *MODEL_GROUPS,
))
"""The packed parameters of either side (``master_packed``, ``slave_packed`` of
:class:`FourChannel`)."""

_P = PARAMS.offset
_K, _B, _MN, _MNI = _P["K"], _P["B"], _P["M_n"], _P["M_n_inv"]
_C5, _C6 = _P["c5"], _P["c6"]
_THETA, _KIN = _P["theta"], _P["lengths"]
N_PARAMS = PARAMS.size


@dataclass(frozen=True)
class FourChannel:
    """Parameters of the four-channel pair.

    Parameters
    ----------
    K_m, B_m : float, array-like (3,) or (3, 3)
        The master's local position controller ``C_m = B_m + K_m / s``: stiffness [N/m],
        damping [N s/m] (rotational axis in rotational units); symmetric positive definite.
    K_s, B_s : float, array-like (3,) or (3, 3)
        The slave's ``C_s = B_s + K_s / s``, likewise.
    M_n : float, array-like (3,) or (3, 3)
        Apparent inertia of both linearised arms, ``Z_m = Z_s = M_n s`` [kg]; symmetric positive
        definite.
    c5, c6 : float
        Local force feedback ``C_5`` (slave, on ``f_e``) and ``C_6`` (master, on ``f_h``) [-],
        each >= -1 and not both -1; ``C_3 = 1 + c5``, ``C_2 = 1 + c6``.
    theta_m, theta_s : array-like, shape (6,)
        Nominal base parameters [kg m^2].
    lengths_m, lengths_s : array-like, shape (3,)
        Link lengths [m].
    """

    K_m: object
    B_m: object
    K_s: object
    B_s: object
    M_n: object
    c5: float
    c6: float
    theta_m: object
    theta_s: object
    lengths_m: object
    lengths_s: object
    master_packed: np.ndarray = field(init=False, repr=False, compare=False)
    slave_packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        c5 = float(as_array("c5", self.c5, ()))
        c6 = float(as_array("c6", self.c6, ()))
        for name, c in (("c5", c5), ("c6", c6)):
            if c < -1.0:
                raise ParameterError(f"{name}: expected a value >= -1 (C_{name[1]} local force "
                                     f"feedback), got {c}")
        if c5 == -1.0 and c6 == -1.0:
            raise ParameterError("c5, c6: expected at most one of them = -1 (with both, no force "
                                 "reaches either arm and the common motion is undetermined), "
                                 "got c5 = c6 = -1")
        for side, K, B, theta, lengths in (
                ("master", self.K_m, self.B_m, self.theta_m, self.lengths_m),
                ("slave", self.K_s, self.B_s, self.theta_s, self.lengths_s)):
            K = as_matrix3("K_m" if side == "master" else "K_s", K, spd=True)
            B = as_matrix3("B_m" if side == "master" else "B_s", B, spd=True)
            mn = as_matrix3("M_n", self.M_n, spd=True)
            p = PARAMS.pack(K=K, B=B, M_n=mn, M_n_inv=np.linalg.inv(mn), c5=c5, c6=c6,
                            **model_values(theta, lengths))
            object.__setattr__(self, f"{side}_packed", p)

    def master_initial_state(self, x0, xs0, xds0) -> np.ndarray:
        """Master state at ``t = 0``: nominal ``theta``, ``x_m`` [m], and the received ``x_s``
        [m] and ``xd_s`` [m/s] the differentiator starts from."""
        return master_state_with_model(self.theta_m, x0, xs0, xds0)

    def slave_initial_state(self) -> np.ndarray:
        """Slave state at ``t = 0`` (unused): zeros."""
        return np.zeros(N_SLAVE_STATE)


@njit(cache=True)
def four_channel_master_step(t, state, inputs, p, dt, out, meas):
    """One tick of the four-channel master: writes ``f_m`` and the packet's acceleration
    ``a_m + M_n^-1 (1 + c5) f_h`` into ``out``. The state's :data:`~.common.RECEIVED` slots:
    the differentiator of the received ``x_s``."""
    x, xd, q, qd, fh, xs, fe = master_input_views(inputs)
    vs = np.empty(3)
    acs = np.empty(3)
    w = np.empty(3)
    a = np.empty(3)
    f = np.empty(3)
    e = np.empty(3)
    ed = np.empty(3)
    received_derivatives_into(state, xs, dt, vs, acs)
    g6 = 1.0 + p[_C6]
    g3 = 1.0 + p[_C5]
    differences_into(xs, x, vs, xd, e, ed)
    for i in range(3):
        w[i] = mv(p, _B, ed, i) + mv(p, _K, e, i) + g6 * (fh[i] - fe[i])
    for i in range(3):
        a[i] = acs[i] + mv(p, _MNI, w, i)
    theta, kin = model_of(p, _THETA, _KIN)
    model_wrench_into(q, qd, xd, a, theta, kin, f)
    write_master(out, state, sub3(f, fh), add3(a, scale3(g3, mv3(p, _MNI, fh))), x)


@njit(cache=True)
def four_channel_slave_step(t, state, inputs, p, dt, out, meas):
    """One tick of the four-channel slave: writes ``f_s`` and ``S = 0`` into ``out``."""
    xs, xds, q, qd, fe, xm, xdm, am = slave_input_views(inputs)
    e = np.empty(3)
    ed = np.empty(3)
    w = np.empty(3)
    a = np.empty(3)
    f = np.empty(3)
    g3 = 1.0 + p[_C5]
    differences_into(xm, xs, xdm, xds, e, ed)
    for i in range(3):
        w[i] = mv(p, _B, ed, i) + mv(p, _K, e, i) - g3 * fe[i]
    for i in range(3):
        a[i] = am[i] + mv(p, _MNI, w, i)
    theta, kin = model_of(p, _THETA, _KIN)
    model_wrench_into(q, qd, xds, a, theta, kin, f)
    write_slave(out, add3(f, fe), ZERO3)


# ------------------------------------------------------------------ registration


class FourChannelSpec(Spec):
    """``[controllers.four_channel]``: Lawrence's four-channel architecture, transparency-optimal
    (``bilateral.controllers.four_channel``).

    ``K_m``, ``B_m`` and ``K_s``, ``B_s``: the local position controllers
    ``C_m = B_m + K_m / s``, ``C_s = B_s + K_s / s`` [N/m], [N s/m] (SPD); ``M_n`` apparent
    inertia of both linearised arms [kg]; ``c5``, ``c6`` local force feedback [-] (>= -1, not
    both -1), with ``C_3 = 1 + c5``, ``C_2 = 1 + c6``. Defaults: Lawrence's ``C_2 = C_3 = 1``
    and an error mode ``2 M_n edd + 40 ed + 200 e = 0`` (10 rad/s, damping ratio 1).
    """

    K_m: Matrix = 100.0
    B_m: Matrix = 20.0
    K_s: Matrix = 100.0
    B_s: Matrix = 20.0
    M_n: Matrix = 1.0
    c5: float = 0.0
    c6: float = 0.0

    _m = field_validator("K_m", "B_m", "K_s", "B_s", "M_n")(classmethod(lambda cls, v: spd(v)))

    @field_validator("c5", "c6")
    @classmethod
    def _c(cls, v):
        if not math.isfinite(v) or v < -1.0:
            raise ValueError(f"expected a finite value >= -1, got {v}")
        return v

    @model_validator(mode="after")
    def _not_both(self):
        if self.c5 == -1.0 and self.c6 == -1.0:
            raise ValueError("c5, c6: expected at most one of them = -1 (with both, no force "
                             "reaches either arm), got c5 = c6 = -1")
        return self


def build_four_channel(scenario, master, slave, interaction) -> BuiltControllers:
    """Lawrence's four-channel pair of ``[controllers.four_channel]``."""
    spec = scenario.controllers.four_channel
    pair = FourChannel(spec.K_m, spec.B_m, spec.K_s, spec.B_s, spec.M_n, spec.c5, spec.c6,
                       master.nominal.theta, slave.nominal.theta, master.nominal.kin,
                       slave.nominal.kin)
    xm0, xs0, xds0 = initial_task_state(scenario, master, slave)
    return BuiltControllers(pair.master_packed, pair.master_initial_state(xm0, xs0, xds0),
                            pair.slave_packed, pair.slave_initial_state(), pair, pair)


FOUR_CHANNEL = register_controller_pair(ControllerPair(
    name="four-channel",
    summary="Lawrence's four-channel architecture, transparency-optimal",
    reads={"four_channel": None},
    build=build_four_channel,
    master_step=four_channel_master_step,
    slave_step=four_channel_slave_step,
    tables=(ControllerTable("four_channel", FourChannelSpec, "four-channel gains"),),
    docs="docs/baselines.md",
    module=__name__,
))


__doc__ = with_layouts(__doc__, PARAMS)
