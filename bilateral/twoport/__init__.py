"""Frequency-domain analysis of the loop as a two-port (``docs/analysis.md``).

- :func:`analyze` -- linearise a scenario and compute ``H``, ``Z_t``, the stability criteria
  and the Z-width (:class:`Analysis`);
- :func:`linearise` -- the python-control models alone (:class:`LinearLoop`);
- :mod:`.onedof` -- the 1-DOF linear pair in closed form;
- :mod:`.crosscheck` -- the linearisation against the simulator;
- :mod:`.delay_free`, :mod:`.delayed` -- the loop with its delays as ``z^-d`` factors on a
  small delay-free model (:class:`~.delayed.DelayedLTI`), and its eigenvalues by ARPACK;
- :mod:`.scattering` -- the coupled-axes criterion as ``mu`` of the scattering matrix;
- :mod:`.passive_zwidth` -- Colgate and Brown's passivity-based Z-width of a 1-DOF device.
"""

from .analysis import Analysis, analyze
from .criteria import llewellyn, multiport_margin
from .hybrid import hybrid_from_admittance, transmitted_impedance, transparency_error, z_width
from .linearise import LinearLoop, linearise
from .onedof import OneDofPair

__all__ = ["Analysis", "LinearLoop", "OneDofPair", "analyze", "hybrid_from_admittance",
           "linearise", "llewellyn", "multiport_margin", "transmitted_impedance",
           "transparency_error", "z_width"]
