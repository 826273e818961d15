"""The dimension-generic loop assembled per combination of parts and dimensions.

:func:`compiled_nd_loop` compiles :func:`bilateral.loop.nd.run.run_nd_loop` and the kernels
it calls with the parts' kernels and the dimensions bound as globals (see
:mod:`bilateral._specialise`): the task dimension, the joint counts, the number of base
parameters and every layout offset are compile-time constants of that specialisation, so no
loop pays for another's sizes and a tick allocates nothing. The pair's modes
(:mod:`bilateral.modes`, ``NdBuilt.master_modes``) are bound the same way, so each combination
of modes is a specialisation too. Each specialisation is cached on disk (numba) under a name
that spells its parts, modes and dimensions, and kept for the process.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from ..._specialise import respecialise
from ...controllers.nd.layout import constants
from ...modes import mode_tag
from ...robots.chain.jit import KERNEL_OPTIONS
from ...trace_layout_nd import column_offsets
from ...channels.registry import no_decode
from ...mapping.channel import is_mapped
from ..assembly import _ident, _source_tag, part_modes_tag
from . import forces as _forces
from . import rk4 as _rk4
from . import run as _run

_CACHE: dict = {}
_INLINE = {"inline": "always"}


class Dims(NamedTuple):
    """The sizes one loop is compiled for: task dimension, joints and base parameters of
    each arm."""

    d: int
    n_m: int
    n_s: int
    b_m: int
    b_s: int

    @property
    def tag(self) -> str:
        return f"d{self.d}_nm{self.n_m}_ns{self.n_s}_bm{self.b_m}_bs{self.b_s}"


class NdWork(NamedTuple):
    """The loop's buffers besides the arms' (allocated once per run by :func:`nd_work`)."""

    y: np.ndarray
    y_prev: np.ndarray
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
    min_: np.ndarray
    mout: np.ndarray
    sin_: np.ndarray
    sout: np.ndarray
    buf_sm: np.ndarray
    buf_ms: np.ndarray
    cs_sm: np.ndarray
    cs_ms: np.ndarray
    pk_sm: np.ndarray
    pk_ms: np.ndarray
    theta_log: np.ndarray


def nd_work(dims: Dims, y0, chan) -> NdWork:
    """Fresh buffers for one run: the plant state starts at ``y0``; ``chan`` the
    :class:`~bilateral.channels.ChannelSetup`."""
    d, nm, ns, bm, bs = dims
    cm, cs = constants(d, nm, bm, "master"), constants(d, ns, bs, "slave")
    ms, sm = chan
    y0 = np.array(y0, dtype=float)
    m = y0.shape[0]
    return NdWork(
        y=y0.copy(), y_prev=y0.copy(), yt=np.zeros(m), k1=np.zeros(m), k2=np.zeros(m),
        k3=np.zeros(m), k4=np.zeros(m), tau_m=np.zeros(nm), tau_s=np.zeros(ns), fh=np.zeros(d),
        fe=np.zeros(d), f_stage=np.zeros(d), min_=np.zeros(cm["N_IN"]),
        mout=np.zeros(cm["N_OUT"]), sin_=np.zeros(cs["N_IN"]), sout=np.zeros(cs["N_OUT"]),
        buf_sm=np.zeros((sm.rows, 2 * d)), buf_ms=np.zeros((ms.rows, 3 * d)),
        cs_sm=np.zeros(sm.int_state, dtype=np.int64), cs_ms=np.zeros(ms.int_state,
                                                                     dtype=np.int64),
        pk_sm=np.zeros(2 * d), pk_ms=np.zeros(3 * d), theta_log=np.zeros(bm + d))


def _rebind_key(value):
    """A bound value as a cache key: numbers and strings by value (two equal offsets are
    distinct objects above 256, and a freed one's ``id`` can be another's), kernels by
    identity."""
    return ("=", value) if isinstance(value, (bool, int, float, str)) else ("id", id(value))


def _compile(template, name, options=None, **rebind):
    key = (name, template, tuple(sorted((options or {}).items())),
           tuple(sorted((k, _rebind_key(v)) for k, v in rebind.items())))
    func = _CACHE.get(key)
    if func is None:
        # without numba's reference counting, as the chain kernels (robots/chain/jit.py)
        func = njit(**{**KERNEL_OPTIONS, **(options or {})})(
            respecialise(template, name, **rebind))
        _CACHE[key] = func
    return func


def _step(pair, which: str, consts: dict, tag: str):
    """A controller step compiled with its side's layout and parameter offsets, and its
    helpers (``pair.helpers``, each compiled with those listed before it bound)."""
    template = getattr(pair, f"{which}_step")
    helpers = {}  # in order: a helper may call the ones listed before it
    for h, f in pair.helpers.items():
        helpers[h] = _compile(f, f"{h.strip('_')}__{_ident(pair.name)}_{which}__{tag}",
                              **consts, **helpers)
    return _compile(template, f"{template.__name__}__{tag}{_source_tag(template)}",
                    **consts, **helpers)


def modes_tag(built) -> str:
    """``__m_<master modes>__s_<slave modes>`` of a pair's built modes
    (:func:`~bilateral.modes.mode_tag`), empty without modes."""
    m, s = built.master_modes, built.slave_modes
    return f"__m_{mode_tag(m)}__s_{mode_tag(s)}" if m or s else ""


def pair_steps(pair, dims: Dims, built) -> tuple:
    """``(master_step, slave_step)`` of ``pair`` compiled for ``dims`` with the layout
    offsets, the built parameter offsets and the built modes bound."""
    d, nm, ns, bm, bs = dims
    out = []
    for which, n, b, own, modes in (("master", nm, bm, built.master_constants,
                                     built.master_modes),
                                    ("slave", ns, bs, built.slave_constants, built.slave_modes)):
        tag = f"d{d}_n{n}_b{b}" + (f"_{mode_tag(modes)}" if modes else "")
        out.append(_step(pair, which, {**constants(d, n, b, which), **own, **dict(modes)}, tag))
    return tuple(out)


def _force_kernel(kind: str, record, native, modes=()):
    """The loop's kernel of an operator or environment (``kind``): ``native`` if given, else
    the record's 3-vector kernels bound to ``modes`` and wrapped."""
    if native is not None:
        return native
    tag = f"{force_tag(kind, record, native, modes)}{_source_tag(*_kernels_of(kind, record))}"
    if kind == "operator":
        drive, force = record.kernels(modes)
        return _compile(_forces.adapted_operator_force, f"adapted_operator_force__{tag}",
                        operator_drive=drive, operator_force=force)
    (force,) = record.kernels(modes)
    return _compile(_forces.adapted_environment_force, f"adapted_environment_force__{tag}",
                    environment_force=force)


