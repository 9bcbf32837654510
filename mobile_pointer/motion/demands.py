"""What a platform path demands of the robot's wheels, against its limits.

For a differential drive each wheel turns at ``(v -+ omega b / 2) / R_w``
(right: +), so the path's speed v, yaw rate omega and their derivatives give
the wheel speeds and accelerations; the lateral acceleration is ``v omega``
(the side grip the wheels must hold).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["PlatformDemands", "peak_demands"]


@dataclass(frozen=True)
class PlatformDemands:
    """Peaks of the platform's motion and of its wheels over a run.

    Attributes:
        peak_speed: Largest |speed| [m/s].
        peak_acceleration: Largest |acceleration| along the path [m/s^2].
        peak_lateral_acceleration: Largest |speed yaw_rate| [m/s^2].
        peak_yaw_rate: Largest |yaw rate| [rad/s].
        peak_yaw_acceleration: Largest |yaw acceleration| [rad/s^2].
        peak_wheel_speed: Largest |wheel speed| [rad/s].
        peak_wheel_acceleration: Largest |wheel acceleration| [rad/s^2].
        wheel_speed_limit: The wheel joints' URDF velocity limit [rad/s], or
            None (no wheel joints).
        over_wheel_speed_limit: Whether the wheels exceed it (None: no limit).
    """

    peak_speed: float
    peak_acceleration: float
    peak_lateral_acceleration: float
    peak_yaw_rate: float
    peak_yaw_acceleration: float
    peak_wheel_speed: float
    peak_wheel_acceleration: float
    wheel_speed_limit: float | None
    over_wheel_speed_limit: bool | None

    def to_json(self) -> dict[str, Any]:
        """The fields as a JSON-ready mapping (``summary.json``'s ``platform``)."""
        return dataclasses.asdict(self)


def peak_demands(
    speed: np.ndarray,
    yaw_rate: np.ndarray,
    acceleration: np.ndarray,
    yaw_acceleration: np.ndarray,
    wheel_radius: float,
    track: float,
    wheel_speed_limit: float | None = None,
) -> PlatformDemands:
    """The peaks of a sampled platform motion (arrays, SI units).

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
    wheel_speed = (
        np.maximum(np.abs(speed + half * yaw_rate), np.abs(speed - half * yaw_rate))
        / wheel_radius
    )
    wheel_acceleration = (
        np.maximum(
            np.abs(acceleration + half * yaw_acceleration),
            np.abs(acceleration - half * yaw_acceleration),
        )
        / wheel_radius
    )

    def peak(values: np.ndarray) -> float:
        return float(np.max(np.abs(values), initial=0.0))

    peak_wheel_speed = peak(wheel_speed)
    return PlatformDemands(
        peak_speed=peak(speed),
        peak_acceleration=peak(acceleration),
        peak_lateral_acceleration=peak(speed * yaw_rate),
        peak_yaw_rate=peak(yaw_rate),
        peak_yaw_acceleration=peak(yaw_acceleration),
        peak_wheel_speed=peak_wheel_speed,
        peak_wheel_acceleration=peak(wheel_acceleration),
        wheel_speed_limit=wheel_speed_limit,
        over_wheel_speed_limit=(
            None if wheel_speed_limit is None else peak_wheel_speed > wheel_speed_limit
        ),
    )
