"""The line-of-sight error: how far the pointing axis misses the target.

The joint errors measure the arm against its reference, and the reference
is clamped to the joint limits when the target is out of reach; this angle
measures the arm against the target itself, whatever the reference.
"""

from __future__ import annotations

import numpy as np

from ..robot import Robot

__all__ = ["line_of_sight_error"]


def line_of_sight_error(
    robot: Robot, configurations: np.ndarray, targets_in_world: np.ndarray
) -> np.ndarray:
    """Angle between the pointing axis and the line from its frame to the target.

    Args:
        robot: The robot (its pointing frame and axis).
        configurations: ``(x, y, heading, pan, tilt)`` per row, shape (n, 5).
        targets_in_world: The target per row [m], shape (n, 3).

    Returns:
        The angles [rad] in [0, pi], shape (n,); computed as
        ``atan2(|a x d|, a . d)``, exact for small angles too.
    """
    rays = robot.pointing_rays(configurations)
    to_target = np.asarray(targets_in_world, dtype=float) - rays.origin
    across = np.linalg.norm(np.cross(rays.axis, to_target), axis=1)
    along = np.einsum("ij,ij->i", rays.axis, to_target)
    return np.arctan2(across, along)
