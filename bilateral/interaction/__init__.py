"""Operator and environment models of the paper (Section II.B)."""

from .models import Interaction, pack_interaction

__all__ = ["Interaction", "pack_interaction"]
