"""Pointing: where the arm must point, and how fast that changes (Eq. 6)."""

from .head_ik import HeadPointingIK
from .ik import (
    MIN_HORIZONTAL_DISTANCE,
    Pointing,
    PointingIK,
    PointingReference,
    wrap_angle,
)

__all__ = [
    "MIN_HORIZONTAL_DISTANCE",
    "HeadPointingIK",
    "Pointing",
    "PointingIK",
    "PointingReference",
    "wrap_angle",
]
