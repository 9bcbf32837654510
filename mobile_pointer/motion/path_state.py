"""Robot states: shapes, finiteness, and path coordinates (Eq. 7).

A world-frame state is ``q = (x, y, heading, pan, tilt)``, its derivative
``v`` and the platform acceleration ``(d2x/dt2, d2y/dt2, heading_acc)``. In
path coordinates the platform moves along its heading only (speed ds/dt),
with the centripetal lateral acceleration ``speed * yaw_rate``; states that
break this (side slip) are refused where path coordinates are needed.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..errors import InvalidInputError, NonholonomicConstraintError
from .formulas import motion_in_world

__all__ = [
    "NONHOLONOMIC_TOLERANCE",
    "PathState",
    "path_state_from_world",
    "validate_state",
    "world_state_from_path",
]

#: Relative tolerance on the no-side-slip constraint (lateral velocity and
#: lateral acceleration), scaled by 1 + the magnitudes involved.
NONHOLONOMIC_TOLERANCE = 1e-9


class PathState(NamedTuple):
    """Robot state in path coordinates (Eq. 7), platform motion included.

    Attributes:
        heading: theta_1 [rad].
        pan: theta_2 [rad].
        tilt: theta_3 [rad].
        speed: ds/dt [m/s].
        yaw_rate: d(theta_1)/dt [rad/s].
        pan_rate: d(theta_2)/dt [rad/s].
        tilt_rate: d(theta_3)/dt [rad/s].
        acceleration: d^2 s/dt^2 [m/s^2].
        yaw_acceleration: d^2(theta_1)/dt^2 [rad/s^2].
    """

    heading: float
    pan: float
    tilt: float
    speed: float
    yaw_rate: float
    pan_rate: float
    tilt_rate: float
    acceleration: float
    yaw_acceleration: float


def validate_state(
    q: np.ndarray, v: np.ndarray, platform_acceleration: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Check shapes and finiteness of a robot state.

    Args:
        q: ``(x, y, heading, pan, tilt)`` [m, m, rad, rad, rad].
        v: Its time derivative, shape (5,).
        platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)`` in the world.

    Returns:
        The three inputs as float arrays.

    Raises:
        InvalidInputError: Naming the first input of wrong shape or with a
            non-finite entry.
    """
    arrays = []
    for name, value, size in (
        ("q", q, 5),
        ("v", v, 5),
        ("platform_acceleration", platform_acceleration, 3),
    ):
        array = np.asarray(value, dtype=float)
        if array.shape != (size,):
            raise InvalidInputError(
                name, value, f"an array of shape ({size},)", f"{array.shape=}"
            )
        if not np.all(np.isfinite(array)):
            raise InvalidInputError(name, value, "finite entries")
        arrays.append(array)
    return arrays[0], arrays[1], arrays[2]


def path_state_from_world(
    q: np.ndarray, v: np.ndarray, platform_acceleration: np.ndarray
) -> PathState:
    """Convert a world-frame state to path coordinates (s, heading).

    Args:
        q: ``(x, y, heading, pan, tilt)``.
        v: Its time derivative.
        platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)``.

    Returns:
        The state in path coordinates.

    Raises:
        NonholonomicConstraintError: If the platform moves sideways, or its
            lateral acceleration is not the centripetal ``speed * yaw_rate``.
    """
    heading = q[2]
    c, s = math.cos(heading), math.sin(heading)
    vx, vy, yaw_rate = v[0], v[1], v[2]
    ax, ay = platform_acceleration[0], platform_acceleration[1]
    speed = vx * c + vy * s
    lateral_speed = -vx * s + vy * c
    if abs(lateral_speed) > NONHOLONOMIC_TOLERANCE * (1.0 + abs(speed)):
        raise NonholonomicConstraintError(
            "v[0:2]",
            (float(vx), float(vy)),
            f"a velocity along the heading {heading:.6g} rad (no side slip)",
            f"lateral speed {lateral_speed:.3g} m/s",
        )
    lateral_acc = -ax * s + ay * c
    centripetal = speed * yaw_rate
    if abs(lateral_acc - centripetal) > NONHOLONOMIC_TOLERANCE * (
        1.0 + abs(centripetal) + abs(ax) + abs(ay)
    ):
        raise NonholonomicConstraintError(
            "platform_acceleration[0:2]",
            (float(ax), float(ay)),
            f"a lateral acceleration = speed * yaw_rate = {centripetal:.6g} m/s^2",
            f"lateral acceleration {lateral_acc:.6g} m/s^2",
        )
    return PathState(
        float(heading),
        float(q[3]),
        float(q[4]),
        float(speed),
        float(yaw_rate),
        float(v[3]),
        float(v[4]),
        float(ax * c + ay * s),
        float(platform_acceleration[2]),
    )


def world_state_from_path(
    state: PathState, x: float = 0.0, y: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Inverse of :func:`path_state_from_world`, for a platform at (x, y).

    Args:
        state: Robot state in path coordinates.
        x: World x of the platform reference point [m].
        y: World y of the platform reference point [m].

    Returns:
        ``(q, v, platform_acceleration)`` in the world frame.
    """
    vx, vy, ax, ay = motion_in_world(
        state.heading, state.speed, state.yaw_rate, state.acceleration
    )
    q = np.array([x, y, state.heading, state.pan, state.tilt])
    v = np.array([vx, vy, state.yaw_rate, state.pan_rate, state.tilt_rate])
    return q, v, np.array([ax, ay, state.yaw_acceleration])
