"""How the platform is driven: a source of path coordinates (s, heading).

A drive gives, at any time, the path length s, the heading change since
t = 0, and their first two derivatives; :class:`~.platform.PlatformTrajectory`
turns that into world positions without side slip. After its last knot a
drive keeps speed and yaw rate constant. :class:`WheelDrive` is the paper's:
differential drive from right and left wheel speeds (Section 3).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

from ..errors import require_positive
from .formulas import wheel_path
from .wheel_speeds import WheelSpeedProfile

__all__ = ["Drive", "PathPoint", "WheelDrive"]

#: ``(s, heading change, speed, yaw_rate, acceleration, yaw_acceleration)``
#: [m, rad, m/s, rad/s, m/s^2, rad/s^2].
PathPoint = tuple[float, float, float, float, float, float]


class Drive(Protocol):
    """A source of path coordinates for the platform.

    A drive may also say how far apart the platform's position nodes lie
    (``node_spacing`` [s]; 0.02 s if it does not).
    """

    @property
    def knot_times(self) -> Sequence[float]:
        """Knot times [s]: smooth between them, constant speeds after the last."""
        ...

    def path(self, t: float) -> PathPoint:
        """Path coordinates and their derivatives at time t >= 0 [s]."""
        ...


class WheelDrive:
    """Differential drive: path coordinates from the wheel speeds (Eq. 7).

    ``speed = R_w (w_r + w_l) / 2`` and ``yaw_rate = R_w (w_r - w_l) / b``.

    Args:
        profile: Right and left wheel speeds in time.
        wheel_radius: R_w [m] (``robot.parameters.wheel_radius``).
        track: b, distance between the wheel centres [m].

    Raises:
        InvalidInputError: For a radius or track that is not finite and > 0.
    """

    def __init__(
        self, profile: WheelSpeedProfile, wheel_radius: float, track: float
    ) -> None:
        self.profile = profile
        self.wheel_radius = require_positive("wheel_radius", wheel_radius, "a length")
        self.track = require_positive("track", track, "a length")
        self.knot_times = profile.times
        self._half_radius = 0.5 * self.wheel_radius
        self._ratio = self.wheel_radius / self.track

    def path(self, t: float) -> PathPoint:
        """Path coordinates from the wheels' angles, speeds and accelerations."""
        return wheel_path(self.profile.evaluate(t), self._half_radius, self._ratio)
