"""The model-based pair for any task dimension, on chain arms (``controllers.kind =
"model-based"``).

As :mod:`bilateral.controllers.model_based`: the proposed pair's impedance targets (``M_d``,
``B_d``, ``K_d`` of ``[controllers.master]`` and ``[controllers.slave]``) realised by inverse
dynamics on the nominal models, no adaptation, no sliding mode. The steps are the chain
versions of the proposed pair's (:mod:`.proposed`) with the adaptation off and ``K_g = 0``,
where the integral surface no longer enters the command (it is still logged as ``S``, the
surface the sliding-mode slave would see).
"""

from __future__ import annotations

import numpy as np

from .layout import constants, layouts
from ..master_impedance import ADAPTATION_MODE, PROJECTION_MODE
from ..slave_sliding_mode import SWITCHING_MODE
from .proposed import (
    _impedance, master_params, nd_master_impedance_step, nd_sliding_mode_step, slave_params,
)
from .registry import NdBuilt, NdControllerPair, layout_constants, register_nd_pair


def build_nd_model_based(scenario, master, slave) -> NdBuilt:
    """Packed parameters and states of the model-based pair on chain arms."""
    ms, ss = scenario.controllers.master, scenario.controllers.slave
    d = master.task_dim
    bm, bs = master.nominal.base.count, slave.nominal.base.count
    theta0 = master.nominal.theta
    mp = master_params(d, bm).pack(
        **_impedance("controllers.master", ms, d),
        gamma_inv=np.zeros(bm), lam=np.zeros((d, d)), theta_min=theta0, theta_max=theta0)
    mstate = np.zeros(layouts(d, master.dof, bm, "master")["state"].size)
    mc = constants(d, master.dof, bm, "master")
    mstate[mc["ST_THETA"]:mc["ST_THETA"] + bm] = theta0
    mstate[mc["ST_XR"]:mc["ST_XR"] + d] = master.true.task_position(master.q0)
    sp = slave_params(d, bs).pack(**_impedance("controllers.slave", ss, d), k_g=np.zeros(d),
                                  phi=1.0, theta=slave.nominal.theta)
    sstate = np.zeros(layouts(d, slave.dof, bs, "slave")["state"].size)
    return NdBuilt(mp, mstate, sp, sstate, layout_constants(master_params(d, bm), "P_"),
                   layout_constants(slave_params(d, bs), "P_"),
                   master_modes={ADAPTATION_MODE.name: ADAPTATION_MODE.code("off"),
                                 PROJECTION_MODE.name: 0},
                   slave_modes={SWITCHING_MODE.name: SWITCHING_MODE.code("sign")})


ND_MODEL_BASED = register_nd_pair(NdControllerPair(
    name="model-based", summary="inverse dynamics on the nominal chain models, the proposed "
                                "pair's targets, no adaptation, no sliding mode",
    build=build_nd_model_based, master_step=nd_master_impedance_step,
    slave_step=nd_sliding_mode_step, docs="docs/chain-loop.md", module=__name__,
    master_modes=(ADAPTATION_MODE, PROJECTION_MODE), slave_modes=(SWITCHING_MODE,)))
