"""What a platform path demands of the robot's wheels, against its limits.

For a differential drive each wheel turns at ``(v -+ omega b / 2) / R_w``
(right: +), so the path's speed v, yaw rate omega and their derivatives give
the wheel speeds and accelerations; the lateral acceleration is ``v omega``
(the side grip the wheels must hold).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..motion import PlatformTrajectory

__all__ = ["platform_demands"]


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
    half = 0.5 * track
    peaks = dict.fromkeys(
        (
            "speed",
            "acceleration",
            "lateral_acceleration",
            "yaw_rate",
            "yaw_acceleration",
            "wheel_speed",
            "wheel_acceleration",
        ),
        0.0,
    )
    for t in times:
        p = platform.state(float(t))
        values = {
            "speed": p.speed,
            "acceleration": p.acceleration,
            "lateral_acceleration": p.speed * p.yaw_rate,
            "yaw_rate": p.yaw_rate,
            "yaw_acceleration": p.yaw_acceleration,
            "wheel_speed": max(
                abs(p.speed + half * p.yaw_rate), abs(p.speed - half * p.yaw_rate)
            )
            / wheel_radius,
            "wheel_acceleration": max(
                abs(p.acceleration + half * p.yaw_acceleration),
                abs(p.acceleration - half * p.yaw_acceleration),
            )
            / wheel_radius,
        }
        for key, value in values.items():
            peaks[key] = max(peaks[key], abs(float(value)))
    return {
        **{f"peak_{key}": value for key, value in peaks.items()},
        "wheel_speed_limit": wheel_speed_limit,
        "over_wheel_speed_limit": (
            None
            if wheel_speed_limit is None
            else peaks["wheel_speed"] > wheel_speed_limit
        ),
    }
