"""What a platform path demands of the robot's wheels, against its limits.

For a differential drive each wheel turns at ``(v -+ omega b / 2) / R_w``
(right: +), so the path's speed v, yaw rate omega and their derivatives give
the wheel speeds and accelerations; the lateral acceleration is ``v omega``
(the side grip the wheels must hold).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..motion import PlatformTrajectory

__all__ = ["peak_demands", "platform_demands"]


def platform_demands(
    platform: PlatformTrajectory,
    times: Sequence[float],
    wheel_radius: float,
    track: float,
    wheel_speed_limit: float | None = None,
) -> dict[str, Any]:
    """Peaks of the platform's motion and of its wheels over the run.

    Args:
        platform: The prescribed motion.
        times: Sample times [s].
        wheel_radius: R_w [m].
        track: b [m].
        wheel_speed_limit: The wheel joints' URDF velocity limit [rad/s], if
            the robot has wheel joints.

    Returns:
        Peak |speed| [m/s], |acceleration| [m/s^2], |lateral acceleration|
        [m/s^2], |yaw rate| [rad/s], |yaw acceleration| [rad/s^2], |wheel
        speed| [rad/s], |wheel acceleration| [rad/s^2], the limit and whether
        the wheels exceed it.
    """
    states = [platform.state(float(t)) for t in times]
    return peak_demands(
        np.array([p.speed for p in states]),
        np.array([p.yaw_rate for p in states]),
        np.array([p.acceleration for p in states]),
        np.array([p.yaw_acceleration for p in states]),
        wheel_radius,
        track,
        wheel_speed_limit,
    )


def peak_demands(
    speed: np.ndarray,
    yaw_rate: np.ndarray,
    acceleration: np.ndarray,
    yaw_acceleration: np.ndarray,
    wheel_radius: float,
    track: float,
    wheel_speed_limit: float | None = None,
) -> dict[str, Any]:
    """:func:`platform_demands` from the sampled motion (arrays, SI units).

    Args:
        speed: Speed along the heading at each sample [m/s].
        yaw_rate: Yaw rate [rad/s].
        acceleration: Acceleration along the path [m/s^2].
        yaw_acceleration: Yaw acceleration [rad/s^2].
        wheel_radius: R_w [m].
        track: b [m].
        wheel_speed_limit: The wheels' URDF velocity limit [rad/s], or None.
    """
    half = 0.5 * track
    values = {
        "speed": speed,
        "acceleration": acceleration,
        "lateral_acceleration": speed * yaw_rate,
        "yaw_rate": yaw_rate,
        "yaw_acceleration": yaw_acceleration,
        "wheel_speed": np.maximum(
            np.abs(speed + half * yaw_rate), np.abs(speed - half * yaw_rate)
        )
        / wheel_radius,
        "wheel_acceleration": np.maximum(
            np.abs(acceleration + half * yaw_acceleration),
            np.abs(acceleration - half * yaw_acceleration),
        )
        / wheel_radius,
    }
    peaks = {key: float(np.max(np.abs(v), initial=0.0)) for key, v in values.items()}
    return {
        **{f"peak_{key}": value for key, value in peaks.items()},
        "wheel_speed_limit": wheel_speed_limit,
        "over_wheel_speed_limit": (
            None
            if wheel_speed_limit is None
            else peaks["wheel_speed"] > wheel_speed_limit
        ),
    }
