"""Platform reactions: what the wheels must do to keep the prescribed path.

The coupled model's other half. While the arm moves, the ground must push the
platform (through its wheels) with a force along the heading, a lateral force
(the non-holonomic constraint force: the wheels must not slide), and a yaw
torque. We take them from Pinocchio's RNEA on the full 5-DoF model: the
generalized forces of the x, y and heading joints are the world-frame force
and the yaw moment (about the vertical through the platform reference point)
that the massless carriages pass to the platform, i.e. the ground's action on
the whole robot.

Lagrange's equations written directly in path coordinates (s, heading), as
Eq. 13 suggests for every j, would miss terms here, because s is not a
coordinate (its variation does not commute with the heading's). With P the
robot's linear momentum and P_lat its component across the heading::

    traction = d/dt(P . e_heading) - yaw_rate * P_lat     (naive: no 2nd term)
    yaw      = d/dt(H_z)           + speed    * P_lat     (naive: no 2nd term)

where H_z is the angular momentum about the vertical through the reference
point. P_lat is zero for a lone platform but not with the arm swinging, so
Eq. 13 holds for the arm coordinates and fails for the platform coordinates
(``tests/test_reactions.py`` shows both). Wheel torques follow from the two
drive-wheel traction forces, neglecting wheel inertia (the URDF lumps the
wheels into the platform body).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .errors import InvalidInputError
from .path_state import validate_state
from .robot import Robot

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
    tau = pin.rnea(robot.model, robot.data, robot.pinocchio_configuration(q), v, a)
    c, s = math.cos(q[2]), math.sin(q[2])
    traction = tau[0] * c + tau[1] * s
    lateral = -tau[0] * s + tau[1] * c
    params = robot.parameters
    # Right wheel at -b/2, left at +b/2: F_r + F_l = traction,
    # (F_r - F_l) b / 2 = yaw torque.
    right = 0.5 * traction + tau[2] / params.track
    left = 0.5 * traction - tau[2] / params.track
    return PlatformReactions(
        traction_force=float(traction),
        lateral_force=float(lateral),
        yaw_torque=float(tau[2]),
        right_wheel_torque=float(right * params.wheel_radius),
        left_wheel_torque=float(left * params.wheel_radius),
        world_force=(float(tau[0]), float(tau[1])),
    )
