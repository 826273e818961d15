"""The optimised loop and kernels give the same bits as the straightforward ones.

The closed loop with sign switching is chaotic at the rounding level: with a delayed channel,
a change of one unit in the last place anywhere flips a sign of ``S`` some ticks later and the
traces part by O(1). So "equal to rounding" is only testable as "bit-identical", and every
comparison here is exact (``np.array_equal``), against the pre-optimisation implementation
kept in :mod:`tests.perf.reference_loop` or the library's array kernels, which the
optimisation left as they were.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import bilateral
from bilateral.controllers.registry import controller_pair
from bilateral.controllers.layout import (
    N_MASTER_IN, N_MASTER_OUT, N_MASTER_STATE, N_SLAVE_IN, N_SLAVE_OUT, N_SLAVE_STATE)
from bilateral.controllers.master_impedance import (
    impedance_acceleration, impedance_acceleration_into, master_impedance_step_trig)
from bilateral.controllers.slave_sliding_mode import sliding_mode_step_trig, switch_function
from bilateral.modes import bind_modes
from bilateral.interaction import models
from bilateral.interaction import ENVIRONMENTS, OPERATORS
from bilateral.loop import compiled_plant_rhs

plant_rhs_into = compiled_plant_rhs(OPERATORS.get("paper"), ENVIRONMENTS.get("paper"))
from bilateral.robots import planar3r_kernels as k
from bilateral.robots import task_space_kernels as ts
from bilateral.robots.planar3r import SINGULARITY_TOL
from bilateral.simulate import pack_scenario
from bilateral.trace_layout import N_COLUMNS

from .conftest import VARIANTS, variant
from .legacy_params import legacy_master_params, legacy_slave_params
from .reference_loop import (
    ref_environment_force_into, ref_impedance_acceleration_into, ref_master_impedance_step,
    ref_operator_force_into, ref_plant_rhs_into, ref_run_loop, ref_sliding_mode_step)

N_CASES = 200  # seeded random states per kernel; each comparison is exact


def _states(seed, n=N_CASES):
    """Joint states away from the singularity, as the loop sees them (|sin q2| >= 0.05)."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        q = rng.uniform(-math.pi, math.pi, 3)
        if abs(math.sin(q[1])) >= 0.05:
            out.append((q, rng.uniform(-3.0, 3.0, 3), rng.normal(size=3), rng.normal(size=3)))
    return out


@pytest.fixture(scope="module")
def arm():
    return pack_scenario(bilateral.load_scenario("paper-fig4"))


# --------------------------------------------------------------------------- kernels


def test_trig_kinematics_match_array_kernels(arm):
    for q, qd, _, _ in _states(1):
        tr = k.arm_trig(*q)
        px, py, *jac = k.pose_jacobian_trig(arm.kin_m, *tr[:6])
        fk = np.empty(3)
        k.forward_kinematics_into(q, arm.kin_m, fk)
        J = np.empty((3, 3))
        k.jacobian_into(q, arm.kin_m, J)
        assert (px, py) == (fk[0], fk[1])
        assert tuple(jac) == tuple(J[0:2].ravel())
        Jd = np.empty((3, 3))
        k.jacobian_dot_into(q, qd, arm.kin_m, Jd)
        assert k.jacobian_dot_trig(arm.kin_m, *tr[:6], *qd) == tuple(Jd[0:2].ravel())
        assert np.all(Jd[2] == 0.0)


def test_dynamics_match_array_kernels(arm):
    theta = arm.theta_m
    for q, qd, tau, _ in _states(2):
        tr = k.arm_trig(*q)
        M = np.empty((3, 3))
        k.mass_matrix_into(q, theta, M)
        assert k.mass_matrix_trig(theta, tr[7], tr[9], tr[11]) == tuple(M[np.triu_indices(3)])
        C = np.empty((3, 3))
        k.coriolis_matrix_into(q, qd, theta, np.empty((3, 3, 3)), C)
        # the array kernel's own product order: c[i, 0] qd0 + c[i, 1] qd1 + c[i, 2] qd2
        cqd = tuple(C[i, 0] * qd[0] + C[i, 1] * qd[1] + C[i, 2] * qd[2] for i in range(3))
        assert k.coriolis_vector_trig(theta, tr[6], tr[8], tr[10], *qd) == cqd
        x = np.empty(3)
        k.solve_spd3_into(M, tau, x)
        assert k.solve_spd3(*M[np.triu_indices(3)], *tau) == tuple(x)
        qdd = k.forward_dynamics(q, qd, tau, theta)
        assert k.forward_dynamics_trig(theta, *tr[6:], *qd, *tau) == tuple(qdd)
        L = k.mass_factor_trig(theta, tr[7], tr[9], tr[11])
        assert k.forward_dynamics_factored(theta, L, tr[6], tr[8], tr[10], *qd, *tau) \
            == tuple(qdd)


