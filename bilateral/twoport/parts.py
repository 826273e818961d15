"""Which registered parts the linearisation knows, and how each is linearised.

The loop's kernels are differentiated numerically (:mod:`.linearise`), which is exact to the
difference's error only where they are smooth at the operating point. So every part the
linearisation accepts is listed here, with what it does to make a part smooth:

- controller pairs: ``model-based``, ``position-position``, ``position-force``,
  ``four-channel`` as they are; ``proposed`` with its adaptation frozen (``theta_hat`` is held
  at its value: its states leave the model) and its switching replaced (below);
- channels: ``ideal`` and ``delay`` (a constant delay of ``d`` ticks is ``z^-d``, exactly),
  ``wave`` (scattering, the wave filter and the drift correction are linear:
  :mod:`.wave_channel`);
- operators and environments: ``paper`` (linear in ``x``, ``xd``).

**Sliding mode.** ``switching = "saturation"`` is smooth where ``|S| < phi``, which holds at
an operating point at rest (``S = 0``): its slope ``K_g / phi`` is kept. ``switching = "sign"``
has no derivative at ``S = 0``; it is replaced by its discrete equivalent control, the
saturation of slope ``1 / dt`` (``K_g sat(S / phi)`` with ``K_g / phi = 1 / dt``), which on the
nominal model brings ``S`` to zero in one tick: the sliding motion ``S = 0`` that the switching
keeps, and no chatter.

A part not listed has no linearisation: :func:`check_linearisable` says so in one line.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError

PAIRS = ("proposed", "model-based", "position-position", "position-force", "four-channel")
CHANNELS = ("ideal", "delay", "wave")
OPERATORS = ("paper",)
ENVIRONMENTS = ("paper",)


def check_linearisable(scenario) -> None:
    """Raise if a part of ``scenario`` has no linearisation.

    Raises
    ------
    ParameterError
        The controller pair, channel, operator or environment is not one of those listed in
        the module doc.
    """
    for key, value, known in (("controllers.kind", scenario.controllers.kind, PAIRS),
                              ("channel.kind", scenario.channel.kind, CHANNELS),
                              ("operator.kind", scenario.operator.kind, OPERATORS),
                              ("environment.kind", scenario.environment.kind, ENVIRONMENTS)):
        if value not in known:
            raise ParameterError(f"{key} = {value!r} has no linearisation; expected one of "
                                 f"{', '.join(known)}")


def smooth_params(scenario, dt: float, master_params, slave_params):
    """Copies of the packed parameters the linearisation differentiates, and notes on what was
    changed (see the module doc)."""
    mp, sp = np.array(master_params, float), np.array(slave_params, float)
    notes = []
    if scenario.controllers.kind == "proposed":
        from ..controllers import slave_sliding_mode as smc

        notes.append("adaptation frozen: theta_hat held at its value")
        if scenario.controllers.slave.switching == "sign":
            kg = smc.PARAMS.slice("k_g")
            phi = sp[smc.PARAMS.offset["phi"]]
            sp[kg] = phi / dt
            notes.append(f"sliding mode: sign(S) replaced by its discrete equivalent control "
                         f"(slope 1/dt = {1.0 / dt:g} 1/s)")
        else:
            notes.append("sliding mode: boundary layer, slope K_g / phi")
    return mp, sp, notes


def smooth_modes(scenario, modes):
    """The pair's ``modes`` (``(master, slave)``, as :func:`smooth_params` needs them): the
    slave's ``sign`` switching becomes the saturation whose slope :func:`smooth_params` sets."""
    if scenario.controllers.kind != "proposed":
        return modes
    from ..controllers import slave_sliding_mode as smc

    slave = dict(modes[1])
    slave[smc.SWITCHING_MODE.name] = smc.SWITCHING_MODE.code("saturation")
    return modes[0], tuple(sorted(slave.items()))


def frozen_master_states(scenario) -> tuple[int, ...]:
    """Master-state entries held constant (the frozen adaptation)."""
    from ..controllers.layout import MASTER_STATE_LAYOUT

    sl = MASTER_STATE_LAYOUT.slice("theta")
    return tuple(range(sl.start, sl.stop))
