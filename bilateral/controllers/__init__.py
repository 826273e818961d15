"""Controller pairs: the paper's (``proposed``) and the baselines it is compared with.

Each pair is one module that registers itself (:mod:`.registry`); importing this package
registers the built-in ones, in the order ``bilateral list --parts`` shows them.
"""

from . import proposed  # noqa: F401  (registers "proposed")
from . import model_based  # noqa: F401  (registers "model-based")
from . import position_position  # noqa: F401  (registers "position-position")
from . import position_force  # noqa: F401  (registers "position-force")
from . import four_channel  # noqa: F401  (registers "four-channel")
from .registry import (
    CONTROLLER_PAIRS,
    CONTROLLER_TABLES,
    BuiltControllers,
    ControllerPair,
    ControllerTable,
    controller_pair,
    register_controller_pair,
)

__all__ = [
    "CONTROLLER_PAIRS", "CONTROLLER_TABLES", "BuiltControllers", "ControllerPair",
    "ControllerTable", "controller_pair", "register_controller_pair",
]
