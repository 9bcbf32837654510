"""Pointing: where the arm must point, and how fast that changes (Eq. 6)."""

from .ik import MIN_HORIZONTAL_DISTANCE, PointingIK, PointingReference, wrap_angle

__all__ = ["MIN_HORIZONTAL_DISTANCE", "PointingIK", "PointingReference", "wrap_angle"]
