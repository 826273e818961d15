"""Count the floating-point operations of one control tick of the compiled loop.

Runs the Python source of every kernel a tick executes (``py_func`` of the numba functions)
on a float type that counts its operations, for the paper's pair with one RK4 substep and an
ideal channel. Run it in its own process: it rebinds the kernels' globals.

    python bench/flops.py            # prints JSON
"""

from __future__ import annotations

import json
import math
import sys
from collections import Counter

import numpy as np

COUNT: Counter = Counter()


class F(float):
    """A float that counts ``+ - * /`` (and the unary minus, which is not a flop)."""

    def _op(kind):
        def f(self, other):
            COUNT[kind] += 1
            return F(getattr(float, f"__{name}__")(self, other))
        name = {"add": "add", "sub": "sub", "mul": "mul", "div": "truediv"}[kind]
        return f

    def _rop(kind):
        name = {"add": "radd", "sub": "rsub", "mul": "rmul", "div": "rtruediv"}[kind]

        def f(self, other):
            COUNT[kind] += 1
            return F(getattr(float, f"__{name}__")(self, other))
        return f

    __add__, __radd__ = _op("add"), _rop("add")
    __sub__, __rsub__ = _op("sub"), _rop("sub")
    __mul__, __rmul__ = _op("mul"), _rop("mul")
    __truediv__, __rtruediv__ = _op("div"), _rop("div")

    def __neg__(self):
        return F(-float(self))


class _Math:
    pi = math.pi
    nan = math.nan

    @staticmethod
    def sin(x):
        COUNT["sin"] += 1
        return F(math.sin(x))

    @staticmethod
    def cos(x):
        COUNT["cos"] += 1
        return F(math.cos(x))

    @staticmethod
    def sqrt(x):
        COUNT["sqrt"] += 1
        return F(math.sqrt(x))

    isfinite = staticmethod(math.isfinite)


def _unjit(modules):
    from numba.core.registry import CPUDispatcher

    for mod in modules:
        for name, obj in list(vars(mod).items()):
            if isinstance(obj, CPUDispatcher):
                setattr(mod, name, obj.py_func)
        if hasattr(mod, "math"):
            mod.math = _Math


