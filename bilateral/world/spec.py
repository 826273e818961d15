"""The ``[slave.world]`` table: which MJCF scene is the slave's world and which sensors measure
the environment force."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import field_validator

from ..specs import Spec

SCENES_DIR = Path(__file__).parent / "scenes"
"""The package's built-in scenes (``scene = "planar3r-wall"`` names ``planar3r-wall.xml``)."""


def builtin_scenes() -> tuple[str, ...]:
    """Names of the built-in scenes."""
    return tuple(sorted(p.stem for p in SCENES_DIR.glob("*.xml")))


class WorldSpec(Spec):
    """``[slave.world]``: the slave arm and its surroundings in a MuJoCo scene.

    Attributes
    ----------
    kind : {"mujoco"}
        The simulator of the world.
    scene : str
        A built-in scene's name (:func:`builtin_scenes`) or the path of an MJCF file
        (relative paths from the working directory, as ``model`` of an arm).
    sensor : str
        Name of the scene's ``<force>`` sensor; its site is the slave's tool point.
    torque_sensor : str
        Name of the ``<torque>`` sensor on the same site; needed when the slave's task has
        rotations (``planar``, ``pose``), ignored by a ``position`` task; ``""`` for none.
    """

    kind: Literal["mujoco"] = "mujoco"
    scene: str
    sensor: str = "ee_force"
    torque_sensor: str = "ee_torque"

    @field_validator("scene", "sensor")
    @classmethod
    def _non_empty(cls, v):
        if not v.strip():
            raise ValueError("expected a non-empty name")
        return v

    def scene_path(self) -> Path:
        """The MJCF file the scene names (a built-in's file, else the path as given)."""
        builtin = SCENES_DIR / f"{self.scene}.xml"
        if "/" not in self.scene and "\\" not in self.scene and builtin.is_file():
            return builtin
        return Path(self.scene)
