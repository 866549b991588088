"""Argument checks shared by the public API.

Every public function converts its inputs here, so that bad input raises a
``ValueError`` or ``TypeError`` naming the argument before it reaches the
compiled core.
"""

from __future__ import annotations

import numbers
from typing import Sequence

import numpy as np

from . import _core


def as_array(value, name: str, shape: Sequence[int | None]) -> np.ndarray:
    """Return ``value`` as a finite C-contiguous float64 array of ``shape``.

    ``None`` in ``shape`` accepts any length along that axis.
    """
    if np.iscomplexobj(value):
        raise TypeError(f"{name} must be real, got complex values")
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise TypeError(f"{name} must be an array of real numbers, got {type(value).__name__}") from error
    expected = "(" + ", ".join("k" if s is None else str(s) for s in shape) + ")"
    if array.ndim != len(shape) or any(s is not None and a != s for a, s in zip(array.shape, shape)):
        raise ValueError(f"{name} must have shape {expected}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return np.ascontiguousarray(array)


def as_positive_per_joint(value, name: str, n: int) -> np.ndarray:
    """``value`` (a number, or an array of ``n``) as ``n`` finite positive floats, one per joint."""
    array = as_array(np.broadcast_to(value, (n,)) if np.ndim(value) == 0 else value, name, (n,))
    if not np.all(array > 0.0):
        raise ValueError(f"{name} must be positive, got {array.tolist()}")
    return array


def as_int(value, name: str, minimum: int | None = None, maximum: int | None = None) -> int:
    """Return ``value`` as an int within [minimum, maximum]."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be at least {minimum}, got {value}")
    if maximum is not None and value > maximum:
        raise ValueError(f"{name} must be at most {maximum}, got {value}")
    return value


def as_bool(value, name: str) -> bool:
    """Return ``value`` as a bool; numbers are refused (a 1 is not a yes)."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be a bool, got {value!r}")
    return bool(value)


def as_positive(value, name: str, maximum: float | None = None) -> float:
    """Return ``value`` as a finite float > 0 (and <= ``maximum`` if given)."""
    number = as_real(value, name)
    if not number > 0.0:
        raise ValueError(f"{name} must be positive, got {number}")
    if maximum is not None and number > maximum:
        raise ValueError(f"{name} must be at most {maximum:g}, got {number:g}")
    return number


def as_real(value, name: str) -> float:
    """Return ``value`` as a finite float."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    number = float(value)
    if not np.isfinite(number):
        raise ValueError(f"{name} must be finite, got {number}")
    return number


def as_rank_tolerance(value) -> float:
    """``value`` as a rank tolerance, singular values below it times the largest counting as zero: a float in
    the core's one range for it, ``zpm._core.RANK_TOLERANCE_RANGE`` ([1e-16, 0.5])."""
    value = as_real(value, "rank_tolerance")
    low, high = _core.RANK_TOLERANCE_RANGE
    if not low <= value <= high:
        raise ValueError(f"rank_tolerance must be in [{low:g}, {high:g}], got {value:g}")
    return value