def count_tick() -> dict:
    import bilateral
    from bilateral.loop import planar_plant as loop
    from bilateral.controllers import master_impedance, slave_sliding_mode, vectors
    from bilateral.interaction import models, paper
    from bilateral.robots import planar3r_kernels, task_space_kernels
    from bilateral.simulate import pack_scenario

    scenario = bilateral.load_scenario("paper-fig4")
    r = pack_scenario(scenario)
    trace = bilateral.simulate(scenario)
    row = trace.data[1000]  # a state in the middle of the run
    _unjit([loop, planar3r_kernels, task_space_kernels, models, paper, master_impedance,
            slave_sliding_mode, vectors])
    # the plant kernels' force stubs, bound to the paper's models (as the assembly does)
    loop.operator_force = paper.paper_operator_force
    # the steps' modes, bound as bilateral.modes.bind_modes binds them
    for mod, modes in ((master_impedance, r.modes[0]), (slave_sliding_mode, r.modes[1])):
        for name, code in modes:
            setattr(mod, name, code)
    loop.environment_force = paper.paper_environment_force

    def tup(a):
        return tuple(F(v) for v in a)

    par = (tup(r.kin_m), tup(r.theta_m), tup(r.xhome_m), tup(r.kin_s), tup(r.theta_s),
           tup(r.xhome_s), tup(r.op_params), tup(r.env_params))
    y = tup(row[1:13])
    dt = F(r.dt)
    h, h2, h6 = dt / 1, F(0.5) * dt, dt / F(6.0)
    COUNT.clear()
    # measurement: its kinematics were computed at the end of the previous tick (below)
    tr_m, jac_m, xm, xdm = loop.arm_task(*y[0:6], par[0], par[2])
    tr_s, jac_s, xs, xds = loop.arm_task(*y[6:12], par[3], par[5])
    kin_part = dict(COUNT)
    COUNT.clear()
    t = F(1.0)
    alpha = paper.paper_drive(t, par[6])
    alpha_one = dict(COUNT)
    COUNT.clear()
    fh = paper.paper_operator_force(alpha, xm, xdm, par[6])
    fe = paper.paper_environment_force(t, xs, xds, par[7])
    L_m = loop.mass_factor(par[1], tr_m)
    L_s = loop.mass_factor(par[4], tr_s)
    # controllers (object arrays of counting floats)
    mi = np.array([*xm, *xdm, *y[0:6], *fh, *xs, *fe], dtype=object)
    si = np.array([*xs, *xds, *y[6:12], *fe, *xm, *xdm, F(0.1), F(0.2), F(0.3)], dtype=object)
    mstate = np.array([F(v) for v in row[49:52].tolist() * 2] + [F(0.0)] * 10, dtype=object)
    mstate[0:6] = [F(v) for v in r.master_state0[0:6]]
    mp = np.array([F(v) for v in r.master_params], dtype=object)
    sp = np.array([F(v) for v in r.slave_params], dtype=object)
    mout = np.array([F(0.0)] * 6, dtype=object)
    sout = np.array([F(0.0)] * 6, dtype=object)
    sstate = np.array([F(0.0)] * 8, dtype=object)
    before = dict(COUNT)
    master_impedance.master_impedance_step_trig(t, mstate, mi, mp, dt, mout, tr_m)
    slave_sliding_mode.sliding_mode_step_trig(t, sstate, si, sp, dt, sout, tr_s)
    ctrl = {k: COUNT[k] - before.get(k, 0) for k in COUNT}
    tau_m = loop.joint_torque(jac_m, tuple(mout[0:3]))
    tau_s = loop.joint_torque(jac_s, tuple(sout[0:3]))
    q1m = loop.master_qdd_factored(par[1], tr_m, L_m, jac_m, fh, *y[3:6], tau_m)
    q1s = loop.slave_qdd_factored(par[4], tr_s, L_s, jac_s, fe, *y[9:12], tau_s)
    ts = t + 0 * h
    _ = ts + F(0.5) * h, ts + h
    before = dict(COUNT)
    loop.rk4_step(y, q1m, q1s, t, alpha, t, alpha, h, h2, h6, tau_m, tau_s, par)
    rk = {k: COUNT[k] - before.get(k, 0) for k in COUNT}
    total = Counter(COUNT)
    for k, v in kin_part.items():
        total[k] += v
    # alpha_0 is evaluated at each distinct stage time: t + h/2 and t + h per tick (t + h is
    # the next tick's t unless the two roundings differ)
    n = r.n_steps
    distinct = sum(1 for k in range(n) if (k * r.dt) + r.dt != (k + 1) * r.dt)
    alpha_per_tick = 2 + distinct / n
    for k, v in alpha_one.items():
        total[k] += v * alpha_per_tick
    flops = total["add"] + total["sub"] + total["mul"] + total["div"] + total["sqrt"]
    return {
        "add_sub": total["add"] + total["sub"], "mul": total["mul"], "div": total["div"],
        "sqrt": total["sqrt"], "sin": total["sin"], "cos": total["cos"],
        "flops_arith": flops, "alpha_evaluations_per_tick": alpha_per_tick,
        "controllers": {k: ctrl.get(k, 0) for k in ("add", "sub", "mul", "div", "sin", "cos")},
        "rk4_stages_2_4": {k: rk.get(k, 0) for k in ("add", "sub", "mul", "div", "sqrt", "sin",
                                                     "cos")},
    }


if __name__ == "__main__":
    json.dump(count_tick(), sys.stdout, indent=1)
    sys.stdout.write("\n")
