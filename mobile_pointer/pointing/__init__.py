"""Pointing: where the arm must point, and how fast that changes (Eq. 6).

From a level base moving in the plane (:class:`PointingIK`,
:class:`HeadPointingIK`) or one that also rolls, pitches and heaves
(:class:`SpatialPointingIK`).
"""

from .head_ik import HeadPointingIK
from .ik import (
    MIN_HORIZONTAL_DISTANCE,
    Pointing,
    PointingIK,
    PointingReference,
    wrap_angle,
)
from .line_of_sight import line_of_sight_error
from .spatial import SpatialPointing, SpatialPointingIK, target_in_base

__all__ = [
    "MIN_HORIZONTAL_DISTANCE",
    "HeadPointingIK",
    "Pointing",
    "PointingIK",
    "PointingReference",
    "SpatialPointing",
    "SpatialPointingIK",
    "line_of_sight_error",
    "target_in_base",
    "wrap_angle",
]
