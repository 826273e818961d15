"""One side's arm as the dimension-generic loop and controllers see it: arrays only.

:class:`NdArm` holds the true plant's chain (what the loop integrates), the nominal model's
(what the controllers know), the task, the home pose and every scratch array the kernels of a
tick write, allocated once per run by :func:`make_nd_arm`. After the loop's measurement of a
tick (:func:`measure_into`) it holds the task coordinates ``x``, velocity ``xd``, the task
Jacobian ``J`` and its LU factors, and ``Jdot qd``: a controller step receives it as its
``meas`` argument and reads them instead of computing them again.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ...robots.chain.jit import kernel
from ...robots.chain.kernels import ChainArrays, ChainWork, link_frames_into, make_work
from ...robots.chain.tasks import task_jacobian_into, task_jdot_qd_into, task_position_into
from .linalg import lu_factor_into


class NdArm(NamedTuple):
    """Arrays of one arm (see the module doc); ``n`` joints, task of ``d`` dimensions, ``b``
    base parameters.

    Attributes
    ----------
    ch : ChainArrays
        The true plant (integrated by the loop).
    ch_nom : ChainArrays
        The nominal model (the controllers' regressor, armature and damping).
    work, work_nom : ChainWork
        Scratch of the chain kernels for each (never shared). After a measurement ``work``
        holds the true arm's joint transforms and link frames at the measured ``q``, which
        the integration's first stage reuses: a controller step reads ``meas`` and never
        writes ``work``.
    task : ndarray of int64, shape (1,)
        Task code (:data:`bilateral.robots.chain.tasks.TASKS`).
    q_home : ndarray, shape (n,)
    R_home, p_home : ndarray, shape (3, 3) and (3,)
        Home configuration and its tool pose [m].
    cols : ndarray of int64, shape (b,)
        Base columns of the standard regressor.
    x, xd : ndarray, shape (d,)
        Task coordinates from home and task velocity of the last measurement.
    J, LU : ndarray, shape (d, n)
        Task Jacobian and its LU factors (``perm`` the row order).
    jdqd : ndarray, shape (d,)
        ``Jdot qd`` of the last measurement.
    Yb : ndarray, shape (n, b)
        Room for a base regressor (its width is ``b``; the model kernels of
        :mod:`.model` no longer form it).
    tq, qr : ndarray, shape (n,)
        Joint torques and accelerations of the model [N m, rad/s^2].
    gb : ndarray, shape (b,)
        ``Y_x^T r`` of the adaptation law.
    sc : ndarray, shape (8, d)
        Rows of task-vector scratch for the controllers.
    rot, pos, tmp, J6, a6, fq, qdd : ndarray
        Scratch of the kinematics and of the plant's forward dynamics.
    lower, upper : ndarray, shape (n,)
        Joint limits [rad or m] (``-inf``/``inf`` where unlimited): the loop stops a run whose
        joint leaves them.
    ch_theta : ChainArrays
        The nominal model with its ``mass``, ``h``, ``ibar`` scratch: the standard
        parameters of the base parameters the model is evaluated with
        (:func:`bilateral.robots.chain.base_dynamics.base_torque_into`).
    """

    ch: ChainArrays
    ch_nom: ChainArrays
    work: ChainWork
    work_nom: ChainWork
    task: np.ndarray
    q_home: np.ndarray
    R_home: np.ndarray
    p_home: np.ndarray
    cols: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    J: np.ndarray
    LU: np.ndarray
    perm: np.ndarray
    jdqd: np.ndarray
    Yb: np.ndarray
    tq: np.ndarray
    qr: np.ndarray
    gb: np.ndarray
    sc: np.ndarray
    rot: np.ndarray
    pos: np.ndarray
    tmp: np.ndarray
    J6: np.ndarray
    a6: np.ndarray
    fq: np.ndarray
    qdd: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    ch_theta: ChainArrays


def make_nd_arm(arms) -> NdArm:
    """The :class:`NdArm` of a :class:`~bilateral.robots.chain_arms.ChainArms` (fresh scratch
    arrays: one per run and thread)."""
    nom, true = arms.nominal, arms.true
    n, d, b = nom.dof, nom.task_dim, nom.base.count
    ch_nom = nom.model.arrays()
    return NdArm(
        ch=true.model.arrays(), ch_nom=ch_nom, work=make_work(n),
        work_nom=make_work(n), task=np.array([nom.task_code], dtype=np.int64),
        q_home=np.array(nom.home, dtype=float), R_home=np.ascontiguousarray(nom.home_pose.rot),
        p_home=np.ascontiguousarray(nom.home_pose.pos),
        cols=np.ascontiguousarray(nom.base.columns, dtype=np.int64),
        x=np.zeros(d), xd=np.zeros(d), J=np.zeros((d, n)), LU=np.zeros((d, n)),
        perm=np.zeros(d, dtype=np.int64), jdqd=np.zeros(d), Yb=np.zeros((n, b)),
        tq=np.zeros(n), qr=np.zeros(n), gb=np.zeros(b), sc=np.zeros((8, d)), rot=np.zeros((3, 3)),
        pos=np.zeros(3), tmp=np.zeros((3, 3)), J6=np.zeros((6, n)), a6=np.zeros(6),
        fq=np.zeros(n), qdd=np.zeros(n),
        lower=np.array(true.model.lower, dtype=float),
        upper=np.array(true.model.upper, dtype=float),
        ch_theta=ch_nom._replace(mass=np.zeros(n), h=np.zeros((n, 3)), ibar=np.zeros((n, 3, 3))))


@kernel(inline="always")
def kinematics_into(q, qd, arm):
    """``x``, ``J`` and ``xd = J qd`` of the true arm at ``(q, qd)``, into ``arm``; the link
    frames (and the joint transforms) at ``q`` are computed once, into ``arm.work``, for
    both."""
    task = arm.task[0]
    link_frames_into(q, arm.ch, arm.work)
    task_position_into(q, arm.q_home, arm.ch, task, arm.R_home, arm.p_home, arm.work, arm.rot,
                       arm.pos, arm.tmp, arm.x, False)
    task_jacobian_into(q, arm.ch, task, arm.work, arm.pos, arm.J6, arm.J, False)
    d, n = arm.J.shape
    for i in range(d):
        s = 0.0
        for j in range(n):
            s += arm.J[i, j] * qd[j]
        arm.xd[i] = s


@kernel(inline="always")
def measure_into(q, qd, arm):
    """The measurement of a tick: :func:`kinematics_into`, ``Jdot qd`` and the LU factors of
    ``J``; returns the smallest pivot of ``J`` relative to its largest (0 when singular)."""
    kinematics_into(q, qd, arm)
    task_jdot_qd_into(q, qd, arm.ch, arm.task[0], arm.work, arm.a6, arm.jdqd, False)
    return lu_factor_into(arm.J, arm.LU, arm.perm)
