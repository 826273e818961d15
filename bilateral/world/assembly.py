"""The compiled tick of a world run, assembled per combination of parts and dimensions.

:func:`compiled_world_tick` binds :mod:`bilateral.world.tick`'s templates to the same compiled
pieces the dimension-generic loop uses for the scenario (the pair's steps, the channel, the
operator, ``exchange``, ``log_row``: :mod:`bilateral.loop.nd.assembly`, which caches them), so
the controllers, the channel and the master's plant are those of the compiled loop.
"""

from __future__ import annotations

from ..loop.assembly import _ident, _source_tag
from ..loop.nd import assembly as _nd
from ..loop.nd import rk4 as _rk4
from ..loop.nd import run as _nd_run
from . import tick as _tick


def compiled_world_tick(run):
    """:func:`~bilateral.world.tick.world_tick` compiled for a packed run
    (:class:`~bilateral.loop.nd.packing.NdRun`)."""
    pair, channel, dims, built = run.pair, run.channel, run.dims, run.built
    tag = dims.tag
    master, slave = _nd.pair_steps(pair, dims, built)
    op_rec, op_native, _, op_modes = run.force_parts["operator"]
    op = _nd._force_kernel("operator", op_rec, op_native, op_modes)
    k = _nd.loop_constants(dims)
    op_tag = _nd.force_tag("operator", op_rec, op_native, op_modes)
    arm_qdd = _nd._compile(_nd_run._arm_qdd, "_arm_qdd_nd")
    deriv = _nd._compile(_tick.master_deriv, f"master_deriv__{op_tag}__{tag}", **k,
                         nd_operator_force=op, _arm_qdd=arm_qdd)
    stages = _nd._compile(_rk4.rk4_stages, f"rk4_stages_master__{op_tag}__{tag}",
                          stage_deriv=deriv)
    integrate = _nd._compile(_tick.integrate_master, f"integrate_master__{op_tag}__{tag}",
                             **k, master_deriv=deriv, _arm_qdd=arm_qdd, rk4_stages=stages)
    parts_tag = (f"{_ident(pair.name)}__{_ident(channel.name)}__{op_tag}__{tag}"
                 f"{_nd.modes_tag(built)}{_source_tag(pair.master_step, pair.slave_step, channel.send, channel.receive)}")
    exchange = _nd._compile(_nd_run.exchange, f"exchange__{parts_tag}", **k,
                            master_step=master, slave_step=slave, channel_send=channel.send,
                            channel_receive=channel.receive)
    log_row = _nd._compile(_nd_run.log_row, f"log_row_nd__{tag}", **k)
    wrench = _nd._compile(_tick.sensor_wrench_into, "sensor_wrench_into")
    tick = _nd._compile(_tick.world_tick, f"world_tick__{parts_tag}", **k,
                        nd_operator_force=op, exchange=exchange, log_row=log_row,
                        integrate_master=integrate, sensor_wrench_into=wrench)
    return _nd._compile(_tick.world_ticks, f"world_ticks__{parts_tag}", world_tick=tick)
