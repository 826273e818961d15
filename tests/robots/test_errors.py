"""Every ``raise`` on the robot path has a test: type, and a message that names the field,
the value and what was expected (STYLE.md section 5)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bilateral.errors import ParameterError, ParameterTypeError, SingularConfigurationError
from bilateral.robots import SINGULARITY_TOL, Planar3R
from bilateral.robots.rollout import rollout

ARM = Planar3R()
Q = np.array([0.3, 1.4, -0.9])
QD = np.array([0.1, -0.2, 0.3])


def _config(q, rounded: bool = True) -> str:
    """Regex for the tuple ``q`` as the messages print it (rounded to 6 decimals, or not).

    Accepts ``(0.3, 0.0, -0.9)`` and NumPy 2's ``(np.float64(0.3), ...)`` alike.
    """
    values = np.round(q, 6) if rounded else np.asarray(q, dtype=float)
    items = [rf"(np\.float64\()?{re.escape(repr(float(v)))}\)?" for v in values]
    return r"\(" + ", ".join(items) + r"\)"


# ----------------------------------------------------------------------------- construction


@pytest.mark.parametrize("field", ["masses", "lengths"])
@pytest.mark.parametrize(
    "bad,shown", [(0.0, r"\[ ?1\., +0\., +1\.\]"), (-1.0, r"\[ ?1\., -1\., +1\.\]")]
)
def test_non_positive_masses_and_lengths(field, bad, shown):
    value = [1.0, 1.0, 1.0]
    value[1] = bad
    with pytest.raises(ParameterError, match=rf"^{field}: expected values > 0, got {shown}$"):
        Planar3R(**{field: tuple(value)})


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    field=st.sampled_from(["masses", "lengths"]),
    index=st.integers(0, 2),
    bad=st.floats(max_value=0.0, allow_nan=False, allow_infinity=False),
)
def test_any_non_positive_entry_is_rejected(field, index, bad):
    value = [1.0, 0.5, 0.3]
    value[index] = bad
    with pytest.raises(ParameterError, match=rf"^{field}: expected values > 0, got "):
        Planar3R(**{field: value})


@pytest.mark.parametrize("field", ["masses", "lengths", "home"])
@pytest.mark.parametrize(
    "value,shape", [((1.0, 1.0), r"\(2,\)"), (1.0, r"\(\)"), ([[1.0, 1.0, 1.0]], r"\(1, 3\)")]
)
def test_wrong_shapes_at_construction(field, value, shape):
    pattern = rf"^{field}: expected shape \(3,\), got shape {shape}$"
    with pytest.raises(ParameterError, match=pattern):
        Planar3R(**{field: value})


@pytest.mark.parametrize("field", ["masses", "lengths", "home"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_values_at_construction(field, bad):
    value = [1.0, 1.0, 1.0]
    value[2] = bad
    with pytest.raises(ParameterError, match=rf"^{field}: expected finite values, got .*(nan|inf)"):
        Planar3R(**{field: value})


@pytest.mark.parametrize("field", ["masses", "lengths", "home"])
@pytest.mark.parametrize("bad", ["1, 1, 1", b"abc", {"a": 1}, [1.0, "x", 1.0]])
def test_non_numbers_at_construction(field, bad):
    pattern = rf"^{field}: expected numbers of shape \(3,\), got "
    with pytest.raises(ParameterTypeError, match=pattern):
        Planar3R(**{field: bad})


@pytest.mark.parametrize("bad", ["Rod", "rods", ""])
def test_bad_link_model(bad):
    with pytest.raises(ParameterError, match=r"^link_model: expected one of rod, point; got "):
        Planar3R(link_model=bad)


@pytest.mark.parametrize("bad", [None, 3])
def test_link_model_of_wrong_type(bad):
    with pytest.raises(ParameterTypeError, match=r"^link_model: expected one of rod, point; got "):
        Planar3R(link_model=bad)


@pytest.mark.parametrize(
    "home",
    [
        (0.3, 0.0, -0.9),
        (0.3, math.pi, -0.9),
        (0.3, -math.pi, -0.9),
        (0.3, 0.5 * SINGULARITY_TOL, -0.9),
        (0.3, math.asin(SINGULARITY_TOL) * (1 - 1e-9), -0.9),
    ],
)
def test_singular_home(home):
    pattern = (
        r"^home: configuration is singular \(\|sin q2\| = .* < 0\.02\), got q = "
        + _config(home, rounded=False)
        + r"; expected an elbow bent away from 0, pi$"
    )
    with pytest.raises(SingularConfigurationError, match=pattern):
        Planar3R(home=home)


def test_home_just_outside_the_singularity_tolerance_is_accepted():
    Planar3R(home=(0.3, math.asin(SINGULARITY_TOL) * (1 + 1e-9), -0.9))


def test_singular_configuration_error_is_a_value_error():
    """Callers may catch the built-in: the error hierarchy of bilateral.errors."""
    with pytest.raises(ValueError, match="home: configuration is singular"):
        Planar3R(home=(0.0, 0.0, 0.0))


# ------------------------------------------------------------------------- method arguments

METHODS = [
    ("forward_kinematics", lambda a, x: a.forward_kinematics(x), "q"),
    ("jacobian", lambda a, x: a.jacobian(x), "q"),
    ("jacobian_dot qd", lambda a, x: a.jacobian_dot(Q, x), "qd"),
    ("mass_matrix", lambda a, x: a.mass_matrix(x), "q"),
    ("coriolis_matrix qd", lambda a, x: a.coriolis_matrix(Q, x), "qd"),
    ("regressor qdd", lambda a, x: a.regressor(Q, QD, x), "qdd"),
    ("regressor qd_r", lambda a, x: a.regressor(Q, QD, QD, qd_r=x), "qd_r"),
    ("forward_dynamics tau", lambda a, x: a.forward_dynamics(Q, QD, x), "tau"),
    ("task_mass_matrix", lambda a, x: a.task_mass_matrix(x), "q"),
    ("task_coriolis_matrix qd", lambda a, x: a.task_coriolis_matrix(Q, x), "qd"),
    ("task_regressor a", lambda a, x: a.task_regressor(Q, QD, x), "a"),
    ("task_regressor v", lambda a, x: a.task_regressor(Q, QD, QD, v=x), "v"),
    ("task_to_joint_velocity xd", lambda a, x: a.task_to_joint_velocity(Q, x), "xd"),
    ("task_force_to_joint_torque f", lambda a, x: a.task_force_to_joint_torque(Q, x), "f"),
    ("joint_torque_to_task_force", lambda a, x: a.joint_torque_to_task_force(Q, x), "tau"),
    ("task_forward_dynamics f", lambda a, x: a.task_forward_dynamics(Q, QD, x), "f"),
    ("kinetic_energy qd", lambda a, x: a.kinetic_energy(Q, x), "qd"),
    ("inverse_kinematics", lambda a, x: a.inverse_kinematics(x), "pose"),
]


@pytest.mark.parametrize("call,name", [(c, n) for _, c, n in METHODS], ids=[m[0] for m in METHODS])
def test_methods_reject_wrong_shapes(call, name):
    for value, shape in (([0.1, 0.2], r"\(2,\)"), ([[0.1], [0.2], [0.3]], r"\(3, 1\)")):
        pattern = rf"^{name}: expected shape \(3,\), got shape {shape}$"
        with pytest.raises(ParameterError, match=pattern):
            call(ARM, value)


@pytest.mark.parametrize("call,name", [(c, n) for _, c, n in METHODS], ids=[m[0] for m in METHODS])
def test_methods_reject_nan(call, name):
    with pytest.raises(ParameterError, match=rf"^{name}: expected finite values, got \[.*nan"):
        call(ARM, [0.1, math.nan, 0.3])


@pytest.mark.parametrize("call,name", [(c, n) for _, c, n in METHODS], ids=[m[0] for m in METHODS])
def test_methods_reject_strings(call, name):
    pattern = rf"^{name}: expected numbers of shape \(3,\), got 'abc'$"
    with pytest.raises(ParameterTypeError, match=pattern):
        call(ARM, "abc")


def test_bad_elbow():
    with pytest.raises(ParameterError, match=r"^elbow: expected one of up, down; got 'left'$"):
        ARM.inverse_kinematics(ARM.x_home, elbow="left")


# --------------------------------------------------------------------------- singularities

TASK_CALLS = [
    ("task_mass_matrix", lambda a, q: a.task_mass_matrix(q)),
    ("task_coriolis_matrix", lambda a, q: a.task_coriolis_matrix(q, QD)),
    ("task_regressor", lambda a, q: a.task_regressor(q, QD, QD)),
    ("task_to_joint_velocity", lambda a, q: a.task_to_joint_velocity(q, QD)),
    ("joint_torque_to_task_force", lambda a, q: a.joint_torque_to_task_force(q, QD)),
    ("task_forward_dynamics", lambda a, q: a.task_forward_dynamics(q, QD, QD)),
]
_S = math.asin(SINGULARITY_TOL)
SINGULAR_Q2 = {
    "zero": 0.0,
    "pi": math.pi,
    "-pi": -math.pi,
    "just-below-tol": _S * (1 - 1e-6),
    "just-below-tol-negative": -_S * (1 - 1e-6),
    "just-below-tol-near-pi": math.pi - _S * (1 - 1e-6),
}


@pytest.mark.parametrize("q2", SINGULAR_Q2.values(), ids=SINGULAR_Q2.keys())
@pytest.mark.parametrize("what,call", TASK_CALLS, ids=[t[0] for t in TASK_CALLS])
def test_task_space_calls_at_the_singularity(what, call, q2):
    q = (0.3, q2, -0.9)
    assert abs(math.sin(q2)) < SINGULARITY_TOL
    pattern = (
        rf"^{what}: configuration is singular at q = {_config(q)} \(\|sin q2\| = .* < 0\.02\)$"
    )
    with pytest.raises(SingularConfigurationError, match=pattern):
        call(ARM, q)


@pytest.mark.parametrize("what,call", TASK_CALLS, ids=[t[0] for t in TASK_CALLS])
def test_task_space_calls_just_outside_the_tolerance_succeed(what, call):
    for q2 in (_S * (1 + 1e-6), -_S * (1 + 1e-6), math.pi - _S * (1 + 1e-6)):
        assert np.all(np.isfinite(call(ARM, (0.3, q2, -0.9))))


def test_joint_space_calls_work_at_the_singularity():
    """Only task-space quantities need J^-1; joint-space ones are fine at q2 = 0."""
    q = (0.3, 0.0, -0.9)
    for value in (ARM.mass_matrix(q), ARM.jacobian(q), ARM.forward_dynamics(q, QD, QD)):
        assert np.all(np.isfinite(value))


# ------------------------------------------------------------------------ inverse kinematics


@pytest.mark.parametrize("pose", [(5.0, 0.0, 0.0), (0.0, -2.0, 1.0), (1.9 + 1e-6, 0.0, 0.0)])
def test_pose_out_of_reach(pose):
    pattern = (
        rf"^pose: {_config(pose, rounded=False)} is out of reach \(wrist at distance .* m, "
        r"expected between 0 and 1\.6 m\)$"
    )
    with pytest.raises(ParameterError, match=pattern):
        ARM.inverse_kinematics(pose)


def test_pose_too_close_to_the_base():
    arm = Planar3R(lengths=(0.8, 0.4, 0.3), home=(0.0, 1.0, 0.0))
    pattern = r"out of reach \(wrist at distance 0\.1 m, expected between 0\.4 and 1\.2 m\)$"
    with pytest.raises(ParameterError, match=pattern):
        arm.inverse_kinematics((0.4, 0.0, 0.0))  # Wrist at 0.1 m from the base.


@pytest.mark.parametrize("elbow", ["up", "down"])
def test_pose_reached_only_at_the_singularity(elbow):
    # Wrist at exactly l1 + l2 (stretched) or at the base with l1 = l2 (folded).
    for pose in [(1.9, 0.0, 0.0), (0.3, 0.0, 0.0)]:
        pattern = r"^pose: configuration is singular at q = \(.*\) \(\|sin q2\| = .* < 0\.02\)$"
        with pytest.raises(SingularConfigurationError, match=pattern):
            ARM.inverse_kinematics(pose, elbow)


# ----------------------------------------------------------------------------------- rollout

TAU = np.zeros((4, 3))


@pytest.mark.parametrize("dt", [0.0, -1e-3])
def test_rollout_rejects_non_positive_dt(dt):
    with pytest.raises(ParameterError, match=r"^dt: expected values > 0, got -?0\.?"):
        rollout(ARM, Q, QD, TAU, dt)


@pytest.mark.parametrize("dt", [math.nan, math.inf])
def test_rollout_rejects_non_finite_dt(dt):
    with pytest.raises(ParameterError, match=r"^dt: expected finite values, got (nan|inf)$"):
        rollout(ARM, Q, QD, TAU, dt)


def test_rollout_rejects_a_string_dt():
    pattern = r"^dt: expected numbers of shape \(\), got '0\.1'$"
    with pytest.raises(ParameterTypeError, match=pattern):
        rollout(ARM, Q, QD, TAU, "0.1")


@pytest.mark.parametrize("substeps", [0, -2, 1.5])
def test_rollout_rejects_bad_substeps(substeps):
    pattern = rf"^substeps: expected an integer >= 1, got {re.escape(repr(substeps))}$"
    with pytest.raises(ParameterError, match=pattern):
        rollout(ARM, Q, QD, TAU, 1e-3, substeps=substeps)


@pytest.mark.parametrize(
    "tau,shape",
    [
        (np.zeros((4, 2)), r"\(4, 2\)"),
        (np.zeros(3), r"\(3,\)"),
        (np.zeros((4, 3, 1)), r"\(4, 3, 1\)"),
    ],
)
def test_rollout_rejects_bad_tau_shape(tau, shape):
    pattern = rf"^tau: expected shape \(n_steps, 3\), got shape {shape}$"
    with pytest.raises(ParameterError, match=pattern):
        rollout(ARM, Q, QD, tau, 1e-3)


def test_rollout_rejects_nan_torque():
    tau = TAU.copy()
    tau[2, 1] = math.nan
    with pytest.raises(ParameterError, match=r"^tau: expected finite values, got .*nan"):
        rollout(ARM, Q, QD, tau, 1e-3)


@pytest.mark.parametrize("field", ["q0", "qd0"])
def test_rollout_rejects_bad_initial_state(field):
    kwargs = {"q0": Q, "qd0": QD}
    kwargs[field] = [0.0, 1.0]
    pattern = rf"^{field}: expected shape \(3,\), got shape \(2,\)$"
    with pytest.raises(ParameterError, match=pattern):
        rollout(ARM, kwargs["q0"], kwargs["qd0"], TAU, 1e-3)
    kwargs[field] = [0.0, math.nan, 1.0]
    with pytest.raises(ParameterError, match=rf"^{field}: expected finite values"):
        rollout(ARM, kwargs["q0"], kwargs["qd0"], TAU, 1e-3)


# Boundary checks of types: each must raise an error from bilateral.errors, never a bare
# built-in from deep inside.


@pytest.mark.parametrize("substeps", ["a", None, math.nan, math.inf])
def test_rollout_rejects_non_numeric_substeps(substeps):
    pattern = r"^substeps: expected an integer >= 1"
    with pytest.raises((ParameterError, ParameterTypeError), match=pattern):
        rollout(ARM, Q, QD, TAU, 1e-3, substeps=substeps)


@pytest.mark.parametrize("tau", ["abc", [[1.0, 2.0, 3.0], [1.0, 2.0]]])
def test_rollout_rejects_non_numeric_tau(tau):
    with pytest.raises(ParameterTypeError, match=r"^tau: expected numbers"):
        rollout(ARM, Q, QD, tau, 1e-3)


def test_none_is_a_type_error():
    with pytest.raises(ParameterTypeError, match=r"^masses: expected numbers of shape \(3,\)"):
        Planar3R(masses=(1.0, None, 1.0))
