"""Building blocks of every part's scenario table: the frozen pydantic base and the checks.

Every kind of part (controller pairs, channels, environments, operators, robots) declares its
scenario table as a subclass of :class:`Spec`; the scenario schema is assembled from those
tables (``bilateral.scenario``). This module is a leaf: it imports nothing of the package but
the errors and the validation helpers, so that a part's module can define its spec without
importing the scenario.
"""

from __future__ import annotations

import json
import math
from typing import Union

import numpy as np
from pydantic import BaseModel, ConfigDict, model_validator

from .errors import ParameterError, ParameterTypeError
from .validation import as_matrix3

Vector3 = tuple[float, float, float]
Matrix = Union[float, list[float], list[list[float]]]
"""A scalar (times the identity), a diagonal (list of 3) or a full 3x3 matrix."""
VectorOrScalar = Union[float, list[float]]
"""A scalar (every axis) or one value per axis (list of 3)."""


def _strip(exc: ParameterError) -> str:
    return str(exc).split(": ", 1)[-1]


def _floats(value) -> np.ndarray:
    """``value`` as a float array; rows of unequal length are a ``ValueError`` that says so."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"expected numbers in rows of equal length, got {value!r}") from None


def spd(value):
    """``value`` if it is a symmetric positive definite matrix (scalar, diagonal or 3x3)."""
    try:
        as_matrix3("value", value, spd=True)
    except (ParameterError, ParameterTypeError) as exc:
        raise ValueError(_strip(exc)) from None
    return value


def vec3_or_scalar(value):
    """``value`` if it is a finite number or a finite list of 3."""
    arr = _floats(value)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape != (3,)):
        raise ValueError(f"expected a number or a list of 3, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"expected finite values, got {value}")
    return value


def finite(value):
    """``value`` if every number in it is finite."""
    arr = _floats(value)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"expected finite values, got {value}")
    return value


def nonnegative3(value):
    """``value`` if it is a number or a list of 3, every value >= 0."""
    vec3_or_scalar(value)
    if np.any(np.asarray(value, dtype=float) < 0):
        raise ValueError(f"expected values >= 0, got {value}")
    return value


def positive_finite(value: float) -> float:
    """``value`` if it is a finite number > 0."""
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"expected a finite value > 0, got {value}")
    return value


def nonnegative_finite(value: float) -> float:
    """``value`` if it is a finite number >= 0."""
    if not math.isfinite(value) or value < 0:
        raise ValueError(f"expected a finite value >= 0, got {value}")
    return value


def _holds_bool(value) -> bool:
    if isinstance(value, bool):
        return True
    return isinstance(value, (list, tuple)) and any(_holds_bool(v) for v in value)


class Spec(BaseModel):
    """Base of every scenario table: frozen, unknown keys rejected, no number as a boolean."""

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    @model_validator(mode="before")
    @classmethod
    def _no_bool_numbers(cls, data):
        # pydantic's lax mode reads true as 1 and false as 0; a number given as a boolean is a
        # mistake, so only fields declared bool take one
        if isinstance(data, dict):
            for key, value in data.items():
                field = cls.model_fields.get(key) or next(
                    (f for f in cls.model_fields.values() if f.alias == key), None)
                if field is None or field.annotation is bool or not _holds_bool(value):
                    continue
                if isinstance(field.annotation, type) and issubclass(field.annotation, BaseModel):
                    continue
                what = "an integer" if field.annotation is int else "a number"
                raise ValueError(f"{key}: expected {what}, not a boolean, got "
                                 f"{json.dumps(value)}")
        return data
