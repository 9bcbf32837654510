"""What a camera hands on: a detection in the image, then in the world."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["Detection", "WorldDetection"]


class Detection(NamedTuple):
    """The target seen in one frame.

    Attributes:
        u: Its column [px] (noisy).
        v: Its row [px] (noisy).
        depth: Its depth along the optical axis [m] (noisy); nan if the
            camera is bearing-only.
        covariance: In the camera frame, shape (3, 3): that of the
            back-projected point [m²] (first order in the noise, at the
            measured u, v, depth); bearing-only, that of the point on the
            ray at unit range (rank 2, perpendicular to the ray) [rad²].
    """

    u: float
    v: float
    depth: float
    covariance: np.ndarray


class WorldDetection(NamedTuple):
    """A detection taken into the world through a camera pose.

    Attributes:
        point: The target [m], shape (3,); bearing-only, the point on the
            ray at unit range.
        covariance: Its covariance in the world, shape (3, 3) [m², or rad²
            bearing-only].
        origin: The camera's centre [m], shape (3,).
        bearing_only: Whether the detection has no depth.
    """

    point: np.ndarray
    covariance: np.ndarray
    origin: np.ndarray
    bearing_only: bool