def test_regressors_match_array_kernels(arm):
    for q, qd, v, a in _states(3):
        tr = k.arm_trig(*q)
        assert k.regressor_trig(*tr[6:], *qd, *v, *a) == tuple(k.regressor(q, qd, v, a).ravel())
        J = k.jacobian(q, arm.kin_m)
        Ji = np.empty((3, 3))
        det = k.inv3_into(J, Ji)
        got = k.inv3(*J.ravel())
        assert got[0] == det and got[1:] == tuple(Ji.ravel())
        assert ts.task_regressor_tuple(*q, *qd, *v, *a, arm.kin_m) \
            == tuple(ts.task_regressor(q, qd, v, a, arm.kin_m).ravel())


def test_singular_inverse_is_nan():
    det, *inv = k.inv3(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 1.0, 1.0, 1.0)
    assert det == 0.0 and all(math.isnan(v) for v in inv)


def _packed_interaction(scenario=None):
    from bilateral.plants import build_interaction

    return build_interaction(scenario or bilateral.load_scenario("paper-fig4")).packed


def test_interaction_forces_match_reference(arm):
    from bilateral.interaction import paper

    p = _packed_interaction()
    sc = bilateral.load_scenario("paper-fig4")
    op, env = paper.build_paper_operator(sc), paper.build_paper_environment(sc)
    for i, (q, qd, x, xd) in enumerate(_states(4, 50)):
        t = 0.37 * i
        ref, got = np.empty(3), np.empty(3)
        ref_operator_force_into(t, x, xd, p, ref)
        models.operator_force_into(t, x, xd, p, got)
        assert np.array_equal(ref, got)
        assert models.operator_force_alpha(models.alpha_0_tuple(t, p), *x, *xd, p) == tuple(ref)
        ref_environment_force_into(x, xd, p, ref)
        models.environment_force_into(x, xd, p, got)
        assert np.array_equal(ref, got)
        assert models.environment_force_tuple(*x, *xd, p) == tuple(ref)
        # the registered parts, with their own parameter arrays, give the same bits
        ref_operator_force_into(t, x, xd, p, ref)
        assert paper.paper_operator_force(paper.paper_drive(t, op), tuple(x), tuple(xd),
                                          op) == tuple(ref)
        ref_environment_force_into(x, xd, p, ref)
        assert paper.paper_environment_force(t, tuple(x), tuple(xd), env) == tuple(ref)


# ----------------------------------------------------------------------- controllers


def _controller_inputs(seed, arm, n=N_CASES):
    rng = np.random.default_rng(seed)
    for q, qd, _, _ in _states(seed, n):
        mi = rng.normal(scale=0.2, size=N_MASTER_IN)
        mi[6:9], mi[9:12] = q, qd
        si = rng.normal(scale=0.2, size=N_SLAVE_IN)
        si[6:9], si[9:12] = q, qd
        yield mi, si


@pytest.mark.parametrize("name", ["fig4", "reference-law", "no-adaptation", "saturation"])
def test_controllers_match_reference(name):
    run = pack_scenario(variant(name))
    mstate = run.master_state0.copy()
    sstate = run.slave_state0.copy()
    rng = np.random.default_rng(5)
    mstate[0:6] *= 1.0 + 0.5 * rng.uniform(-1, 1, 6)  # away from theta0: projection active
    mstate[6:12] = rng.normal(scale=0.1, size=6)
    # the steps with the scenario's modes bound, by the function and through the pair's record
    master, slave = (bind_modes(master_impedance_step_trig, run.modes[0]),
                     bind_modes(sliding_mode_step_trig, run.modes[1]))
    master_rec, slave_rec = controller_pair(run.pair).steps(run.modes)
    mp_ref, sp_ref = legacy_master_params(run), legacy_slave_params(run)
    for mi, si in _controller_inputs(6, run):
        out_ref, out = np.empty(N_MASTER_OUT), np.empty(N_MASTER_OUT)
        st_ref, st = mstate.copy(), mstate.copy()
        ref_master_impedance_step(0.0, st_ref, mi, mp_ref, 1e-3, out_ref)
        master(0.0, st, mi, run.master_params, 1e-3, out, k.arm_trig(*mi[6:9]))
        assert np.array_equal(out, out_ref) and np.array_equal(st, st_ref)
        st2, out2 = mstate.copy(), np.empty(N_MASTER_OUT)
        master_rec(0.0, st2, mi, run.master_params, 1e-3, out2, k.arm_trig(*mi[6:9]))
        assert np.array_equal(out2, out) and np.array_equal(st2, st)
        out_ref, out = np.empty(N_SLAVE_OUT), np.empty(N_SLAVE_OUT)
        st_ref, st = sstate + 0.01, sstate + 0.01
        ref_sliding_mode_step(0.0, st_ref, si, sp_ref, 1e-3, out_ref)
        slave(0.0, st, si, run.slave_params, 1e-3, out, k.arm_trig(*si[6:9]))
        assert np.array_equal(out, out_ref) and np.array_equal(st, st_ref)
        st2, out2 = sstate + 0.01, np.empty(N_SLAVE_OUT)
        slave_rec(0.0, st2, si, run.slave_params, 1e-3, out2, k.arm_trig(*si[6:9]))
        assert np.array_equal(out2, out) and np.array_equal(st2, st)
    assert mstate.shape == (N_MASTER_STATE,) and sstate.shape == (N_SLAVE_STATE,)


