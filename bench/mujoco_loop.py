"""The paper's closed loop with the plant in MuJoCo: two planar 3R arms stepped by ``mj_step``.

One model holds both arms (master: joints 0-2, slave: joints 3-5), each three hinges about
``z``, uniform rods (centre of mass at ``l/2``, ``Izz = m l^2 / 12``), no gravity, no contacts,
zero joint stiffness and damping (their flags stay enabled: with both disabled MuJoCo skips the
passive-force stage and its callback), MuJoCo's classic RK4 integrator with
``timestep = dt / substeps``. The controllers are the
numpy ones of :mod:`closed_loop_numpy`, run in Python once per tick; their joint torques are
held in ``qfrc_applied``. The operator's and environment's forces depend on the state, so, as
in ``bilateral``, they are evaluated at every RK4 stage: a passive-force callback
(``mjcb_passive``) adds ``J^T f_h`` and ``-J^T f_e`` to ``qfrc_passive``, reading the pose
and Jacobian of each arm's tip site from MuJoCo.
"""

from __future__ import annotations

import numpy as np

import closed_loop_numpy as cl


def _f(x: float) -> str:
    return repr(float(x))


def _arm(prefix: str, masses, lengths) -> str:
    opened, closed, parent = [], [], 0.0
    for i, (m, l) in enumerate(zip(masses, lengths)):
        izz = m * l * l / 12.0
        opened.append(
            f'<body name="{prefix}{i + 1}" pos="{_f(parent)} 0 0">'
            f'<joint name="{prefix}q{i + 1}" type="hinge" axis="0 0 1"/>'
            f'<inertial pos="{_f(l / 2)} 0 0" mass="{_f(m)}" '
            f'diaginertia="{_f(izz)} {_f(izz)} {_f(izz)}"/>')
        closed.append("</body>")
        parent = l
    return "".join(opened) + f'<site name="{prefix}tip" pos="{_f(parent)} 0 0"/>' + "".join(closed)


def two_arm_mjcf(masses_m, lengths_m, masses_s, lengths_s, timestep: float) -> str:
    """MJCF of the master and the slave arm side by side in one model."""
    return f"""<mujoco model="bilateral-two-arms">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>
  <option timestep="{_f(timestep)}" integrator="RK4" gravity="0 0 0">
    <flag contact="disable" constraint="disable" limit="disable" equality="disable"
          frictionloss="disable" gravity="disable" actuation="disable"/>
  </option>
  <default><joint damping="0" armature="0" stiffness="0" frictionloss="0" limited="false"/>
  </default>
  <worldbody>{_arm("m", masses_m, lengths_m)}{_arm("s", masses_s, lengths_s)}</worldbody>
</mujoco>
"""


class MujocoLoop:
    """Build once, then :meth:`run` the closed loop for ``n`` ticks."""

    def __init__(self, scenario):
        import mujoco

        from bilateral.simulate import build_arm

        self.mj = mujoco
        self.md = cl.model_of(scenario)
        sim = scenario.simulation
        self.substeps = sim.substeps
        master, slave = build_arm(scenario.master), build_arm(scenario.slave)
        for arms in (master, slave):
            if arms.true.link_model != "rod":
                raise ValueError("the MuJoCo benchmark builds uniform-rod links only")
        xml = two_arm_mjcf(master.true.masses, master.true.kin, slave.true.masses,
                           slave.true.kin, sim.dt / sim.substeps)
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self.site_m = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, "mtip")
        self.site_s = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, "stip")
        self._jp = np.zeros((3, 6))
        self._jr = np.zeros((3, 6))

    def _task(self, d, site, dofs, xhome):
        self.mj.mj_jacSite(self.model, d, self._jp, self._jr, site)
        J = np.vstack([self._jp[0:2, dofs], self._jr[2:3, dofs]])
        q = d.qpos[dofs]
        x = np.array([d.site_xpos[site, 0], d.site_xpos[site, 1], q.sum()]) - xhome
        return x, J @ d.qvel[dofs], J

    def _passive(self, m, d):
        if m is not self.model and m.nq != self.model.nq:
            return
        md = self.md
        xm, vm, Jm = self._task(d, self.site_m, slice(0, 3), md.xhome_m)
        xs, vs, Js = self._task(d, self.site_s, slice(3, 6), md.xhome_s)
        fh, fe = cl.interaction_forces(md, d.time, xm, vm, xs, vs)
        d.qfrc_passive[0:3] += Jm.T @ fh
        d.qfrc_passive[3:6] -= Js.T @ fe

    def run(self, n: int) -> np.ndarray:
        """``n`` ticks from the scenario's initial state; returns the plant states, (n + 1, 12)."""
        mj, md, d = self.mj, self.md, self.data
        mj.mj_resetData(self.model, d)
        d.qpos[0:3], d.qvel[0:3] = md.q0[0:3], md.q0[3:6]
        d.qpos[3:6], d.qvel[3:6] = md.q0[6:9], md.q0[9:12]
        ctl = cl.SampledController(md)
        out = np.empty((n + 1, 12))
        mj.set_mjcb_passive(self._passive)
        try:
            for k in range(n):
                y = np.concatenate([d.qpos[0:3], d.qvel[0:3], d.qpos[3:6], d.qvel[3:6]])
                out[k] = y
                tau_m, tau_s = ctl(k * md.dt, y)
                d.qfrc_applied[0:3] = tau_m
                d.qfrc_applied[3:6] = tau_s
                for _ in range(self.substeps):
                    mj.mj_step(self.model, d)
            out[n] = np.concatenate([d.qpos[0:3], d.qvel[0:3], d.qpos[3:6], d.qvel[3:6]])
        finally:
            mj.set_mjcb_passive(None)
        return out
