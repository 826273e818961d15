"""The integration's slim views (:mod:`bilateral.loop.nd.plant_view`) are the arm's and the
buffers' own arrays under the same names.

The loop passes a ``PlantArm`` of each arm and a ``StageWork`` of its buffers to the
integration instead of the whole ``NdArm`` and ``NdWork`` (fewer words per call). The kernels
read them by field name, so each field must exist under that name in the whole record, and
must be the same memory: the first RK4 stage reuses the link frames that the tick's
measurement wrote into the arm.
"""

from __future__ import annotations

import numpy as np

import bilateral
from bilateral.controllers.nd.arm import NdArm
from bilateral.loop.nd import loop_args, pack_nd
from bilateral.loop.nd.assembly import NdWork
from bilateral.loop.nd.plant_view import PlantArm, PlantWork, StageWork, plant_view, stage_view
from bilateral.robots.chain.jit import kernel
from bilateral.robots.chain.kernels import ChainWork


def test_every_field_of_a_view_is_a_field_of_the_whole_record():
    assert set(PlantArm._fields) <= set(NdArm._fields)
    assert set(PlantWork._fields) <= set(ChainWork._fields)
    assert set(StageWork._fields) <= set(NdWork._fields)


@kernel
def _write_through(arm, w, value):
    v, s = plant_view(arm), stage_view(w)
    v.work.Rw[0, 0, 0] = value
    v.work.IA[0, 0, 0] = value
    v.ch.mass[0] = value
    v.x[0] = value
    v.fq[0] = value
    s.k3[0] = value
    s.f_stage[0] = value


def test_a_write_through_a_view_is_a_write_to_the_arm_and_the_buffers():
    run = pack_nd(bilateral.load_scenario("mass-damper-pp", {"simulation.duration": 0.01}))
    _, plant, _, _, _, work = loop_args(run)
    arm = plant[0]
    _write_through(arm, work, 7.5)
    got = (arm.work.Rw[0, 0, 0], arm.work.IA[0, 0, 0], arm.ch.mass[0], arm.x[0], arm.fq[0],
           work.k3[0], work.f_stage[0])
    assert np.all(np.array(got) == 7.5), got
