"""Pointing inverse kinematics: desired pan and tilt (Eq. 6, corrected).

The arm points at the target when its axis, from the pivot, passes through
the target. With the pivot at ``p = (x, y, h)`` (the platform reference point
raised by the pivot height h) and ``d = target - p``:

    pan_des  = wrap(atan2(d_y, d_x) - heading)
    tilt_des = atan2(d_z, hypot(d_x, d_y))

Eq. 6 of the paper writes the pan as ``arctan`` of a ratio (wrong by pi in
half of the plane) and the tilt as ``arcsin(z_tp / D)`` with D measured from
the platform's ground point (it drops the pivot height). See
``docs/errata.md``. The first and second time derivatives follow in closed
form from the platform's velocity and acceleration; the pivot moves with the
platform reference point because it sits straight above it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

from .errors import InvalidInputError, PointingSingularityError, require_finite
from .platform import PlatformState, motion_in_world

__all__ = [
    "PointingReference",
    "pointing_reference",
    "reference_angles",
    "wrap_angle",
]

#: Horizontal target distance [m] below which the pan angle is undefined.
MIN_HORIZONTAL_DISTANCE = 1e-6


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


def wrap_angle(angle: float) -> float:
    """Wrap an angle to (-pi, pi], the shortest way round.

    Args:
        angle: Angle [rad].

    Returns:
        The equivalent angle in (-pi, pi] [rad].
    """
    wrapped = math.remainder(angle, math.tau)  # in [-pi, pi]
    return math.pi if wrapped == -math.pi else wrapped


def pointing_reference(
    target_in_world: Sequence[float], platform: PlatformState, pivot_height: float
) -> PointingReference:
    """Desired pan and tilt, with their rates and accelerations.

    Args:
        target_in_world: Target position ``(x, y, z)`` in the world [m].
        platform: Platform pose, velocity and acceleration (path coordinates).
        pivot_height: Height of the pan/tilt pivot above the platform
            reference point [m] (``robot.parameters.pivot_height``).

    Returns:
        The desired arm trajectory at this instant.

    Raises:
        InvalidInputError: If an input is not finite.
        PointingSingularityError: If the target lies on the pan axis (at, above
            or below the pivot, closer than ``MIN_HORIZONTAL_DISTANCE``), where
            the pan angle is undefined.
    """
    if len(target_in_world) != 3:
        raise InvalidInputError("target_in_world", target_in_world, "(x, y, z) in m")
    tx, ty, tz = (
        require_finite(f"target_in_world[{i}]", v)
        for i, v in enumerate(target_in_world)
    )
    h = require_finite("pivot_height", pivot_height)
    for name in (
        "x",
        "y",
        "heading",
        "speed",
        "yaw_rate",
        "acceleration",
        "yaw_acceleration",
    ):
        require_finite(f"platform.{name}", getattr(platform, name))
    p = platform
    return PointingReference(
        *reference_angles(
            tx,
            ty,
            tz,
            h,
            p.x,
            p.y,
            p.heading,
            p.speed,
            p.yaw_rate,
            p.acceleration,
            p.yaw_acceleration,
        )
    )


def reference_angles(
    tx: float,
    ty: float,
    tz: float,
    pivot_height: float,
    x: float,
    y: float,
    heading: float,
    speed: float,
    yaw_rate: float,
    acc: float,
    yaw_acc: float,
) -> tuple[float, float, float, float, float, float]:
    """:func:`pointing_reference` on plain floats, for hot loops.

    Inputs are not checked for finiteness (the caller did); the singularity
    on the pan axis still raises.

    Returns:
        ``(pan, tilt, pan_rate, tilt_rate, pan_acc, tilt_acc)``.

    Raises:
        PointingSingularityError: If the target is on the pan axis.
    """
    # Target relative to the pivot, and its derivatives (the target is fixed,
    # so they are minus the platform's world velocity and acceleration).
    dx, dy, dz = tx - x, ty - y, tz - pivot_height
    px, py, pax, pay = motion_in_world(heading, speed, yaw_rate, acc)
    vx, vy, ax, ay = -px, -py, -pax, -pay

    rho2 = dx * dx + dy * dy
    rho = math.sqrt(rho2)
    if rho < MIN_HORIZONTAL_DISTANCE:
        raise PointingSingularityError(
            "target_in_world",
            (tx, ty, tz),
            f"a point off the pan axis (horizontal distance >= "
            f"{MIN_HORIZONTAL_DISTANCE} m from the pivot at "
            f"({x}, {y}, {pivot_height}))",
            f"horizontal distance {rho:.3g} m: pan is undefined",
        )

    # Azimuth phi = atan2(dy, dx): pan = phi - heading.
    cross = dx * vy - dy * vx
    phi_rate = cross / rho2
    dot = dx * vx + dy * vy
    phi_acc = (dx * ay - dy * ax) / rho2 - 2.0 * dot * cross / (rho2 * rho2)

    # Elevation = atan2(dz, rho) with dz constant.
    dist2 = rho2 + dz * dz
    rho_rate = dot / rho
    rho_acc = (vx * vx + vy * vy + dx * ax + dy * ay - rho_rate * rho_rate) / rho
    tilt_rate = -dz * rho_rate / dist2
    tilt_acc = -dz * rho_acc / dist2 + 2.0 * dz * rho * rho_rate * rho_rate / (
        dist2 * dist2
    )

    return (
        wrap_angle(math.atan2(dy, dx) - heading),
        math.atan2(dz, rho),
        phi_rate - yaw_rate,
        tilt_rate,
        phi_acc - yaw_acc,
        tilt_acc,
    )
