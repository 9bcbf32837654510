"""Exceptions raised by mobile-pointer, and the one finite-and-positive check.

Every error a user can cause derives from :class:`MobilePointerError`; those
that come from a bad value also derive from :class:`ValueError` and carry the
offending name, its value (abbreviated when long) and the valid range.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = [
    "InvalidInputError",
    "MobilePointerError",
    "ModelAssumptionError",
    "NonholonomicConstraintError",
    "OutputFolderError",
    "PointingSingularityError",
    "RobotConfigError",
    "RobotDescriptionError",
    "ScenarioError",
    "ScenarioFileError",
    "SweepFileError",
    "UnstableLoopError",
    "abbreviate",
    "require_finite",
    "require_positive",
]

#: Longest value representation a message prints in full [characters].
MAX_VALUE_TEXT = 200


class MobilePointerError(Exception):
    """Base class of every error raised on purpose by this package."""


def abbreviate(value: Any, limit: int = MAX_VALUE_TEXT) -> str:
    """``repr(value)``, shortened to its first elements and its length if long.

    Args:
        value: Any value.
        limit: Longest text returned in full [characters].

    Returns:
        A representation of at most about ``limit`` characters.
    """
    try:
        text = repr(value)
    except (RecursionError, ValueError):  # deeply nested, or a huge integer
        text = f"<{type(value).__name__}>"
    if len(text) <= limit:
        return text
    if isinstance(value, (list, tuple)):
        head = []
        for item in value[:3]:
            head.append(abbreviate(item, limit // 4))
        return f"[{', '.join(head)}, ...] ({len(value)} elements)"
    if isinstance(value, dict):
        return f"{{...}} ({len(value)} keys)"
    return f"{text[: limit - 20]}... ({len(text)} characters)"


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
        message = f"{name} = {abbreviate(value)} is invalid; expected {valid}"
        if detail:
            message += f" ({detail})"
        super().__init__(message)


class ScenarioError(InvalidInputError):
    """A scenario holds an unknown key, a wrong type or a bad value."""


class ScenarioFileError(ScenarioError):
    """The scenario file itself cannot be used (missing, not TOML, too big).

    The command line reports it under the option that named the file.
    """


class RobotConfigError(InvalidInputError):
    """A robot config file holds an unknown key or a bad value (named)."""


class SweepFileError(ScenarioError):
    """A sweep file holds an unknown key or a bad value (the key is named)."""


class UnstableLoopError(ScenarioError):
    """The controller's rate and latency make the closed loop unstable."""


class OutputFolderError(InvalidInputError):
    """The output folder cannot receive the results.

    The command line reports it under the option that named the folder.
    """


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


def require_finite(name: str, value: Any) -> float:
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
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(name, value, "a finite real number") from None
    if not math.isfinite(number):
        raise InvalidInputError(name, value, "a finite real number")
    return number


def require_positive(name: str, value: Any, what: str = "a number") -> float:
    """Return ``value`` as a float, or raise unless it is finite and > 0.

    Args:
        name: Name reported in the error message.
        value: Scalar to check.
        what: What the value is, for the message (``"a length"``).

    Returns:
        The value converted to ``float``.

    Raises:
        InvalidInputError: If the value is not a finite number > 0.
    """
    number = require_finite(name, value)
    if not number > 0.0:
        raise InvalidInputError(name, value, f"{what} > 0")
    return number
