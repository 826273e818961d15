"""Position and force scaling between master and slave, and a clutch, at the master site.

The ``[mapping]`` table (:class:`.spec.MappingSpec`) maps what the master sends (its position,
velocity and acceleration become the slave's reference) and what it receives (the slave's
position and force, in the master's coordinates and scale); a clutch interval holds the slave's
reference while the master moves freely, and re-indexes the offset on release. The mapping is
composed with the scenario's channel (:mod:`.channel`, kernels in :mod:`.kernels`), so both
loops (the planar one and the dimension-generic one) and every controller pair use it
unchanged. See docs/scaling.md.
"""

from .spec import MappingSpec

__all__ = ["MappingSpec"]
