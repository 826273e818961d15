"""The ideal closed loop and the storage function's quadratic forms, against explicit formulas.

The reference (``reference.py``) writes the loop's right-hand side and the storage function term
by term from the paper's equations; the code builds them from selector matrices. They must
agree, and the storage derivative along the loop must be exactly
``2 alpha_0^T r_m - x_bar^T Q x_bar`` (``A^T P_V + P_V A = -Q``, ``P_V B = C_r^T``).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bilateral.stability import StabilityGains, evaluate
from bilateral.stability import closed_loop as cl

from .reference import linear_matrix, quadratic_matrix, random_spd, rhs, storage

# Matrices built from products of O(1..100) entries: agreement to 1e-9 relative is far above
# round-off (1e-14) and far below any real discrepancy.
RTOL = 1e-9


def _random_params(rng, matrix_lambda=False):
    lam = rng.uniform(0.3, 3.0)
    p = {"lam": lam * np.eye(3), "alpha_m": rng.uniform(0, 5), "alpha_s": rng.uniform(-2, 5),
         "M_dm": random_spd(rng, 0.5, 2), "B_dm": random_spd(rng, 1, 30),
         "K_dm": random_spd(rng, 0.5, 10), "M_ds": random_spd(rng, 0.5, 2),
         "B_ds": random_spd(rng, 1, 30), "K_ds": random_spd(rng, 1, 50)}
    if matrix_lambda:  # diagonal lambda and diagonal gains: they commute
        p["lam"] = np.diag(rng.uniform(0.3, 3.0, 3))
        for k in ("M_dm", "B_dm", "K_dm", "M_ds", "B_ds", "K_ds"):
            p[k] = np.diag(np.diag(p[k]))
    return p


def _gains(p, alpha_0=0.0):
    return StabilityGains(lam=p["lam"], alpha_m=p["alpha_m"], alpha_s=p["alpha_s"],
                          alpha_0=alpha_0, **{k: p[k] for k in ("M_dm", "B_dm", "K_dm", "M_ds",
                                                                "B_ds", "K_ds")})


@pytest.mark.parametrize("matrix_lambda", [False, True])
def test_matrices_match_the_explicit_equations(matrix_lambda):
    rng = np.random.default_rng(1)
    for _ in range(40):
        p = _random_params(rng, matrix_lambda)
        g = _gains(p)
        p_v = quadratic_matrix(lambda z: storage(z, p))
        a_ref = linear_matrix(lambda z: rhs(z, np.zeros(3), p))
        b_ref = np.column_stack([rhs(np.zeros(12), col, p) for col in np.eye(3)])
        a, b = cl.state_matrices(g)
        scale = np.abs(p_v).max()
        np.testing.assert_allclose(cl.storage_matrix(g), p_v, rtol=0, atol=RTOL * scale)
        np.testing.assert_allclose(a, a_ref, rtol=0, atol=RTOL * np.abs(a_ref).max())
        np.testing.assert_allclose(b, b_ref, rtol=0, atol=RTOL * np.abs(b_ref).max())


@pytest.mark.parametrize("matrix_lambda", [False, True])
def test_storage_derivative_identity(matrix_lambda):
    """``Vdot = 2 alpha_0^T r_m - x_bar^T Q x_bar`` exactly on the ideal loop."""
    rng = np.random.default_rng(2)
    for _ in range(40):
        g = _gains(_random_params(rng, matrix_lambda))
        a, b = cl.state_matrices(g)
        p_v, q = cl.storage_matrix(g), cl.dissipation_matrix(g)
        lyap = a.T @ p_v + p_v @ a
        np.testing.assert_allclose(lyap, -q, rtol=0, atol=RTOL * np.abs(lyap).max())
        np.testing.assert_allclose(p_v @ b, cl.r_m_matrix(g).T, rtol=0,
                                   atol=RTOL * np.abs(p_v).max())


def test_identity_fails_without_commuting_lambda_and_check_says_so():
    rng = np.random.default_rng(3)
    p = _random_params(rng)
    p["lam"] = np.diag([0.5, 1.0, 2.0])  # full random gains do not commute with it
    g = _gains(p)
    a, _ = cl.state_matrices(g)
    p_v, q = cl.storage_matrix(g), cl.dissipation_matrix(g)
    defect = np.abs(a.T @ p_v + p_v @ a + q).max() / np.abs(q).max()
    assert defect > 1e-3
    row = evaluate(g)["commute"]
    assert not row.holds and row.lhs > 1e-3


def test_steady_state_peaks_match_a_long_ideal_run():
    g = StabilityGains(lam=1.0, alpha_m=2.0, alpha_s=1.0, alpha_0=3 ** 0.5, M_dm=1.0, B_dm=10.0,
                       K_dm=4.0, M_ds=1.0, B_ds=20.0, K_ds=20.0)
    assert cl.slowest_rate(g) > 0.2
    # 80 s: the slowest mode (rate 0.247 1/s) has decayed by exp(-0.247 * 70) = 3e-8 by the
    # last 2 pi window
    t, sig = cl.ideal_response(g, np.zeros(12), 80.0, dt=1e-3)
    last = t >= 80.0 - 2 * np.pi
    peaks = cl.steady_state_peaks(g, names=("x_bar", "e", "a_m"))
    # Sampling every 1e-3 s lowers a sinusoid's peak by at most (w dt)^2 / 8 = 1.25e-7; the
    # mid-step hold of alpha_0 leaves an O(dt^2) error, largest in a_m, which carries
    # alpha_0(t) directly: measured 5.6e-5, 1.4e-5, 3.5e-6 at dt = 2e-3, 1e-3, 5e-4 (second
    # order). 3e-5 is twice the error at this dt.
    for name in ("e", "a_m"):
        np.testing.assert_allclose(np.abs(sig[name][last]).max(axis=0), peaks[name], rtol=3e-5)
    np.testing.assert_allclose(np.linalg.norm(sig["x_bar"][last], axis=1).max(),
                               peaks["x_bar_norm"], rtol=3e-5)


def test_ideal_response_matches_solve_ivp():
    rng = np.random.default_rng(4)
    p = _random_params(rng)
    p["alpha_s"] = 1.0
    g = _gains(p)
    z0 = rng.normal(scale=0.1, size=12)
    t, sig = cl.ideal_response(g, z0, 5.0, dt=1e-3, amplitude=[1.0, 0.5, 0.2], frequency=2.0)
    ref = solve_ivp(lambda tt, z: rhs(z, np.array([1.0, 0.5, 0.2]) * np.sin(2 * tt), p),
                    (0, 5.0), z0, t_eval=t, rtol=1e-11, atol=1e-13)
    # mid-step alpha_0 with an exact transition: error O(dt^2 |alpha_0''|) ~ 4e-6 of the
    # forcing over the run; 1e-5 of the state's scale is that with a factor 2 to spare
    np.testing.assert_allclose(sig["x_bar"], ref.y.T, rtol=0,
                               atol=1e-5 * np.abs(ref.y).max())


def test_unstable_ideal_loop_has_infinite_peaks():
    g = StabilityGains(lam=1.0, alpha_m=0.0, alpha_s=-50.0, alpha_0=1.0, M_dm=1.0, B_dm=10.0,
                       K_dm=4.0, M_ds=1.0, B_ds=20.0, K_ds=20.0)
    assert cl.slowest_rate(g) < 0
    peaks = cl.steady_state_peaks(g, names=("e",))
    assert np.isinf(peaks["e_norm"]) and np.all(np.isinf(peaks["e"]))