def test_impedance_acceleration_forms_agree(arm):
    p = pack_scenario(bilateral.load_scenario("paper-fig4")).master_params
    for q, qd, v, a in _states(7, 50):
        ref, got = np.empty(3), np.empty(3)
        ref_impedance_acceleration_into(p, qd, v, a, ref)
        impedance_acceleration_into(p, qd, v, a, got)
        assert np.array_equal(ref, got)
        assert impedance_acceleration(p, qd, v, a) == tuple(ref)


def test_switch_function_unchanged():
    for s in (-1.0, -0.01, 0.0, 0.004, 2.0):
        assert switch_function(s, 0, 0.05) == (s > 0) - (s < 0)
        assert switch_function(s, 1, 0.05) == max(-1.0, min(1.0, s / 0.05))


# ------------------------------------------------------------------------ plant, loop


def test_plant_rhs_matches_reference(arm):
    rng = np.random.default_rng(8)
    work = (np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3, 3)),
            np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3))
    for (qm, qdm, tm, _), (qs, qds, tsl, _) in zip(_states(9, 100), _states(10, 100)):
        y = np.concatenate([qm, qdm, qs, qds])
        t = rng.uniform(0, 20)
        ref, got = np.empty(12), np.empty(12)
        ref_plant_rhs_into(t, y, tm, tsl, arm.kin_m, arm.theta_m, arm.xhome_m, arm.kin_s,
                           arm.theta_s, arm.xhome_s, _packed_interaction(), work, ref)
        plant_rhs_into(t, y, tm, tsl, arm.kin_m, arm.theta_m, arm.xhome_m, arm.kin_s,
                       arm.theta_s, arm.xhome_s, arm.op_params, arm.env_params, got)
        assert np.array_equal(ref, got)


def _reference_trace(scenario, ticks=None):
    r = pack_scenario(scenario)
    n = r.n_steps if ticks is None else ticks
    log = np.full((n // r.log_every + 1, N_COLUMNS), np.nan)
    rows, status, t_fail, y_last = ref_run_loop(
        n, r.dt, r.substeps, r.log_every, r.max_speed, SINGULARITY_TOL, r.y0,
        r.kin_m, r.theta_m, r.xhome_m, r.kin_s, r.theta_s, r.xhome_s,
        _packed_interaction(scenario),
        0, legacy_master_params(r), r.master_state0.copy(), 0, legacy_slave_params(r),
        r.slave_state0.copy(), int(round(scenario.channel.delay / r.dt)), log)
    return log[:rows], status, t_fail, y_last


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_loop_matches_reference_bit_for_bit(name):
    scenario = variant(name)
    data, status, t_fail, y_last = _reference_trace(scenario)
    trace = bilateral.simulate(scenario)
    assert np.array_equal(trace.data[:len(data)], data)
    assert np.array_equal(trace.last_state, y_last)
    if trace.status == "ok":
        # the end row (the state at t = duration, with the commands the controllers would
        # apply next) is row n_steps of the reference run one tick longer
        r = pack_scenario(scenario)
        longer, *_ = _reference_trace(scenario, r.n_steps + 1)
        assert trace.n_rows == len(data) + (r.n_steps % r.log_every == 0)
        assert np.array_equal(trace.data, longer[:trace.n_rows])
    assert (trace.status == "ok") == (status == 0)
    assert np.array_equal(trace.t_fail, t_fail, equal_nan=True)


def test_diverging_variant_really_diverges():
    trace = bilateral.simulate(variant("diverges"))
    assert trace.status == "diverged" and "singularity" in trace.cause
    assert np.isfinite(trace.data).all()


def test_each_pair_compiles_its_own_loop():
    # one specialisation per controller pair and channel, cached per process; no dispatch
    from bilateral.channels import CHANNELS
    from bilateral.loop import Parts, compiled_loop
    from bilateral.loop.assembly import specialisation_name

    proposed, pp = controller_pair("proposed"), controller_pair("position-position")
    ideal, delay = CHANNELS.get("ideal"), CHANNELS.get("delay")
    op, env = OPERATORS.get("paper"), ENVIRONMENTS.get("paper")
    a, b, c = Parts(proposed, ideal, op, env), Parts(pp, ideal, op, env), Parts(proposed, delay,
                                                                              op, env)
    assert compiled_loop(a) is compiled_loop(a)
    assert compiled_loop(a) is not compiled_loop(b)
    assert compiled_loop(a) is not compiled_loop(c)
    assert specialisation_name(a) == "run_loop__proposed__ideal__paper__paper"
    assert specialisation_name(c) == "run_loop__proposed__delay__paper__paper"


def test_the_loop_template_refuses_to_run_uncompiled_for_a_pair():
    from bilateral.loop.run import run_loop

    from bilateral.loop.run import work_buffers

    r = pack_scenario(variant("fig4"))
    args = r.loop_args(np.empty((r.n_rows, N_COLUMNS)))
    with pytest.raises(ValueError, match="compile (it|them) for an? (controller pair|channel|"
                                         "operator|environment)"):
        run_loop(*args, (0, r.n_steps), work_buffers(args[5]))
