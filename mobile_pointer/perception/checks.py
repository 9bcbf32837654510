"""The value checks of the camera's and the estimator's settings.

Each returns the value normalised (a float, a pair of ints) or raises
:class:`~mobile_pointer.errors.InvalidInputError` naming the setting, the
value and the valid range.
"""

from __future__ import annotations

import math
import operator
from typing import Any

import numpy as np

from ..errors import InvalidInputError

__all__ = ["fraction", "nonnegative", "pixel_pair", "positive", "rotation"]


def positive(name: str, value: Any, unit: str) -> float:
    """``value`` as a float, unless it is not finite and > 0.

    Args:
        name: The setting, for the message.
        value: Its value.
        unit: Its unit, for the message (``"Hz"``).

    Raises:
        InvalidInputError: Naming the setting and ``a finite number > 0 <unit>``.
    """
    valid = f"a finite number > 0 {unit}"
    number = _real(name, value, valid)
    if not (math.isfinite(number) and number > 0.0):
        raise InvalidInputError(name, value, valid)
    return number


def nonnegative(name: str, value: Any, unit: str, infinite: str = "") -> float:
    """``value`` as a float, unless it is not >= 0 (finite unless ``infinite``).

    Args:
        name: The setting, for the message.
        value: Its value.
        unit: Its unit, for the message.
        infinite: What ``inf`` means if it is allowed (empty: not allowed).

    Raises:
        InvalidInputError: Naming the setting and the valid range.
    """
    valid = f"a finite number >= 0 {unit}"
    if infinite:
        valid += f", or inf ({infinite})"
    number = _real(name, value, valid)
    if math.isnan(number) or number < 0.0 or (math.isinf(number) and not infinite):
        raise InvalidInputError(name, value, valid)
    return number


def fraction(name: str, value: Any) -> float:
    """``value`` as a float, unless it is outside [0, 1].

    Raises:
        InvalidInputError: Naming the setting and ``a probability in [0, 1]``.
    """
    valid = "a probability in [0, 1]"
    number = _real(name, value, valid)
    if not 0.0 <= number <= 1.0:
        raise InvalidInputError(name, value, valid)
    return number


def pixel_pair(name: str, value: Any) -> tuple[int, int]:
    """``value`` as ``(width, height)``, unless not two integers > 0 [px].

    Raises:
        InvalidInputError: Naming the setting and ``(width, height)``.
    """
    valid = "(width, height): two integers > 0 px"
    try:
        width, height = (operator.index(item) for item in value)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, valid) from None
    if isinstance(value, (str, bytes)) or any(isinstance(item, bool) for item in value):
        raise InvalidInputError(name, value, valid)
    if width <= 0 or height <= 0:
        raise InvalidInputError(name, value, valid)
    return int(width), int(height)


def _real(name: str, value: Any, valid: str) -> float:
    if isinstance(value, (bool, str, bytes)):
        raise InvalidInputError(name, value, valid)
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(name, value, valid) from None


def rotation(name: str, value: Any) -> tuple[float, ...]:
    """``value`` as 9 floats row by row, unless not a proper rotation.

    Raises:
        InvalidInputError: Naming the setting, unless orthonormal to 1e-9
            with determinant +1.
    """
    valid = "a rotation: 9 finite numbers, orthonormal with determinant +1"
    try:
        matrix = np.array(value, dtype=float).reshape(3, 3)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, valid) from None
    if not (
        np.all(np.isfinite(matrix))
        and np.allclose(matrix.T @ matrix, np.eye(3), rtol=0.0, atol=1e-9)
        and np.linalg.det(matrix) > 0.0
    ):
        raise InvalidInputError(name, value, valid)
    return tuple(float(item) for item in matrix.ravel())
