"""The coupled-axes (m-DOF) absolute-stability criterion on cases evaluated by hand, and
against the structured singular value of the scattering matrix (Li, Tavakoli and Huang's form).
"""

import numpy as np
import pytest

from bilateral.twoport.criteria import llewellyn, multiport_margin
from bilateral.twoport.scattering import scattering_from_hybrid, scattering_mu

rng = np.random.default_rng(2014)


def _decoupled(axes):
    """A multi-axis hybrid matrix whose blocks are diagonal: axis i is the 1-DOF two-port
    ``axes[i] = (h11, h12, h21, h22)``; shape (1, 2m, 2m)."""
    m = len(axes)
    H = np.zeros((1, 2 * m, 2 * m), complex)
    for i, (h11, h12, h21, h22) in enumerate(axes):
        H[0, i, i], H[0, i, m + i], H[0, m + i, i], H[0, m + i, m + i] = h11, h12, h21, h22
    return H


def _interval(h11, h12, h21, h22):
    """The ``t = sigma^2 > 0`` for which one axis's ``Q(sigma)`` is positive semidefinite.

    ``Q = [[a, (h12 / s + s conj(h21)) / 2], [conj(.), d]]``, ``a = Re h11``, ``d = Re h22``:
    with ``a, d >= 0`` it is PSD iff ``4 a d >= |h12 / s + s conj(h21)|^2``; times ``t = s^2``,
    ``|h21|^2 t^2 - (4 a d - 2 Re p) t + |h12|^2 <= 0`` with ``p = h12 h21``. Its roots are
    real and positive iff ``4 a d - 2 Re p >= 2 |p|``, i.e. Llewellyn's ``eta >= 1``, and the
    interval between them is the answer (empty otherwise)."""
    a, d = h11.real, h22.real
    p = h12 * h21
    b = 4 * a * d - 2 * p.real
    disc = b * b - 4 * abs(p) ** 2
    if a < 0 or d < 0 or b < 0 or disc < 0:
        return None
    r = np.sqrt(disc)
    return (b - r) / (2 * abs(h21) ** 2), (b + r) / (2 * abs(h21) ** 2)


def _random_axis():
    h12 = rng.normal() + 1j * rng.normal()
    h21 = rng.normal() + 1j * rng.normal()
    a, d = rng.uniform(0.0, 1.5, 2)
    return (a + 1j * rng.normal(), h12, h21, d + 1j * rng.normal())


def test_identical_decoupled_axes_are_llewellyn_per_axis():
    # three equal uncoupled axes: Q(sigma) is three copies of the 1-DOF Q(sigma), so the
    # coupled margin is the 1-DOF margin and its sign Llewellyn's verdict (search accuracy
    # ~1e-10 of the scaled entries, tolerance 1e-8)
    n_hold = 0
    for _ in range(60):
        ax = _random_axis()
        one, three = _decoupled([ax]), _decoupled([ax] * 3)
        m1, m3 = multiport_margin(one)[0][0], multiport_margin(three)[0][0]
        assert m3 == pytest.approx(m1, abs=1e-8)
        holds = bool(llewellyn(three).holds.all())
        n_hold += holds
        if abs(m3) > 1e-7:
            assert (m3 >= 0) == holds
    assert 10 < n_hold < 50      # both verdicts drawn


def test_different_decoupled_axes_need_one_common_scaling():
    # uncoupled but unequal axes, which a cross-coupled passive environment can still join:
    # the coupled criterion holds iff every axis passes Llewellyn AND their intervals of
    # sigma^2 (closed form in _interval) overlap; per-axis Llewellyn sees only the first part
    seen = {"both": 0, "llewellyn only": 0, "neither": 0}
    for _ in range(150):
        axes = [_random_axis(), _random_axis()]
        H = _decoupled(axes)
        iv = [_interval(*ax) for ax in axes]
        per_axis = bool(llewellyn(H).holds.all())
        assert per_axis == all(i is not None for i in iv)
        if per_axis:
            lo, hi = max(i[0] for i in iv), min(i[1] for i in iv)
            expected = lo <= hi
            if abs(np.log(hi / lo)) < 1e-6:      # touching intervals: too close to call
                continue
        else:
            expected = False
        margin = multiport_margin(H)[0][0]
        if abs(margin) < 1e-7:
            continue
        assert (margin >= 0) == expected
        seen["both" if expected else ("llewellyn only" if per_axis else "neither")] += 1
    assert min(seen.values()) >= 3, seen


def _gyrator(a, d, g):
    # h11 = a I, h22 = d I, h12 = g J, h21 = -g J, J = [[0, -1], [1, 0]]: the master's force
    # on axis x drives the slave's axis y and back. By hand: after the port scaling
    # (rho = sqrt(a / d)) h11 = h22 = s I, s = sqrt(a d); conj(h21)^T = g J, so the off-diagonal
    # block is c J with c = g (1 / sigma + sigma) / 2 >= g, and J J^T = I gives the
    # eigenvalues s +- c: the margin is max_sigma (s - c) = sqrt(a d) - g, at sigma = 1.
    J = np.array([[0.0, -1.0], [1.0, 0.0]])
    H = np.zeros((1, 4, 4), complex)
    H[0, :2, :2], H[0, 2:, 2:] = a * np.eye(2), d * np.eye(2)
    H[0, :2, 2:], H[0, 2:, :2] = g * J, -g * J
    return H


