"""The base's full spatial motion at one instant: pose, twist and its rate.

The planar route gives x, y and the heading; a base attitude (roll, pitch,
heave: ``motion.attitude``) rides on it. Everything above the motion layer
that needs the base in 3-D (the arm's dynamics with the base's motion
imposed, pointing from a rolling deck) takes this one value, so the layers
agree on frames and units. Conventions (Z-Y-X angles, which point the base
rotates about, what heave is measured from): ``docs/motion.md``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["BaseMotion"]


class BaseMotion(NamedTuple):
    """Pose of the base frame in the world, and its first two derivatives.

    The base frame's origin is the platform's reference point (the wheel-axle
    midpoint, on the ground when the base is level); its x axis is forward,
    z up. All vectors are in the world frame.

    Attributes:
        time: t [s].
        rotation: ``R``, world-from-base rotation matrix, shape (3, 3).
        position: The base origin in the world [m], shape (3,).
        velocity: d(position)/dt [m/s], shape (3,).
        angular_velocity: omega with ``dR/dt = [omega]x R`` [rad/s], shape (3,).
        acceleration: d^2(position)/dt^2 [m/s^2], shape (3,).
        angular_acceleration: d(omega)/dt [rad/s^2], shape (3,).
    """

    time: float
    rotation: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    acceleration: np.ndarray
    angular_acceleration: np.ndarray
