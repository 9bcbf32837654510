"""Exceptions raised by mobile-pointer.

Every error a user can cause derives from :class:`MobilePointerError`; those
that come from a bad value also derive from :class:`ValueError` and carry the
offending name, its value and the valid range, so that a message (and the
command line's exit code 2) can say exactly what to fix.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = [
    "InvalidInputError",
    "MobilePointerError",
    "ModelAssumptionError",
    "NonholonomicConstraintError",
    "PointingSingularityError",
    "RobotDescriptionError",
    "ScenarioError",
    "require_finite",
]


class MobilePointerError(Exception):
    """Base class of every error raised on purpose by this package."""


class InvalidInputError(MobilePointerError, ValueError):
    """A value is outside the range the computation accepts.

    Attributes:
        name: Name of the offending input (argument, field or scenario key).
        value: The value that was given.
        valid: Human-readable description of the accepted values.
        detail: What was found, if it helps (may be empty).
    """

    def __init__(self, name: str, value: Any, valid: str, detail: str = "") -> None:
        self.name = name
        self.value = value
        self.valid = valid
        self.detail = detail
        message = f"{name} = {value!r} is invalid; expected {valid}"
        if detail:
            message += f" ({detail})"
        super().__init__(message)


class ScenarioError(InvalidInputError):
    """A scenario file holds an unknown key, a wrong type or a bad value."""


class PointingSingularityError(InvalidInputError):
    """The target is at the pivot or on the pan axis: pan is undefined."""


class NonholonomicConstraintError(InvalidInputError):
    """A platform state breaks the no-lateral-slip constraint.

    The hand-derived model of Eqs. 14-17 is written in path coordinates
    (s, heading), which hold only for a platform that never slides sideways.
    """


class RobotDescriptionError(MobilePointerError):
    """The URDF is missing or does not describe the expected robot.

    Attributes:
        element: The URDF element (file, link or joint name) at fault.
    """

    def __init__(self, element: str, message: str) -> None:
        self.element = element
        super().__init__(f"{element}: {message}")


class ModelAssumptionError(RobotDescriptionError):
    """The URDF is valid but breaks an assumption of the hand-derived model."""


def require_finite(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise if it is NaN or infinite.

    Args:
        name: Name reported in the error message.
        value: Scalar to check.

    Returns:
        The value converted to ``float``.

    Raises:
        InvalidInputError: If the value is not a finite real number.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(name, value, "a finite real number") from None
    if not math.isfinite(number):
        raise InvalidInputError(name, value, "a finite real number")
    return number
