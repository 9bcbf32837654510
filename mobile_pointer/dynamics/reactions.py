"""Platform reactions: what the wheels must do to keep the prescribed path.

The ground's action on the robot is the generalized force of the x, y and
heading joints in Pinocchio's RNEA on the full model: traction, the lateral
(non-holonomic constraint) force and the yaw moment, then the two wheel
torques (wheel inertia neglected). Why Lagrange's equations in (s, heading)
miss terms here: ``docs/derivations.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import InvalidInputError
from ..motion import validate_state
from ..robot import Robot

__all__ = ["PlatformReactions", "platform_reactions"]


@dataclass(frozen=True)
class PlatformReactions:
    """Ground reactions on the robot, in the platform's frame.

    Attributes:
        traction_force: Total force along the heading, both wheels [N].
        lateral_force: Sideways force, to the platform's left [N]: the
            non-holonomic constraint force.
        yaw_torque: Moment about the vertical through the reference point,
            counter-clockwise [N m].
        right_wheel_torque: Drive torque of the right wheel [N m].
        left_wheel_torque: Drive torque of the left wheel [N m].
        world_force: The same force in world axes ``(F_x, F_y)`` [N].
    """

    traction_force: float
    lateral_force: float
    yaw_torque: float
    right_wheel_torque: float
    left_wheel_torque: float
    world_force: tuple[float, float]


def platform_reactions(
    robot: Robot,
    q: np.ndarray,
    v: np.ndarray,
    platform_acceleration: np.ndarray,
    arm_acceleration: np.ndarray,
) -> PlatformReactions:
    """Forces and torques the wheels must provide (RNEA, full model).

    Args:
        robot: The robot.
        q: ``(x, y, heading, pan, tilt)``.
        v: Its time derivative.
        platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)``.
        arm_acceleration: ``(pan_acc, tilt_acc)`` [rad/s^2].

    Returns:
        The reactions.

    Raises:
        InvalidInputError: For a wrong shape or a non-finite entry.
    """
    q, v, platform_acceleration = validate_state(q, v, platform_acceleration)
    arm_acceleration = np.asarray(arm_acceleration, dtype=float)
    if arm_acceleration.shape != (2,) or not np.all(np.isfinite(arm_acceleration)):
        raise InvalidInputError(
            "arm_acceleration", arm_acceleration, "2 finite numbers (pan_acc, tilt_acc)"
        )
    a = np.concatenate([platform_acceleration, arm_acceleration])
    tau = pin.rnea(robot.model, robot.data, robot.to_pinocchio(q), v, a)
    c, s = math.cos(q[2]), math.sin(q[2])
    traction = tau[0] * c + tau[1] * s
    lateral = -tau[0] * s + tau[1] * c
    # Right wheel at -b/2, left at +b/2: F_r + F_l = traction,
    # (F_r - F_l) b / 2 = yaw torque.
    right = 0.5 * traction + tau[2] / robot.track
    left = 0.5 * traction - tau[2] / robot.track
    return PlatformReactions(
        traction_force=float(traction),
        lateral_force=float(lateral),
        yaw_torque=float(tau[2]),
        right_wheel_torque=float(right * robot.wheel_radius),
        left_wheel_torque=float(left * robot.wheel_radius),
        world_force=(float(tau[0]), float(tau[1])),
    )
