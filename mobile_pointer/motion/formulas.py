"""The motion layer's drive formulas, each written once, in plain ``math``.

The Python classes (drives, the platform trajectory, targets) call these
functions; the compiled loop (``simulation.fast``) compiles the very same
functions with numba, so the two paths evaluate one formula. They take and
return plain floats (tuples for several values), never look anything up and
never raise: the classes do the look-ups and the checks.

Derivations: ``docs/derivations.md`` (platform motion, waypoint routes,
recorded routes, targets).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = [
    "constant_rates",
    "motion_in_world",
    "ramp_profile",
    "recorded_path",
    "smoothstep",
    "tangent_path",
    "wheel_path",
    "wheel_segment",
    "yaw_disturbance",
]


def motion_in_world(
    heading: float, speed: float, yaw_rate: float, acceleration: float
) -> tuple[float, float, float, float]:
    """World velocity and acceleration of a platform moving along its heading.

    ``v = speed e_h``, ``a = acceleration e_h + speed yaw_rate e_l`` with
    ``e_h = (cos h, sin h)`` and ``e_l = (-sin h, cos h)``: no side slip, so
    the lateral acceleration is the centripetal one.

    Returns:
        ``(dx/dt, dy/dt, d2x/dt2, d2y/dt2)`` [m/s, m/s, m/s^2, m/s^2].
    """
    c, s = math.cos(heading), math.sin(heading)
    centripetal = speed * yaw_rate
    return (
        speed * c,
        speed * s,
        acceleration * c - centripetal * s,
        acceleration * s + centripetal * c,
    )


def smoothstep(u: float, duration: float) -> tuple[float, float, float]:
    """The quintic smoothstep ``S(u) = 6u^5 - 15u^4 + 10u^3`` over ``duration``.

    With ``u = (t - t0) / duration``, S rises from 0 to 1 while its first
    and second derivatives vanish at both ends.

    Args:
        u: Normalised time in [0, 1].
        duration: The blend's duration [s].

    Returns:
        ``(S, dS/dt [1/s], integral of S dt from t0 [s])``.
    """
    u2 = u * u
    u3 = u2 * u
    return (
        u3 * (10.0 + u * (-15.0 + 6.0 * u)),
        30.0 * u2 * (1.0 - u) ** 2 / duration,
        duration * u3 * u * (2.5 + u * (-3.0 + u)),
    )


def wheel_segment(
    t: float,
    t0: float,
    t1: float,
    angles: tuple[float, float],
    speeds0: tuple[float, float],
    speeds1: tuple[float, float],
) -> tuple[float, float, float, float, float, float]:
    """Both wheels between two knots, blended by :func:`smoothstep` (Eq. 7).

    Args:
        t: Time [s], ``t0 <= t <= t1``.
        t0: The segment's first knot [s].
        t1: Its last knot [s].
        angles: ``(right, left)`` wheel angles at t0 [rad].
        speeds0: ``(right, left)`` wheel speeds at t0 [rad/s].
        speeds1: The same at t1.

    Returns:
        ``(right angle, left angle, right speed, left speed, right
        acceleration, left acceleration)`` [rad, rad/s, rad/s^2].
    """
    dt = t1 - t0
    step, step_rate, step_integral = smoothstep((t - t0) / dt, dt)
    dr = speeds1[0] - speeds0[0]
    dl = speeds1[1] - speeds0[1]
    elapsed = t - t0
    return (
        angles[0] + speeds0[0] * elapsed + dr * step_integral,
        angles[1] + speeds0[1] * elapsed + dl * step_integral,
        speeds0[0] + dr * step,
        speeds0[1] + dl * step,
        dr * step_rate,
        dl * step_rate,
    )


def wheel_path(
    wheels: tuple[float, float, float, float, float, float],
    half_radius: float,
    ratio: float,
) -> tuple[float, float, float, float, float, float]:
    """Path coordinates of a differential drive from its wheels (Eq. 7).

    ``speed = R_w (w_r + w_l) / 2`` and ``yaw_rate = R_w (w_r - w_l) / b``.

    Args:
        wheels: The wheels' state, as :func:`wheel_segment` returns it.
        half_radius: R_w / 2 [m].
        ratio: R_w / b [1].

    Returns:
        ``(s, heading change, speed, yaw_rate, acceleration,
        yaw_acceleration)`` [m, rad, m/s, rad/s, m/s^2, rad/s^2].
    """
    ar, al, wr, wl, dwr, dwl = wheels
    return (
        half_radius * (ar + al),
        ratio * (ar - al),
        half_radius * (wr + wl),
        ratio * (wr - wl),
        half_radius * (dwr + dwl),
        ratio * (dwr - dwl),
    )


def constant_rates(
    first: float, second: float, first_rate: float, second_rate: float, tau: float
) -> tuple[float, float, float, float, float, float]:
    """Two coordinates ``tau`` seconds on at constant rates (after a drive ends).

    A drive's path (s, heading change) or a pair of wheels (right, left angle).

    Returns:
        ``(first, second, first_rate, second_rate, 0, 0)``: the layout of
        :func:`wheel_path` and :func:`wheel_segment`.
    """
    return (
        first + first_rate * tau,
        second + second_rate * tau,
        first_rate,
        second_rate,
        0.0,
        0.0,
    )


def ramp_profile(
    t: float,
    cruise_speed: float,
    ramp_time: float,
    cruise_time: float,
    end_time: float,
    length: float,
) -> tuple[float, float, float]:
    """A speed profile from rest to rest: smoothstep ramps and a cruise.

    Args:
        t: Time [s].
        cruise_speed: The speed between the ramps [m/s].
        ramp_time: Each ramp's duration [s].
        cruise_time: Time at cruise speed [s].
        end_time: When the platform stops [s].
        length: The path's length [m].

    Returns:
        ``(s, ds/dt, d2s/dt2)`` [m, m/s, m/s^2].
    """
    v, ramp = cruise_speed, ramp_time
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    if t >= end_time:
        return length, 0.0, 0.0
    if t < ramp:
        step, rate, integral = smoothstep(t / ramp, ramp)
        return v * integral, v * step, v * rate
    if t <= ramp + cruise_time:
        return 0.5 * v * ramp + v * (t - ramp), v, 0.0
    step, rate, integral = smoothstep((end_time - t) / ramp, ramp)
    return length - v * integral, v * step, -v * rate


def tangent_path(
    s: float,
    first: Sequence[float],
    second: Sequence[float],
    third: Sequence[float],
    near_angle: float,
    heading0: float,
    speed: float,
    acceleration: float,
) -> tuple[float, float, float, float, float, float]:
    """Path coordinates of a platform along a curve's tangent (no side slip).

    The heading is the tangent's angle, taken on the turn of ``near_angle``;
    the yaw rate is the curvature times the speed.

    Args:
        s: Path length driven [m].
        first: ``(x', y')`` of the curve in its parameter u.
        second: ``(x'', y'')``.
        third: ``(x''', y''')``.
        near_angle: The tangent's unwrapped angle near u [rad].
        heading0: The heading at t = 0 [rad].
        speed: ds/dt [m/s].
        acceleration: d2s/dt2 [m/s^2].

    Returns:
        ``(s, heading change, speed, yaw_rate, acceleration,
        yaw_acceleration)``, as :func:`wheel_path`.
    """
    dx, dy = first
    ddx, ddy = second
    dddx, dddy = third
    angle = math.atan2(dy, dx)
    angle += math.tau * round((near_angle - angle) / math.tau)
    g2 = dx * dx + dy * dy
    g = math.sqrt(g2)
    cross = dx * ddy - dy * ddx
    kappa = cross / (g2 * g)
    dcross = dx * dddy - dy * dddx
    dkappa_du = (dcross * g2 - 3.0 * cross * (dx * ddx + dy * ddy)) / (g2 * g2 * g)
    dkappa_ds = dkappa_du / g
    return (
        s,
        angle - heading0,
        speed,
        kappa * speed,
        acceleration,
        dkappa_ds * speed * speed + kappa * acceleration,
    )


def recorded_path(
    distance: float,
    heading: float,
    heading0: float,
    velocity: tuple[float, float],
    acceleration: tuple[float, float],
    yaw_rate: float,
    yaw_acceleration: float,
) -> tuple[float, float, float, float, float, float]:
    """Path coordinates of a smoothed record ``x(t), y(t), heading(t)``.

    The speed is the velocity's component along the heading; its derivative
    adds the yaw rate times the lateral component (the side slip).

    Args:
        distance: Path length s(t) [m].
        heading: The smoothed heading [rad].
        heading0: The heading at t = 0 [rad].
        velocity: ``(dx/dt, dy/dt)`` [m/s].
        acceleration: ``(d2x/dt2, d2y/dt2)`` [m/s^2].
        yaw_rate: d(heading)/dt [rad/s].
        yaw_acceleration: [rad/s^2].

    Returns:
        As :func:`wheel_path`.
    """
    vx, vy = velocity
    ax, ay = acceleration
    c, s = math.cos(heading), math.sin(heading)
    lateral = -vx * s + vy * c
    return (
        distance,
        heading - heading0,
        vx * c + vy * s,
        yaw_rate,
        ax * c + ay * s + yaw_rate * lateral,  # d/dt of the forward speed
        yaw_acceleration,
    )


def yaw_disturbance(
    amplitude: float, angular_frequency: float, t: float
) -> tuple[float, float, float]:
    """Heading offset ``A / w^2 (1 - cos w t)``, its rate and acceleration.

    The yaw acceleration is ``A cos(w t)``: the offset starts from rest and
    stays within ``[0, 2 A / w^2]``.

    Args:
        amplitude: A [rad/s^2].
        angular_frequency: w [rad/s], > 0.
        t: Time [s].

    Returns:
        ``(offset [rad], rate [rad/s], acceleration [rad/s^2])``.
    """
    omega = angular_frequency
    c, s = math.cos(omega * t), math.sin(omega * t)
    return (
        amplitude / (omega * omega) * (1.0 - c),
        amplitude / omega * s,
        amplitude * c,
    )