def force_tag(kind: str, record, native, modes=()) -> str:
    """The name of an operator's or environment's kernel in the loop's names: the record's,
    ``_nd`` for a native kernel, and its modes (``__o_...``, ``__e_...``)."""
    own = part_modes_tag(modes, ()) if kind == "operator" else part_modes_tag((), modes)
    return f"{_ident(record.name)}{'_nd' if native is not None else ''}{own}"


def _kernels_of(kind, record):
    return (record.drive, record.force) if kind == "operator" else (record.force,)


def loop_constants(dims: Dims) -> dict[str, int]:
    """The integers the loop's templates read (see :mod:`bilateral.loop.nd.run`)."""
    d, nm, ns, bm, bs = dims
    cm, cs = constants(d, nm, bm, "master"), constants(d, ns, bs, "slave")
    out = {"D": d, "NM": nm, "NS": ns, "BM": bm}
    out.update({f"MI_{k[3:]}": v for k, v in cm.items() if k.startswith("IN_")})
    out.update({f"MO_{k[4:]}": v for k, v in cm.items() if k.startswith("OUT_")})
    out.update({f"MS_{k[3:]}": v for k, v in cm.items() if k.startswith("ST_")})
    out.update({f"SI_{k[3:]}": v for k, v in cs.items() if k.startswith("IN_")})
    out.update({f"SO_{k[4:]}": v for k, v in cs.items() if k.startswith("OUT_")})
    cols, _ = column_offsets(nm, ns, d, bm)
    out.update({f"COL_{k.upper() if k != 'S' else 'S'}": v for k, v in cols.items()})
    return out


def compiled_nd_loop(pair, channel, force_parts, dims: Dims, built):
    """:func:`~bilateral.loop.nd.run.run_nd_loop` compiled for a pair
    (:class:`~bilateral.controllers.nd.NdControllerPair`), a channel record, the operator and
    environment of :func:`~bilateral.loop.nd.forces.nd_force_parts`, the dimensions and the
    pair's built parameter offsets and modes (``built``:
    :class:`~bilateral.controllers.nd.NdBuilt`)."""
    tag = dims.tag
    master, slave = pair_steps(pair, dims, built)
    (op_rec, op_native, _, op_modes), (env_rec, env_native, _, env_modes) = (
        force_parts["operator"], force_parts["environment"])
    op = _force_kernel("operator", op_rec, op_native, op_modes)
    env = _force_kernel("environment", env_rec, env_native, env_modes)
    k = loop_constants(dims)
    forces_tag = (f"{force_tag('operator', op_rec, op_native, op_modes)}__"
                  f"{force_tag('environment', env_rec, env_native, env_modes)}")
    arm_qdd = _compile(_run._arm_qdd, "_arm_qdd_nd")
    deriv = _compile(_run.plant_deriv, f"plant_deriv__{forces_tag}__{tag}", **k,
                     nd_operator_force=op, nd_environment_force=env, _arm_qdd=arm_qdd)
    measured = _compile(_run.measured_deriv, f"measured_deriv__{tag}", **k,
                        _arm_qdd=arm_qdd)
    stages = _compile(_rk4.rk4_stages, f"rk4_stages__{forces_tag}__{tag}", _INLINE,
                      stage_deriv=deriv)
    integrate = _compile(_run.integrate_tick, f"integrate_tick__{forces_tag}__{tag}", _INLINE,
                         plant_deriv=deriv, measured_deriv=measured, rk4_stages=stages)
    parts_tag = (f"{_ident(pair.name)}__{_ident(channel.name)}__{forces_tag}__{tag}"
                 f"{modes_tag(built)}{_source_tag(pair.master_step, pair.slave_step, channel.send, channel.receive)}")
    exchange = _compile(_run.exchange, f"exchange__{parts_tag}", _INLINE, **k,
                        master_step=master, slave_step=slave, channel_send=channel.send,
                        channel_receive=channel.receive,
                        channel_decode=channel.decoder if is_mapped(channel) else no_decode)
    log_row = _compile(_run.log_row, f"log_row_nd__{tag}", _INLINE, **k)
    # nogil: a batch runs the loop on a pool of threads (bilateral/batch_nd.py); the name
    # says so, since numba's disk cache does not tell a nogil compilation from another
    return _compile(_run.run_nd_loop, f"run_nd_loop_nogil__{parts_tag}", {"nogil": True}, **k,
                    nd_operator_force=op, nd_environment_force=env, exchange=exchange,
                    log_row=log_row, integrate_tick=integrate)
