"""Pointing inverse kinematics: desired pan and tilt (Eq. 6, corrected).

With the pivot at ``p = (x, y, h)`` and ``d = target - p``:
``pan_des = wrap(atan2(d_y, d_x) - heading)``, ``tilt_des = atan2(d_z,
hypot(d_x, d_y))``; rates and accelerations in closed form from the
platform's and the target's motion. Eq. 6's errors: ``docs/errata.md``; the
derivation: ``docs/derivations.md``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple, Protocol

from ..errors import InvalidInputError, PointingSingularityError, require_finite
from ..motion import FixedTarget, PlatformState, TargetTrajectory
from .formulas import MIN_HORIZONTAL_DISTANCE, pointing_reference, wrap_angle

__all__ = [
    "MIN_HORIZONTAL_DISTANCE",
    "Pointing",
    "PointingIK",
    "PointingReference",
    "wrap_angle",
]


class PointingReference(NamedTuple):
    """Desired arm joint trajectory at one instant (q_M^des and derivatives).

    Attributes:
        pan: theta_2^des, relative to the heading, in (-pi, pi] [rad].
        tilt: theta_3^des, elevation [rad].
        pan_rate: d(theta_2^des)/dt [rad/s].
        tilt_rate: d(theta_3^des)/dt [rad/s].
        pan_acc: d^2(theta_2^des)/dt^2 [rad/s^2].
        tilt_acc: d^2(theta_3^des)/dt^2 [rad/s^2].
    """

    pan: float
    tilt: float
    pan_rate: float
    tilt_rate: float
    pan_acc: float
    tilt_acc: float


_make_reference = PointingReference._make  # the hot path's constructor


class Pointing(Protocol):
    """A pointing IK: the closed form (:class:`PointingIK`) or a real head's.

    Attributes:
        target: The target it points at.
    """

    target: TargetTrajectory

    def reference(self, platform: PlatformState) -> PointingReference:
        """The desired arm trajectory at the platform's state."""
        ...

    def reset(self) -> None:
        """Forget the branch followed so far (before a run, or a resampling)."""
        ...


class PointingIK:
    """Desired pan and tilt towards a target, fixed or moving (Eq. 6, corrected).

    Args:
        target: A target trajectory (``motion.targets``), or a fixed position
            ``(x, y, z)`` in the world [m].
        pivot_height: Height of the pan/tilt pivot above the platform
            reference point [m] (``robot.parameters.pivot_height``).

    Raises:
        InvalidInputError: If a fixed target is not 3 finite numbers, or the
            pivot height is not finite.
    """

    def __init__(
        self, target: TargetTrajectory | Sequence[float], pivot_height: float
    ) -> None:
        if not hasattr(target, "at"):
            values = list(target)
            if len(values) != 3:
                raise InvalidInputError("target_in_world", values, "(x, y, z) in m")
            for i, v in enumerate(values):
                require_finite(f"target_in_world[{i}]", v)
            target = FixedTarget(values)
        self.target: TargetTrajectory = target
        self.pivot_height = require_finite("pivot_height", pivot_height)

    def reset(self) -> None:
        """Nothing to forget: the closed form (Eq. 6) has no state."""

    def reference(self, platform: PlatformState) -> PointingReference:
        """The desired arm trajectory at the platform's state.

        Args:
            platform: Platform pose, velocity and acceleration (finite: the
                platform trajectory guarantees it).

        Returns:
            Desired angles, rates and accelerations.

        Raises:
            PointingSingularityError: If the target lies on the pan axis
                (closer to it than ``MIN_HORIZONTAL_DISTANCE``): pan is
                undefined there.
        """
        t, x, y, heading, speed, yaw_rate, acc, yaw_acc, _ = platform
        target = self.target.at(t)
        rho, *reference = pointing_reference(
            target, (x, y, heading, speed, yaw_rate, acc, yaw_acc), self.pivot_height
        )
        if rho < MIN_HORIZONTAL_DISTANCE:
            raise PointingSingularityError(
                "target_in_world",
                tuple(target[:3]),
                f"a point at least {MIN_HORIZONTAL_DISTANCE} m off the pan axis "
                f"(the vertical through the pivot at ({x:.6g}, {y:.6g}, "
                f"{self.pivot_height:.6g}) m)",
                f"horizontal distance {rho:.3g} m: pan is undefined",
            )
        return _make_reference(reference)
