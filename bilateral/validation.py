"""Checks run once, at the boundary (public constructors, scenario loading, the CLI).

Each function converts its input to float64 and raises an error from :mod:`bilateral.errors`
whose one-line message names the argument, the value and what was expected.
"""

from __future__ import annotations

import numpy as np

from .errors import ParameterError, ParameterTypeError


def _short(value) -> str:
    try:
        text = np.array2string(np.asarray(value), precision=6, separator=", ") if not isinstance(
            value, str
        ) else repr(value)
    except ValueError:  # rows of unequal length: no array to print
        text = repr(value)
    text = " ".join(text.split())
    return text if len(text) <= 80 else text[:77] + "..."


def as_array(name: str, value, shape: tuple[int, ...]) -> np.ndarray:
    """``value`` as a finite float64 array of exactly ``shape``."""
    if isinstance(value, (str, bytes, dict)):
        raise ParameterTypeError(f"{name}: expected numbers of shape {shape}, got {_short(value)}")
    try:
        # a numeric array holds no None and no text: only other values are scanned
        if not (isinstance(value, np.ndarray) and value.dtype.kind in "biuf") and any(
                v is None or isinstance(v, (str, bytes))
                for v in np.asarray(value, dtype=object).ravel()):
            raise TypeError
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterTypeError(
            f"{name}: expected numbers of shape {shape}, got {_short(value)}"
        ) from None
    if arr.shape != shape:
        raise ParameterError(f"{name}: expected shape {shape}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name}: expected finite values, got {_short(arr)}")
    return arr


def as_positive(name: str, value, shape: tuple[int, ...] = ()) -> np.ndarray | float:
    """``value`` as a finite array (or float, for ``shape=()``) with every entry > 0."""
    arr = as_array(name, value, shape)
    if np.any(arr <= 0):
        raise ParameterError(f"{name}: expected values > 0, got {_short(arr)}")
    return float(arr) if shape == () else arr


def as_matrix3(name: str, value, *, spd: bool = False, symmetric: bool = False) -> np.ndarray:
    """A 3x3 matrix from a scalar (times identity), a diagonal of 3, or a full 3x3.

    With ``spd=True`` the matrix must be symmetric positive definite; with ``symmetric=True``
    symmetric only.
    """
    arr = np.asarray(value, dtype=object)
    if arr.ndim == 0:
        mat = as_array(name, value, ()) * np.eye(3)
    elif arr.ndim == 1:
        mat = np.diag(as_array(name, value, (3,)))
    else:
        mat = as_array(name, value, (3, 3))
    if spd or symmetric:
        # np.allclose(mat, mat.T, rtol, atol), written out (finite entries: checked above)
        atol = 1e-12 * max(1.0, np.abs(mat).max())
        if not (np.abs(mat - mat.T) <= atol + 1e-12 * np.abs(mat.T)).all():
            raise ParameterError(f"{name}: expected a symmetric matrix, got {_short(mat)}")
        mat = 0.5 * (mat + mat.T)
    if spd:
        eig = np.linalg.eigvalsh(mat)
        if eig.min() <= 0:
            raise ParameterError(
                f"{name}: expected a positive definite matrix, got smallest eigenvalue "
                f"{eig.min():.6g}"
            )
    return mat


def as_count(name: str, value, minimum: int = 1) -> int:
    """``value`` as an ``int >= minimum`` (bools and non-integral numbers are rejected)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer, float, np.floating)):
        raise ParameterTypeError(f"{name}: expected an integer >= {minimum}, got {_short(value)}")
    if not np.isfinite(value) or int(value) != value or value < minimum:
        raise ParameterError(f"{name}: expected an integer >= {minimum}, got {_short(value)}")
    return int(value)


def as_choice(name: str, value, choices: tuple[str, ...]) -> str:
    """``value`` if it is one of ``choices``."""
    if not isinstance(value, str):
        raise ParameterTypeError(f"{name}: expected one of {', '.join(choices)}; got "
                                 f"{_short(value)}")
    if value not in choices:
        raise ParameterError(f"{name}: expected one of {', '.join(choices)}; got {_short(value)}")
    return value
