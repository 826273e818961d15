"""Controller pairs for chain arms of any task dimension (the dimension-generic loop).

Modules: :mod:`.registry` the records, :mod:`.layout` the vectors' layouts generated from the
dimensions, :mod:`.arm` one side's arrays, :mod:`.model` the task-space model on the base
parameters, :mod:`.linalg` small LU solves, :mod:`.proposed` the paper's pair,
:mod:`.position_position` the symmetric PD coupling, :mod:`.model_based` inverse dynamics
on the nominal models, :mod:`.position_force` the force-reflecting master and position-servo
slave, :mod:`.four_channel` Lawrence's four-channel architecture.
"""

from . import model_based as _model_based  # noqa: F401  (registers)
from . import position_position as _position_position  # noqa: F401  (registers)
from . import proposed as _proposed  # noqa: F401  (registers)
from . import position_force as _position_force  # noqa: F401  (registers, after the above)
from . import four_channel as _four_channel  # noqa: F401  (registers)
from .registry import ND_PAIRS, NdBuilt, NdControllerPair, register_nd_pair

__all__ = ["ND_PAIRS", "NdBuilt", "NdControllerPair", "register_nd_pair"]
