"""Pointing: where the arm must point, and how fast that changes (Eq. 6)."""

from .head_ik import HeadPointingIK
from .ik import (
    MIN_HORIZONTAL_DISTANCE,
    Pointing,
    PointingIK,
    PointingReference,
    wrap_angle,
)
from .line_of_sight import line_of_sight_error

__all__ = [
    "MIN_HORIZONTAL_DISTANCE",
    "HeadPointingIK",
    "Pointing",
    "PointingIK",
    "PointingReference",
    "line_of_sight_error",
    "wrap_angle",
]
