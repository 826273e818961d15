"""The paper's 3-DOF arm: a planar 3R manipulator moving in a horizontal plane (no gravity)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, SingularConfigurationError
from ..validation import as_array, as_choice, as_positive
from . import planar3r_kernels as _k
from . import task_space_kernels as _ts

SINGULARITY_TOL = 0.02
"""Smallest ``|sin q2|`` at which task-space quantities are computed [1].

``det J = l1 l2 sin q2``; below this the task-space mass matrix grows like ``1/sin^2 q2`` and the
simulator stops with a singularity error.
"""

LINK_MODELS = ("rod", "point")


@dataclass(frozen=True)
class Planar3R:
    """Planar 3R arm in a horizontal plane, with closed-form compiled kinematics and dynamics.

    Parameters
    ----------
    masses : array-like, shape (3,)
        Link masses [kg], > 0. Paper: ``(1, 1, 1)``.
    lengths : array-like, shape (3,)
        Link lengths [m], > 0. Paper: ``(0.8, 0.8, 0.3)``.
    link_model : {"rod", "point"}
        ``"rod"``: uniform rods, centre of mass at ``l/2``, inertia ``m l^2 / 12``.
        ``"point"``: point masses at the link ends.
    home : array-like, shape (3,)
        Home joint configuration [rad]; task coordinates are measured from its pose.

    Attributes
    ----------
    theta : ndarray, shape (6,)
        Base dynamic parameters [kg m^2] (see :mod:`bilateral.robots.planar3r_kernels`).
    kin : ndarray, shape (3,)
        Link lengths [m] as a float64 array.
    x_home : ndarray, shape (3,)
        Pose ``(p_x [m], p_y [m], phi [rad])`` at ``home``.

    Examples
    --------
    >>> arm = Planar3R()
    >>> arm.mass_matrix(arm.home).shape
    (3, 3)
    """

    masses: tuple = (1.0, 1.0, 1.0)
    lengths: tuple = (0.8, 0.8, 0.3)
    link_model: str = "rod"
    home: tuple = (0.3, 1.4, -0.9)
    theta: np.ndarray = field(init=False, repr=False, compare=False)
    kin: np.ndarray = field(init=False, repr=False, compare=False)
    x_home: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        masses = as_positive("masses", self.masses, (3,))
        lengths = as_positive("lengths", self.lengths, (3,))
        link_model = as_choice("link_model", self.link_model, LINK_MODELS)
        home = as_array("home", self.home, (3,))
        object.__setattr__(self, "masses", tuple(float(v) for v in masses))
        object.__setattr__(self, "lengths", tuple(float(v) for v in lengths))
        object.__setattr__(self, "home", tuple(float(v) for v in home))
        if link_model == "rod":
            com, inertias = lengths / 2.0, masses * lengths**2 / 12.0
        else:
            com, inertias = lengths.copy(), np.zeros(3)
        theta = _k.base_parameters(masses, com, inertias, lengths)
        object.__setattr__(self, "theta", theta)
        object.__setattr__(self, "kin", lengths)
        if abs(math.sin(home[1])) < SINGULARITY_TOL:
            raise SingularConfigurationError(
                f"home: configuration is singular (|sin q2| = {abs(math.sin(home[1])):.3g} < "
                f"{SINGULARITY_TOL}), got q = {tuple(float(v) for v in home)}; expected an elbow bent away from 0, pi"
            )
        object.__setattr__(self, "x_home", _k.forward_kinematics(home, lengths))

    # ------------------------------------------------------------------ helpers
    @property
    def com(self) -> np.ndarray:
        """Distance from each joint to its link's centre of mass [m], shape (3,)."""
        return self.kin / 2.0 if self.link_model == "rod" else self.kin.copy()

    @property
    def inertias(self) -> np.ndarray:
        """Link inertias about their centres of mass [kg m^2], shape (3,)."""
        m = np.array(self.masses)
        return m * self.kin**2 / 12.0 if self.link_model == "rod" else np.zeros(3)

    def with_masses(self, masses) -> "Planar3R":
        """The same arm with other link masses [kg]."""
        return Planar3R(masses, self.lengths, self.link_model, self.home)

    @staticmethod
    def _q(q, name="q"):
        return as_array(name, q, (3,))

    def _nonsingular(self, q, what: str) -> None:
        s2 = abs(math.sin(q[1]))
        if s2 < SINGULARITY_TOL:
            raise SingularConfigurationError(
                f"{what}: configuration is singular at q = {tuple(round(float(v), 6) for v in q)} "
                f"(|sin q2| = {s2:.3g} < {SINGULARITY_TOL})"
            )

    # --------------------------------------------------------------- kinematics
    def forward_kinematics(self, q) -> np.ndarray:
        """Pose ``(p_x [m], p_y [m], phi [rad])`` of joint angles ``q`` [rad], shape (3,)."""
        return _k.forward_kinematics(self._q(q), self.kin)

    def task_position(self, q) -> np.ndarray:
        """Task coordinates ``x = pose(q) - pose(home)``, shape (3,) [m, m, rad]."""
        return self.forward_kinematics(q) - self.x_home

    def jacobian(self, q) -> np.ndarray:
        """Jacobian ``d pose / dq``, shape (3, 3)."""
        return _k.jacobian(self._q(q), self.kin)

    def jacobian_dot(self, q, qd) -> np.ndarray:
        """Time derivative of the Jacobian at joint velocity ``qd`` [rad/s], shape (3, 3)."""
        return _k.jacobian_dot(self._q(q), self._q(qd, "qd"), self.kin)

    def inverse_kinematics(self, pose, elbow: str = "up") -> np.ndarray:
        """Joint angles [rad] reaching the absolute ``pose = (p_x, p_y, phi)``.

        ``elbow="up"`` returns the solution with ``q2 > 0``, ``"down"`` the one with ``q2 < 0``.

        Raises
        ------
        ParameterError
            The pose is out of reach.
        SingularConfigurationError
            The pose is reached only at the singularity (arm stretched or folded).
        """
        pose = as_array("pose", pose, (3,))
        elbow = as_choice("elbow", elbow, ("up", "down"))
        l1, l2, l3 = self.kin
        wx = pose[0] - l3 * math.cos(pose[2])
        wy = pose[1] - l3 * math.sin(pose[2])
        c2 = (wx * wx + wy * wy - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        if abs(c2) > 1.0 + 1e-12:
            raise ParameterError(
                f"pose: {tuple(float(v) for v in pose)} is out of reach (wrist at distance "
                f"{math.hypot(wx, wy):.6g} m, expected between {abs(l1 - l2):.6g} and "
                f"{l1 + l2:.6g} m)"
            )
        c2 = min(1.0, max(-1.0, c2))
        q2 = math.acos(c2) * (1.0 if elbow == "up" else -1.0)
        q1 = math.atan2(wy, wx) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
        q = np.array([q1, q2, pose[2] - q1 - q2])
        self._nonsingular(q, "pose")
        return q

    # ----------------------------------------------------------- joint dynamics
    def mass_matrix(self, q) -> np.ndarray:
        """Joint-space mass matrix ``M(q)`` [kg m^2], shape (3, 3)."""
        return _k.mass_matrix(self._q(q), self.theta)

    def coriolis_matrix(self, q, qd) -> np.ndarray:
        """Christoffel-form Coriolis matrix ``C(q, qd)`` [kg m^2/s], shape (3, 3)."""
        return _k.coriolis_matrix(self._q(q), self._q(qd, "qd"), self.theta)

    def regressor(self, q, qd, qdd, qd_r=None) -> np.ndarray:
        """Regressor ``Y`` with ``Y @ theta = M(q) qdd + C(q, qd) qd_r``, shape (3, 6).

        ``qd_r`` defaults to ``qd`` (plain inverse dynamics); another reference velocity gives
        the Slotine-Li form.
        """
        q, qd, qdd = self._q(q), self._q(qd, "qd"), self._q(qdd, "qdd")
        qd_r = qd if qd_r is None else self._q(qd_r, "qd_r")
        return _k.regressor(q, qd, qd_r, qdd)

    def forward_dynamics(self, q, qd, tau) -> np.ndarray:
        """Joint accelerations [rad/s^2] under joint torques ``tau`` [N m], shape (3,)."""
        return _k.forward_dynamics(self._q(q), self._q(qd, "qd"), self._q(tau, "tau"), self.theta)

    # ------------------------------------------------------------ task dynamics
    def task_mass_matrix(self, q) -> np.ndarray:
        """Task-space mass matrix ``M_x = J^-T M J^-1``, shape (3, 3).

        Raises :class:`SingularConfigurationError` where ``|sin q2| < SINGULARITY_TOL``.
        """
        q = self._q(q)
        self._nonsingular(q, "task_mass_matrix")
        return _ts.task_mass_matrix(q, self.theta, self.kin)

    def task_coriolis_matrix(self, q, qd) -> np.ndarray:
        """Task-space Coriolis matrix ``C_x = J^-T (C - M J^-1 Jdot) J^-1``, shape (3, 3)."""
        q = self._q(q)
        self._nonsingular(q, "task_coriolis_matrix")
        return _ts.task_coriolis_matrix(q, self._q(qd, "qd"), self.theta, self.kin)

    def task_regressor(self, q, qd, a, v=None) -> np.ndarray:
        """Task regressor ``Y_x`` with ``Y_x @ theta = M_x a + C_x v``, shape (3, 6).

        ``v`` [m/s] defaults to the task velocity ``J qd``; ``a`` [m/s^2].
        """
        q, qd = self._q(q), self._q(qd, "qd")
        self._nonsingular(q, "task_regressor")
        v = self.joint_to_task_velocity(q, qd) if v is None else self._q(v, "v")
        return _ts.task_regressor(q, qd, v, self._q(a, "a"), self.kin)

    def joint_to_task_velocity(self, q, qd) -> np.ndarray:
        """Task velocity ``xd = J qd`` [m/s, m/s, rad/s]."""
        return self.jacobian(q) @ self._q(qd, "qd")

    def task_to_joint_velocity(self, q, xd) -> np.ndarray:
        """Joint velocity ``qd = J^-1 xd`` [rad/s]."""
        q = self._q(q)
        self._nonsingular(q, "task_to_joint_velocity")
        return np.linalg.solve(self.jacobian(q), self._q(xd, "xd"))

    def task_force_to_joint_torque(self, q, f) -> np.ndarray:
        """Joint torque ``tau = J^T f`` [N m] for task wrench ``f`` [N, N, N m]."""
        return self.jacobian(q).T @ self._q(f, "f")

    def joint_torque_to_task_force(self, q, tau) -> np.ndarray:
        """Task wrench ``f = J^-T tau`` [N, N, N m] for joint torque ``tau`` [N m]."""
        q = self._q(q)
        self._nonsingular(q, "joint_torque_to_task_force")
        return np.linalg.solve(self.jacobian(q).T, self._q(tau, "tau"))

    def task_forward_dynamics(self, q, qd, f) -> np.ndarray:
        """Task acceleration ``xdd = J qdd + Jdot qd`` under task wrench ``f``, shape (3,)."""
        q, qd = self._q(q), self._q(qd, "qd")
        self._nonsingular(q, "task_forward_dynamics")
        qdd = self.forward_dynamics(q, qd, self.task_force_to_joint_torque(q, f))
        return self.jacobian(q) @ qdd + self.jacobian_dot(q, qd) @ qd

    def kinetic_energy(self, q, qd) -> float:
        """Kinetic energy ``qd^T M qd / 2`` [J]."""
        qd = self._q(qd, "qd")
        return 0.5 * float(qd @ self.mass_matrix(q) @ qd)
