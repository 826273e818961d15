"""Position-force: with no environment force the master is a free arm under the operator."""

import numpy as np
from scipy.integrate import solve_ivp

from bilateral import simulate
from bilateral.scenario import validate_scenario
from bilateral.simulate import build_arm, build_interaction


def _scenario(**pf):
    return validate_scenario({
        "simulation": {"duration": 2.0},
        "master": {"mass_error": 0.3}, "slave": {"mass_error": 0.3},
        "interaction": {"alpha_s": 0.0},                      # f_e = 0
        "controllers": {"kind": "position-force", "position_force": {"b_m": 0.0, **pf}}})


def test_zero_environment_force_leaves_the_master_free():
    sc = _scenario()
    tr = simulate(sc)
    assert tr.status == "ok"
    assert np.all(tr["fm"] == 0.0)  # -k_f * 0 - 0 * xd_m, exactly
    # Reference: the master arm alone under f_h = sin(t) - alpha_m (xd + lambda x), integrated
    # by solve_ivp (DOP853, rtol 1e-11) with the arm's own closed-form dynamics.
    arm, inter = build_arm(sc.master).true, build_interaction(sc)

    def rhs(t, y):
        q, qd = y[:3], y[3:]
        f = inter.operator_force(t, arm.task_position(q), arm.joint_to_task_velocity(q, qd))
        return np.concatenate([qd, arm.forward_dynamics(q, qd, arm.jacobian(q).T @ f)])

    y0 = np.concatenate([np.array(sc.master.home), np.zeros(3)])
    ref = solve_ivp(rhs, (0.0, tr.t[-1]), y0, method="DOP853", rtol=1e-11, atol=1e-12,
                    t_eval=tr.t)
    # The loop integrates the same ODE by RK4 at 1 ms with f_h evaluated inside the step; its
    # global error on this smooth motion (time scale ~0.5 s) is ~1e-11 rad (measured 1.4e-11).
    np.testing.assert_allclose(tr["qm"], ref.y[:3].T, rtol=0, atol=1e-8)
    assert np.abs(tr["xm"]).max() > 0.1  # the operator really moved it


def test_master_reflects_the_scaled_environment_force():
    sc = _scenario(k_f=0.5, b_m=[1.0, 2.0, 3.0]).replace(**{"interaction.alpha_s": 1.0})
    tr = simulate(sc)
    assert tr["fe"].std() > 0.01
    # f_m = -k_f f_e - B_m xd_m, evaluated on the logged samples: equal to rounding.
    expect = -0.5 * tr["fe"] - tr["vm"] * np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(tr["fm"], expect, rtol=0, atol=1e-14)


def test_slave_servo_tracks_the_master():
    tr = simulate(_scenario())
    e = tr["xm"] - tr["xs"]
    acc = np.gradient(tr["vm"], tr.t, axis=0)
    # With f_e = 0 the servo's error obeys M_n edd + K_d ed + K_p e = M_n xdd_m (no feed-forward),
    # a low-pass of the master's acceleration with DC gain M_n / K_p = 0.01 s^2 and no
    # overshoot (zeta = 1): |e| <= M_n max|xdd_m| / K_p per axis, up to the 30 % model error
    # (the true slave is heavier) -- allow 1.5 times. Measured: 0.005 m.
    bound = 1.5 * 1.0 * np.abs(acc).max(axis=0) / 100.0
    assert np.all(np.abs(e).max(axis=0) <= bound)
