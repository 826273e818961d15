"""Robot models: the paper's planar 3R arm."""

from .planar3r import LINK_MODELS, SINGULARITY_TOL, Planar3R

__all__ = ["Planar3R", "SINGULARITY_TOL", "LINK_MODELS"]
