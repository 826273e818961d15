"""The kernels of a tick of the dimension-generic loop are compiled without numba's reference
counting (``bilateral/robots/chain/jit.py``): every kernel of the chain modules, and every
function the assembled loop of a chain scenario calls that the loop's own modules define.

Their numbers are those of the compiled-with-counting kernels (the counting does no
arithmetic): the agreement tests with Pinocchio and MuJoCo and the reuse tests run on them.
"""

from __future__ import annotations

import numpy as np
import pytest
from numba.core.dispatcher import Dispatcher
from numba.core.errors import TypingError

import bilateral
from bilateral.compare import with_controller
from bilateral.controllers.nd import arm, linalg, model
from bilateral.loop.nd import forces, loop_of, pack_nd, status
from bilateral.robots.chain import aba, base_dynamics, kernels, regressor, tasks
from bilateral.robots.chain.jit import kernel

MODULES = (kernels, tasks, regressor, aba, base_dynamics, arm, linalg, model, forces, status)
# the packages whose functions the assembled loop takes without counting; the channels'
# and the 3-vector operators' kernels are the planar loop's and keep numba's defaults
OWN = ("bilateral.robots.chain.", "bilateral.controllers.nd.", "bilateral.loop.nd.")


def _without_runtime(dispatcher) -> bool:
    return dispatcher.targetoptions.get("_nrt") is False


def test_every_kernel_of_the_chain_modules_is_compiled_without_the_runtime():
    found = [(mod.__name__, name, obj) for mod in MODULES for name, obj in vars(mod).items()
             if isinstance(obj, Dispatcher) and obj.py_func.__module__ == mod.__name__]
    assert len(found) >= 35, len(found)  # the modules' kernels were found at all
    counted = [f"{mod}.{name}" for mod, name, obj in found if not _without_runtime(obj)]
    assert counted == []


def _reachable(dispatcher):
    """The dispatchers a compiled function calls, by the globals of its Python function."""
    seen, todo = {}, [dispatcher]
    while todo:
        d = todo.pop()
        if id(d) in seen:
            continue
        seen[id(d)] = d
        names = d.py_func.__code__.co_names
        todo.extend(v for k, v in d.py_func.__globals__.items()
                    if k in names and isinstance(v, Dispatcher))
    return list(seen.values())


@pytest.mark.parametrize("name, kind", [("puma560-fig4", "proposed"),
                                        ("haptic3-puma560", "position-position")])
def test_the_assembled_loop_calls_its_own_kernels_without_the_runtime(name, kind):
    scenario = with_controller(
        bilateral.load_scenario(name, {"simulation.duration": 0.01}), kind)
    loop = loop_of(pack_nd(scenario))  # assembled, not compiled: nothing runs here
    own = [d for d in _reachable(loop) if d.py_func.__module__.startswith(OWN)]
    names = {d.py_func.__code__.co_name for d in own}
    # the loop, its tick's pieces, both controllers' steps and the chain kernels under them
    assert {"run_nd_loop", "exchange", "integrate_tick", "plant_deriv", "log_row",
            "measure_into", "aba_forward_dynamics_into"} <= names, names
    if kind == "proposed":  # the model and the adaptation law without forming Y_b
        assert {"base_torque_into", "base_regressor_t_into"} <= names, names
    assert [d.py_func.__qualname__ for d in own if not _without_runtime(d)] == []


def test_a_kernel_cannot_allocate():
    # compiled without the runtime, an allocation is refused when the kernel compiles: a tick
    # made of such kernels cannot allocate an array
    @kernel(cache=False)
    def allocates(n):
        return np.empty(n).shape[0]

    with pytest.raises(TypingError, match="empty"):
        allocates(3)
