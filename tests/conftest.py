"""Settings shared by the whole suite.

Hypothesis runs derandomized by default (each property test draws the same examples on every
machine, so a new clone runs exactly what CI runs); ``HYPOTHESIS_PROFILE=explore`` searches new
random examples instead, with the same bounded sizes.
"""

import os
import signal

from hypothesis import settings

# A shell without job control starts a background command (`make test &` in a script) with
# SIGINT ignored, and Python then leaves it ignored: the Ctrl-C tests, and the commands they
# start (which inherit an ignored signal, but not a handler), would never see their interrupt.
# The suite restores Python's own handler in that case, in every worker.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

settings.register_profile("default", derandomize=True, deadline=None, database=None,
                          print_blob=True)
settings.register_profile("explore", derandomize=False, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


import sys  # noqa: E402

import pytest  # noqa: E402


@pytest.fixture(autouse=True)
def _parts_as_they_were():
    """Every test leaves the registries and the loaded plug-ins as it found them.

    A test that loads a plug-in through the CLI (``--plugin``) registers its parts for the rest
    of the process; without this, a later test on the same worker that loads the same file again
    would find its names taken.
    """
    from bilateral import plugins
    from bilateral.controllers import CONTROLLER_TABLES
    from bilateral.parts import REGISTRIES

    registries = [*REGISTRIES.values(), CONTROLLER_TABLES]
    saved = [r.snapshot() for r in registries]
    loaded = dict(plugins._LOADED)
    yield
    for registry, state in zip(registries, saved):
        if registry.version != state[1]:
            registry.restore(state)
    for key in set(plugins._LOADED) - set(loaded):
        module = plugins._LOADED.pop(key)
        sys.modules.pop(getattr(module, "__name__", ""), None)
