"""The compiled closed loop: both arms, operator, environment, channel and controllers.

Every control tick ``k`` (period ``dt``, zero-order hold):

1. measure both arms (task pose from home, task velocity) and the interaction forces;
2. the slave's packet ``(x_s, f_e)`` passes the channel to the master;
3. the master controller gives ``f_m``, ``a_m``; its packet ``(x_m, xd_m, a_m)`` passes the
   channel to the slave; the slave controller gives ``f_s``;
4. one row is logged every ``log_every`` ticks (the state at ``t_k`` and the commands applied
   over the tick);
5. the joint torques ``J^T f_m``, ``J^T f_s`` are held while both arms, with the operator's
   and environment's forces evaluated continuously, are integrated over ``[t_k, t_k + dt)``
   by ``substeps`` RK4 steps; the new state is checked (finite, away from the singularity,
   joint speeds below ``max_speed``) and the loop stops at the first failure.

The channel delays each direction by ``delay_steps`` ticks (0: ideal).

Modules: :mod:`.run` the loop's template, :mod:`.kernels` the small kernels of a tick,
:mod:`.planar_plant` the plant of two planar 3R arms, :mod:`.status` the divergence checks,
:mod:`.assembly` one compiled specialisation per controller pair.

Speed (docs/performance.md). Nothing in a tick allocates: the arm kernels work on floats and
tuples of floats (:func:`~bilateral.robots.planar3r_kernels.arm_trig` and friends), so LLVM keeps
them in registers, and no kernel called in a tick can raise, so no array is reference-counted.
Work that a tick would otherwise repeat is done once, without changing a single rounding: the
sines and cosines of the measured joint angles serve the measurement, both controllers (each
pair's steps receive them as ``meas``), RK4 stage 1 (same state, same time) and the
singularity check; ``alpha_0(t)`` is evaluated once per distinct stage time (stages 2 and 3
share ``t + h/2``; the last stage's time is usually the next tick's). The results are
bit-identical to the straightforward loop, which evaluates everything anew at every stage
(``tests/perf``).

The batch kernel runs many closed loops in one compiled call, spread over threads; each run
executes exactly the single-run loop, so a run gives the same bits alone or in a batch.
"""

from .assembly import Parts, compiled_batch, compiled_loop, compiled_plant_rhs, parts_of
from .planar_plant import plant_rhs_into
from .status import (
    STATUS_MESSAGES,
    STATUS_NONFINITE,
    STATUS_OK,
    STATUS_SINGULAR_MASTER,
    STATUS_SINGULAR_SLAVE,
    STATUS_SPEED,
)

__all__ = [
    "STATUS_MESSAGES", "STATUS_NONFINITE", "STATUS_OK", "STATUS_SINGULAR_MASTER",
    "STATUS_SINGULAR_SLAVE", "STATUS_SPEED", "Parts", "compiled_batch", "compiled_loop",
    "compiled_plant_rhs", "parts_of",
    "plant_rhs_into",
]
