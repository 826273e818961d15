"""MJCF of the planar 3R arm, the independent reference for the dynamics tests.

The arm is built the way MuJoCo sees any serial chain: three bodies, each with one hinge about
``z`` at its origin, each child placed ``l_i`` along the parent's ``x`` axis, so MuJoCo's hinge
angles are the relative joint angles ``q`` of :class:`bilateral.robots.Planar3R` (``q = 0`` is
the arm stretched along ``x``). Each link's mass properties are given explicitly with
``<inertial>``, written with ``repr`` so that MuJoCo parses exactly the float64 the library uses.

Nothing else acts: gravity is zero and disabled, there are no geoms (so no contacts), and
contacts, constraints, limits, springs, dampers, friction loss and actuation are disabled;
joints have zero damping, armature, stiffness and friction loss. Torques enter through
``qfrc_applied``. The integrator is MuJoCo's classic 4-stage Runge-Kutta.

Transverse inertias. Only ``Izz`` (about the hinge axis) enters planar motion: the angular
velocity of every link is along ``z``, a principal axis, so ``Ixx`` and ``Iyy`` never multiply
anything. MuJoCo still requires a valid tensor with every principal moment > ``mjMINVAL``
(1e-15) and the triangle inequality; ``Ixx = Iyy = Izz`` satisfies it strictly
(``Ixx + Iyy = 2 Izz > Izz``, ``Ixx + Izz > Iyy``).

Point-mass links. A point mass has ``Izz = 0``, which MuJoCo rejects. The point model is built
with ``Izz = point_izz`` instead; since the mass matrix is linear in the link inertias,
``M_mujoco = M_point + point_izz * D`` exactly, with ``D = sum_i Jw_i^T Jw_i`` (see
:data:`ROTATION_GRAM`), and the bias forces do not depend on ``Izz`` at all (the inertia about a
fixed axis adds a constant to ``M``).
"""

from __future__ import annotations

import numpy as np

ROTATION_GRAM = np.array([[3.0, 2.0, 1.0], [2.0, 2.0, 1.0], [1.0, 1.0, 1.0]])
"""``D = sum_i Jw_i^T Jw_i`` for the three links of a planar chain (``Jw_i = [1]*i + [0]*(3-i)``).

Link ``i`` turns at ``qd_1 + ... + qd_i``, so a unit inertia about ``z`` on every link adds ``D``
to the joint-space mass matrix.
"""


def _f(x: float) -> str:
    return repr(float(x))


def planar3r_mjcf(
    masses,
    lengths,
    link_model: str = "rod",
    timestep: float = 1e-3,
    point_izz: float = 1e-3,
) -> str:
    """MJCF string of the planar 3R arm.

    Parameters
    ----------
    masses, lengths : array-like, shape (3,)
        Link masses [kg] and lengths [m].
    link_model : {"rod", "point"}
        ``"rod"``: centre of mass at ``l/2``, ``Izz = m l^2 / 12``. ``"point"``: centre of mass
        at ``l``, ``Izz = point_izz`` (see the module docstring).
    timestep : float
        Integrator step [s].
    point_izz : float
        Stand-in inertia [kg m^2] of the point-mass links about ``z``, > 1e-15.

    Returns
    -------
    xml : str
    """
    if link_model not in ("rod", "point"):
        raise ValueError(f"link_model: expected rod or point, got {link_model!r}")
    opened, closed, parent_len = [], [], 0.0
    for i, (m, l) in enumerate(zip(masses, lengths)):
        m, l = float(m), float(l)
        if link_model == "rod":
            com, izz = l / 2.0, m * l * l / 12.0
        else:
            com, izz = l, float(point_izz)
        opened.append(
            f'<body name="link{i + 1}" pos="{_f(parent_len)} 0 0">'
            f'<joint name="q{i + 1}" type="hinge" axis="0 0 1"/>'
            f'<inertial pos="{_f(com)} 0 0" mass="{_f(m)}" '
            f'diaginertia="{_f(izz)} {_f(izz)} {_f(izz)}"/>'
        )
        closed.append("</body>")
        parent_len = l
    # The end-effector site at the tip of link 3, for forward kinematics and the Jacobian.
    tip = f'<site name="tip" pos="{_f(parent_len)} 0 0"/>'
    return f"""<mujoco model="planar3r">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>
  <option timestep="{_f(timestep)}" integrator="RK4" gravity="0 0 0">
    <flag contact="disable" constraint="disable" limit="disable" equality="disable"
          frictionloss="disable" spring="disable" damper="disable" gravity="disable"
          actuation="disable" autoreset="disable" energy="enable"/>
  </option>
  <default>
    <joint damping="0" armature="0" stiffness="0" frictionloss="0" limited="false"/>
  </default>
  <worldbody>
    {"".join(opened)}{tip}{"".join(closed)}
  </worldbody>
</mujoco>
"""
