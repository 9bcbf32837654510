"""The pointing layer's scalar formulas (Eq. 6, corrected), in plain ``math``.

:class:`~mobile_pointer.pointing.ik.PointingIK` calls them and the compiled
loop (``simulation.fast``) compiles the same functions with numba. The
derivation of the rates and accelerations: ``docs/derivations.md``; what
Eq. 6 gets wrong: ``docs/errata.md``.
"""

from __future__ import annotations

import math

from ..motion.formulas import motion_in_world

__all__ = ["MIN_HORIZONTAL_DISTANCE", "pointing_reference", "wrap_angle"]

#: Horizontal target distance [m] below which the pan angle is undefined.
MIN_HORIZONTAL_DISTANCE = 1e-6


def wrap_angle(angle: float) -> float:
    """Wrap an angle to (-pi, pi], the shortest way round, exactly.

    ``fmod`` is exact, and so is the one step of 2 pi after it (Sterbenz's
    lemma): the result is the IEEE remainder of ``angle`` by 2 pi, with -pi
    mapped to pi.

    Args:
        angle: Angle [rad], finite.

    Returns:
        The equivalent angle in (-pi, pi] [rad].
    """
    wrapped = math.fmod(angle, math.tau)
    if wrapped > math.pi:
        wrapped -= math.tau
    elif wrapped < -math.pi:
        wrapped += math.tau
    return math.pi if wrapped == -math.pi else wrapped


def pointing_reference(
    target: tuple[float, float, float, float, float, float, float, float, float],
    platform: tuple[float, float, float, float, float, float, float],
    pivot_height: float,
) -> tuple[float, float, float, float, float, float, float]:
    """Desired pan and tilt with their rates and accelerations (Eq. 6).

    With the pivot at ``p = (x, y, h)`` and ``d = target - p``: ``pan =
    wrap(atan2(d_y, d_x) - heading)``, ``tilt = atan2(d_z, hypot(d_x,
    d_y))``; rates and accelerations in closed form from the platform's and
    the target's motion (the pivot moves with the platform's reference
    point, in the horizontal plane).

    Args:
        target: ``(x, y, z, vx, vy, vz, ax, ay, az)`` in the world [m, m/s,
            m/s^2].
        platform: ``(x, y, heading, speed, yaw_rate, acceleration,
            yaw_acceleration)`` [m, rad, m/s, rad/s, m/s^2, rad/s^2].
        pivot_height: The pivot above the platform's reference point [m].

    Returns:
        ``(rho, pan, tilt, pan_rate, tilt_rate, pan_acc, tilt_acc)``: the
        target's horizontal distance from the pan axis rho [m], then the
        reference [rad, rad/s, rad/s^2]. For ``rho <
        MIN_HORIZONTAL_DISTANCE`` pan is undefined and the reference is
        zeros (the caller refuses it).
    """
    tx, ty, tz, tvx, tvy, tvz, tax, tay, taz = target
    x, y, heading, speed, yaw_rate, acc, yaw_acc = platform
    dx, dy, dz = tx - x, ty - y, tz - pivot_height
    px, py, pax, pay = motion_in_world(heading, speed, yaw_rate, acc)
    vx, vy, ax, ay = tvx - px, tvy - py, tax - pax, tay - pay

    rho2 = dx * dx + dy * dy
    rho = math.sqrt(rho2)
    if rho < MIN_HORIZONTAL_DISTANCE:
        return rho, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0

    # Azimuth phi = atan2(dy, dx): pan = phi - heading.
    cross = dx * vy - dy * vx
    phi_rate = cross / rho2
    dot = dx * vx + dy * vy
    phi_acc = (dx * ay - dy * ax) / rho2 - 2.0 * dot * cross / (rho2 * rho2)

    # Elevation = atan2(dz, rho); the terms in tvz, taz vanish for a target
    # at constant height (exactly: they add 0.0).
    dist2 = rho2 + dz * dz
    rho_rate = dot / rho
    rho_acc = (vx * vx + vy * vy + dx * ax + dy * ay - rho_rate * rho_rate) / rho
    tilt_rate = (-dz * rho_rate + rho * tvz) / dist2
    tilt_acc = (
        -dz * rho_acc / dist2
        + 2.0 * dz * rho * rho_rate * rho_rate / (dist2 * dist2)
        + rho * taz / dist2
        + 2.0 * tvz * (rho_rate * (dz * dz - rho2) - rho * dz * tvz) / (dist2 * dist2)
    )
    return (
        rho,
        wrap_angle(math.atan2(dy, dx) - heading),
        math.atan2(dz, rho),
        phi_rate - yaw_rate,
        tilt_rate,
        phi_acc - yaw_acc,
        tilt_acc,
    )