@pytest.mark.parametrize("a, d, g", [(4.0, 1.0, 1.0), (4.0, 1.0, 3.0), (0.5, 2.0, 1.0 - 1e-3),
                                     (0.5, 2.0, 1.0 + 1e-3), (1e-3, 10.0, 0.5)])
def test_a_coupled_case_by_hand(a, d, g):
    H = _gyrator(a, d, g)
    margin, sigma = multiport_margin(H)
    assert margin[0] == pytest.approx(np.sqrt(a * d) - g, abs=1e-9)
    assert sigma[0] == pytest.approx(1.0, rel=1e-4)
    # the diagonal entries of h12, h21 are zero: Llewellyn per axis passes (eta infinite),
    # blind to the cross coupling that fails the coupled test when g > sqrt(a d)
    assert llewellyn(H).holds.all()
    mu = scattering_mu(H)[0][0]
    assert (mu <= 1.0) == (g <= np.sqrt(a * d))


def test_the_criterion_does_not_depend_on_the_axes_chosen():
    # the same rotation of both ports' axes (x' = R x for velocities and forces) keeps every
    # power, so the coupled margin must not change; Llewellyn on the rotated diagonal entries
    # does change (here: 1 and 100 mixed into 50.5)
    R = np.array([[np.cos(0.7), -np.sin(0.7)], [np.sin(0.7), np.cos(0.7)]])
    T = np.kron(np.eye(2), R)
    for _ in range(20):
        H = _decoupled([_random_axis(), _random_axis()])
        Hr = T @ H @ T.T
        assert multiport_margin(Hr)[0][0] == pytest.approx(multiport_margin(H)[0][0],
                                                           abs=1e-8)
        assert scattering_mu(Hr)[0][0] == pytest.approx(scattering_mu(H)[0][0], rel=1e-8)


def test_scattering_matrix_carries_the_ports_power():
    # |a|^2 - |b|^2 = Re(x^* H x) for the waves a = (y + x) / 2, b = Sigma (y - x) / 2
    H = rng.normal(size=(5, 4, 4)) + 1j * rng.normal(size=(5, 4, 4))
    S = scattering_from_hybrid(H)
    x = rng.normal(size=(5, 4)) + 1j * rng.normal(size=(5, 4))
    y = np.einsum("nij,nj->ni", H, x)
    a = (y + x) / 2
    sig = np.r_[1.0, 1.0, -1.0, -1.0]
    b = sig * (y - x) / 2
    np.testing.assert_allclose(np.einsum("nij,nj->ni", S, a), b, atol=1e-12)
    power = np.real(np.einsum("ni,ni->n", x.conj(), y))
    np.testing.assert_allclose(np.sum(abs(a) ** 2 - abs(b) ** 2, 1), power, atol=1e-12)


@pytest.mark.parametrize("m", [1, 2, 3])
def test_mu_of_the_scattering_matrix_agrees_with_the_margin(m):
    # two independent routes to the same condition (module doc of .scattering): the D-scaled
    # norm of S at most one iff the S-procedure's Q(sigma) is PSD for some sigma; compared
    # where neither is within its search's accuracy of the boundary
    H = rng.normal(size=(150, 2 * m, 2 * m)) + 1j * rng.normal(size=(150, 2 * m, 2 * m))
    H += (1.2 + 0.6 * m) * np.eye(2 * m)
    margin, _ = multiport_margin(H)
    mu, _ = scattering_mu(H)
    clear = (np.abs(margin) > 1e-7) & (np.abs(mu - 1.0) > 1e-7)
    assert clear.sum() > 140
    assert 10 < np.sum(margin[clear] >= 0) < 140      # both verdicts drawn
    np.testing.assert_array_equal(margin[clear] >= 0, mu[clear] <= 1.0)
    if m == 1:
        np.testing.assert_array_equal(llewellyn(H).holds[clear, 0], mu[clear] <= 1.0)


def test_both_routes_agree_on_a_linearised_loop():
    # paper-fig5 under position-position: passes at low frequencies and fails near Nyquist
    from bilateral.compare.scenarios import with_controller
    from bilateral.twoport import analyze

    an = analyze(with_controller("paper-fig5", "position-position"), w=np.logspace(0, 3.45, 12))
    margin, mu = an.multiport_margin(), an.scattering_mu()
    assert np.any(margin > 1e-6) and np.any(margin < -1e-6)
    clear = (np.abs(margin) > 1e-7) & (np.abs(mu - 1.0) > 1e-7)
    np.testing.assert_array_equal(margin[clear] >= 0, mu[clear] <= 1.0)
    rows = {c: v for c, _, v in an.verdicts()}
    assert rows["coupled axes, mu of the scattering matrix (Li, Tavakoli, Huang)"] == "fails"
    assert len(an.to_dict()["scattering_mu"]) == 12
