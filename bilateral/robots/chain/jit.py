"""How the chain kernels and the dimension-generic loop are compiled: numba without its
reference counting.

numba's runtime (NRT) counts references to every array a compiled function receives: each
array taken out of a tuple, passed to a callee or held across a call is an atomic increment
and a decrement of the array's counter, and its optimiser removes only some of those pairs.
The chain kernels take a chain and its scratch as NamedTuples of arrays
(:class:`~bilateral.robots.chain.kernels.ChainArrays`, twelve arrays;
:class:`~bilateral.robots.chain.kernels.ChainWork`, twenty-seven), and the loop's kernels an arm
(:class:`~bilateral.controllers.nd.arm.NdArm`, some ninety arrays with its chains): compiled
with the runtime, the task kinematics of one PUMA 560 (``kinematics_into``) made 132
increments and 132 decrements per call, and spent about three quarters of its time on them
(``docs/nd-loop-speed.md``).

None of these functions allocates, returns an array or keeps one: every array belongs to the
caller for the whole call (the Python objects of a run's buffers outlive the loop), so the
counting protects nothing. :data:`KERNEL_OPTIONS` compiles them without the runtime: the same
machine arithmetic, without the counting. A function compiled so cannot allocate at all
(numba refuses ``np.empty`` in it at compile time), which also keeps a tick allocation-free
by construction. Functions that allocate (the rollouts) stay on ``njit``; they may call these.
"""

from __future__ import annotations

from numba import njit

KERNEL_OPTIONS = {"cache": True, "_nrt": False}
"""numba options of every kernel of a tick of the dimension-generic loop (``_nrt``: numba's
own option that switches its runtime, and so the reference counting, off)."""


def kernel(func=None, **options):
    """``numba.njit`` with :data:`KERNEL_OPTIONS` (and ``options``, ``inline="always"`` say);
    as ``@kernel`` or ``@kernel(**options)``."""
    opts = {**KERNEL_OPTIONS, **options}
    if func is None:
        return njit(**opts)
    return njit(**opts)(func)
