"""The contact environments as registered parts: ``environment.kind = "plane"`` (one wall),
``"surfaces"`` (several at once) and ``"tissue"`` (soft tissue behind one surface).

All three share one compiled kernel, :func:`~.surfaces.surfaces_force`, over the packed
surfaces (:mod:`.surfaces`); their builders pack the table's surfaces and run the checks of
:mod:`.checks` (a slave that starts inside a surface is an error, a step too long for the
contact's stiffness a warning).
"""

from __future__ import annotations

import math

import numpy as np

from ..interaction import Environment, register_environment
from .checks import check_contact
from .laws import LAW_CODES, LAW_HUNT_CROSSLEY, LAW_TISSUE
from .specs import PlaneSpec, SurfacesSpec, TissueSpec, surfaces_of
from .surfaces import (
    S_DAMPING, S_LAW, S_NORMAL, S_POINT, S_SHAPE, S_STIFFNESS, SURFACE_WIDTH, surfaces_force,
)


def pack_surfaces(spec) -> np.ndarray:
    """The packed parameters (:mod:`.surfaces`) of a contact environment's table."""
    surfaces = surfaces_of(spec)
    out = np.zeros(1 + SURFACE_WIDTH * len(surfaces))
    out[0] = len(surfaces)
    for i, s in enumerate(surfaces):
        o = 1 + i * SURFACE_WIDTH
        norm = math.hypot(*s.normal)
        law = LAW_CODES[s.law]
        out[o + S_POINT:o + S_POINT + 2] = s.point
        out[o + S_NORMAL:o + S_NORMAL + 2] = (s.normal[0] / norm, s.normal[1] / norm)
        out[o + S_LAW] = law
        out[o + S_STIFFNESS] = s.stiffness
        out[o + S_DAMPING] = s.damping
        out[o + S_SHAPE] = (s.exponent if law == LAW_HUNT_CROSSLEY
                            else s.stiffening if law == LAW_TISSUE else 0.0)
    return out


def build_contact(scenario) -> np.ndarray:
    """Check the scenario's contact environment against the slave and pack it."""
    check_contact(scenario)
    return pack_surfaces(scenario.environment)


CONTACT_KINDS = ("plane", "surfaces", "tissue")
"""The environment kinds of this package (the transparency metrics apply to them)."""

PLANE = register_environment(Environment(
    name="plane", summary="a unilateral wall (Kelvin-Voigt, Hunt-Crossley or tissue law) at a "
                          "point and normal of the task plane",
    spec=PlaneSpec, build=build_contact, force=surfaces_force, docs="docs/contact.md",
    module=__name__))

SURFACES = register_environment(Environment(
    name="surfaces", summary="several unilateral surfaces at once ([[environment.surfaces]]), "
                             "their forces added",
    spec=SurfacesSpec, build=build_contact, force=surfaces_force, docs="docs/contact.md",
    module=__name__))

TISSUE = register_environment(Environment(
    name="tissue", summary="soft tissue behind a surface: exponential stiffening, "
                           "Hunt-Crossley damping",
    spec=TissueSpec, build=build_contact, force=surfaces_force, docs="docs/contact.md",
    module=__name__))
