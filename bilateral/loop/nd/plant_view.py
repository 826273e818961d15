"""What the integration of a tick reads of an arm: a slim view of an
:class:`~bilateral.controllers.nd.arm.NdArm`.

A call between two compiled functions passes a NamedTuple argument flattened into the fields
of its arrays (each array's data pointer, sizes, shape and strides). A whole ``NdArm`` is some
116 arrays (its own, its two chains, their scratch and the model's parameter scratch), about
900 machine words for a 6-joint arm, and the integration of a tick calls the plant's
derivative and the forward dynamics of each arm a dozen times. :class:`PlantArm` holds only the
arrays those calls read (the true chain, the kinematics' and the articulated-body algorithm's
scratch, the task and its outputs): about a third of the words. It is made of the arm's own
arrays, not copies, so a write through the view is a write to the arm (the measurement's link
frames, which the first RK4 stage reuses, are the same memory). The kernels read it by field
name, as they read an ``NdArm``: ``kinematics_into``, ``aba_forward_dynamics_into`` and
``_arm_qdd`` compile for either.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ...robots.chain.jit import kernel


class PlantWork(NamedTuple):
    """The scratch of :class:`~bilateral.robots.chain.kernels.ChainWork` that the link frames
    and the articulated-body algorithm write (same names, same arrays)."""

    E: np.ndarray
    r: np.ndarray
    Rw: np.ndarray
    pw: np.ndarray
    IA: np.ndarray
    pA: np.ndarray
    U: np.ndarray
    cA: np.ndarray
    DA: np.ndarray
    uA: np.ndarray
    SA: np.ndarray


class PlantArm(NamedTuple):
    """The arrays of an ``NdArm`` that the plant's derivative reads and writes (same names as
    the arm's; ``work`` a :class:`PlantWork`)."""

    ch: tuple
    work: PlantWork
    task: np.ndarray
    q_home: np.ndarray
    R_home: np.ndarray
    p_home: np.ndarray
    rot: np.ndarray
    pos: np.ndarray
    tmp: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    J: np.ndarray
    J6: np.ndarray
    fq: np.ndarray


@kernel(inline="always")
def plant_view(arm):
    """The :class:`PlantArm` of an ``NdArm`` (its own arrays; no copy)."""
    w = arm.work
    return PlantArm(arm.ch, PlantWork(w.E, w.r, w.Rw, w.pw, w.IA, w.pA, w.U, w.cA, w.DA, w.uA,
                                      w.SA),
                    arm.task, arm.q_home, arm.R_home, arm.p_home, arm.rot, arm.pos, arm.tmp,
                    arm.x, arm.xd, arm.J, arm.J6, arm.fq)


class StageWork(NamedTuple):
    """The buffers of :class:`~bilateral.loop.nd.assembly.NdWork` that the integration of a
    tick reads and writes (same names, same arrays): the state, the RK4 stages, the held
    commands and the forces."""

    y: np.ndarray
    yt: np.ndarray
    k1: np.ndarray
    k2: np.ndarray
    k3: np.ndarray
    k4: np.ndarray
    tau_m: np.ndarray
    tau_s: np.ndarray
    fh: np.ndarray
    fe: np.ndarray
    f_stage: np.ndarray


@kernel(inline="always")
def stage_view(w):
    """The :class:`StageWork` of an ``NdWork`` (its own arrays; no copy)."""
    return StageWork(w.y, w.yt, w.k1, w.k2, w.k3, w.k4, w.tau_m, w.tau_s, w.fh, w.fe,
                     w.f_stage)
