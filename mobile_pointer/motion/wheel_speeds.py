"""Wheel-speed profiles: how someone else drives the platform.

Right and left wheel angular speeds are given at knots and blended between
knots by the quintic smoothstep S(u) = 6u^5 - 15u^4 + 10u^3, whose first and
second derivatives vanish at both ends: speeds are C^2, so the platform's
positions are C^3 and its accelerations exist everywhere. After the last
knot the speeds stay constant. Wheel angles, speeds and accelerations are
exact polynomials (S integrates to u^6 - 3u^5 + 5u^4/2).
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from typing import NamedTuple

from ..errors import InvalidInputError, require_finite
from .formulas import constant_rates, wheel_segment

__all__ = ["MAX_TIME", "WheelSpeedProfile", "WheelState", "default_wheel_speed_profile"]

#: Latest knot and longest run [s]: the platform path is tabulated up to it.
MAX_TIME = 3600.0


class WheelState(NamedTuple):
    """Both wheels at one instant.

    Attributes:
        right_angle: Angle turned by the right wheel since t = 0 [rad].
        left_angle: Same, left wheel [rad].
        right_speed: Right-wheel angular speed [rad/s].
        left_speed: Left-wheel angular speed [rad/s].
        right_acceleration: Right-wheel angular acceleration [rad/s^2].
        left_acceleration: Left-wheel angular acceleration [rad/s^2].
    """

    right_angle: float
    left_angle: float
    right_speed: float
    left_speed: float
    right_acceleration: float
    left_acceleration: float


_make_wheels = WheelState._make  # the hot path's constructor


class WheelSpeedProfile:
    """Right/left wheel angular speeds, smoothly blended between knots.

    Args:
        times: Knot times [s], strictly increasing from 0, at most
            ``MAX_TIME``.
        right: Right-wheel angular speed at each knot [rad/s].
        left: Left-wheel angular speed at each knot [rad/s].

    Raises:
        InvalidInputError: Naming the first bad value (``knot_times``,
            ``right_wheel_speeds`` or ``left_wheel_speeds``).
    """

    #: The rule the knot times follow (for messages).
    TIMES_RULE = (
        f"at least 1 knot time in s, strictly increasing from 0 to at most "
        f"{MAX_TIME:g}, as many as each wheel-speed list"
    )

    def __init__(
        self, times: Sequence[float], right: Sequence[float], left: Sequence[float]
    ) -> None:
        if len(times) < 1:
            raise InvalidInputError("knot_times", list(times), self.TIMES_RULE)
        for name, speeds in (
            ("right_wheel_speeds", right),
            ("left_wheel_speeds", left),
        ):
            if len(speeds) != len(times):
                raise InvalidInputError(
                    name,
                    list(speeds),
                    f"{len(times)} speeds in rad/s, one per entry of knot_times",
                )
        self.times = [
            require_finite(f"knot_times[{i}]", t) for i, t in enumerate(times)
        ]
        self.right = [
            require_finite(f"right_wheel_speeds[{i}]", w) for i, w in enumerate(right)
        ]
        self.left = [
            require_finite(f"left_wheel_speeds[{i}]", w) for i, w in enumerate(left)
        ]
        if self.times[0] != 0.0:
            raise InvalidInputError("knot_times[0]", self.times[0], self.TIMES_RULE)
        for i in range(1, len(self.times)):
            if not self.times[i - 1] < self.times[i] <= MAX_TIME:
                raise InvalidInputError(
                    f"knot_times[{i}]",
                    self.times[i],
                    self.TIMES_RULE,
                    f"knot_times[{i - 1}] = {self.times[i - 1]:g}",
                )
        # Angle turned by each wheel up to each knot [rad] (mean speed times
        # duration: the smoothstep averages to 1/2 over a segment).
        self._angle_at_knot = [(0.0, 0.0)]
        for i in range(1, len(self.times)):
            dt = self.times[i] - self.times[i - 1]
            r0, l0 = self._angle_at_knot[-1]
            self._angle_at_knot.append(
                (
                    r0 + 0.5 * dt * (self.right[i - 1] + self.right[i]),
                    l0 + 0.5 * dt * (self.left[i - 1] + self.left[i]),
                )
            )

    @property
    def knot_angles(self) -> list[tuple[float, float]]:
        """``(right, left)`` wheel angle at each knot [rad] (zero at t = 0)."""
        return list(self._angle_at_knot)

    def evaluate(self, t: float) -> WheelState:
        """Wheel angles, speeds and accelerations at time t.

        Args:
            t: Time [s], t >= 0 (not checked: the platform's callers do).

        Returns:
            The wheels' state; angles are zero at t = 0.
        """
        i = bisect.bisect_right(self.times, t) - 1
        if i >= len(self.times) - 1:  # after the last knot: constant speeds
            r0, l0 = self._angle_at_knot[-1]
            wr, wl = self.right[-1], self.left[-1]
            return _make_wheels(constant_rates(r0, l0, wr, wl, t - self.times[-1]))
        return _make_wheels(
            wheel_segment(
                t,
                self.times[i],
                self.times[i + 1],
                self._angle_at_knot[i],
                (self.right[i], self.left[i]),
                (self.right[i + 1], self.left[i + 1]),
            )
        )


def default_wheel_speed_profile() -> WheelSpeedProfile:
    """The default platform path (stands in for the paper's Fig. 4).

    Starts at rest, accelerates straight ahead to 1 m/s (10 rad/s wheels),
    turns left, then right, and drives on straight. The values are wheel
    speeds [rad/s]; with R_w = 0.1 m and b = 0.3 m the turns have a 1 m
    radius at 1 m/s. Its peak accelerations are printed by
    ``examples/kinematics_demo.py`` and listed in the README.
    """
    return WheelSpeedProfile(
        times=[0.0, 2.0, 3.0, 4.0, 5.5, 6.5, 8.0, 9.0],
        right=[0.0, 10.0, 10.0, 11.5, 11.5, 8.5, 8.5, 10.0],
        left=[0.0, 10.0, 10.0, 8.5, 8.5, 11.5, 11.5, 10.0],
    )
