"""Curves in time, each written once in plain ``math``.

Splines, the platform's position between its nodes, the targets' motion.
Like :mod:`.formulas`: the Python classes call these functions and the
compiled loop (``simulation.fast``) compiles the same ones with numba.
Derivations: ``docs/derivations.md`` (platform motion, targets).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = [
    "arc_position",
    "cubic",
    "hermite_sum",
    "orbit_state",
    "quintic_hermite_basis",
    "velocity_state",
]


def cubic(
    c3: float, c2: float, c1: float, c0: float, h: float
) -> tuple[float, float, float]:
    """A cubic ``c3 h^3 + c2 h^2 + c1 h + c0``, its first and second derivative.

    Horner's rule; the third derivative is ``6 c3``.
    """
    return (
        ((c3 * h + c2) * h + c1) * h + c0,
        (3.0 * c3 * h + 2.0 * c2) * h + c1,
        6.0 * c3 * h + 2.0 * c2,
    )


def quintic_hermite_basis(
    h: float, u: float
) -> tuple[float, float, float, float, float, float]:
    """Weights of ``(f0, f0', f0'', f1, f1', f1'')`` on an interval of length h.

    Args:
        h: The interval's length [s].
        u: Normalised position in it, in [0, 1].
    """
    u2 = u * u
    u3 = u2 * u
    h0 = 1.0 - u3 * (10.0 - 15.0 * u + 6.0 * u2)
    return (
        h0,
        h * u * (1.0 - u2 * (6.0 - 8.0 * u + 3.0 * u2)),
        h * h * 0.5 * u2 * (1.0 - u * (3.0 - 3.0 * u + u2)),
        1.0 - h0,
        h * u3 * (-4.0 + 7.0 * u - 3.0 * u2),
        h * h * 0.5 * u3 * (1.0 - 2.0 * u + u2),
    )


def hermite_sum(
    basis: tuple[float, float, float, float, float, float],
    start: tuple[float, float, float],
    end: tuple[float, float, float],
) -> float:
    """The quintic Hermite interpolant from its basis and the two nodes.

    Args:
        basis: :func:`quintic_hermite_basis`.
        start: ``(f, f', f'')`` at the interval's start.
        end: The same at its end.
    """
    b0, b1, b2, b3, b4, b5 = basis
    return (
        b0 * start[0]
        + b1 * start[1]
        + b2 * start[2]
        + b3 * end[0]
        + b4 * end[1]
        + b5 * end[2]
    )


def arc_position(
    x: float, y: float, tau: float, heading: float, speed: float, yaw_rate: float
) -> tuple[float, float]:
    """Where constant speed and yaw rate take the platform in ``tau`` seconds.

    A straight line, or a circular arc whose chord is ``2 r sin(turn / 2)``.

    Args:
        x: World x at the start [m].
        y: World y at the start [m].
        tau: Time since then [s].
        heading: The heading at the end [rad].
        speed: The constant speed [m/s].
        yaw_rate: The constant yaw rate [rad/s].

    Returns:
        ``(x, y)`` at the end [m].
    """
    half_turn = 0.5 * yaw_rate * tau
    chord = speed * tau * (math.sin(half_turn) / half_turn if half_turn != 0.0 else 1.0)
    mid = heading - half_turn  # the heading halfway along the arc
    return x + chord * math.cos(mid), y + chord * math.sin(mid)


def velocity_state(
    position: Sequence[float], velocity: Sequence[float], t: float
) -> tuple[float, float, float, float, float, float, float, float, float]:
    """A target in a straight line: ``p0 + v t``, velocity v, no acceleration.

    Returns:
        ``(x, y, z, vx, vy, vz, ax, ay, az)`` [m, m/s, m/s^2].
    """
    (x, y, z), (vx, vy, vz) = position, velocity
    return x + vx * t, y + vy * t, z + vz * t, vx, vy, vz, 0.0, 0.0, 0.0


def orbit_state(
    centre: Sequence[float],
    radius: float,
    height: float,
    angular_speed: float,
    phase: float,
    t: float,
) -> tuple[float, float, float, float, float, float, float, float, float]:
    """A target on a horizontal circle at constant angular speed.

    Args:
        centre: ``(x, y)`` of the circle [m].
        radius: [m].
        height: z [m].
        angular_speed: Counter-clockwise [rad/s].
        phase: The angle at t = 0 [rad].
        t: Time [s].

    Returns:
        As :func:`velocity_state`: the tangential velocity, the centripetal
        acceleration.
    """
    w = angular_speed
    angle = phase + w * t
    c, s = math.cos(angle), math.sin(angle)
    r = radius
    return (
        centre[0] + r * c,
        centre[1] + r * s,
        height,
        -r * w * s,
        r * w * c,
        0.0,
        -r * w * w * c,
        -r * w * w * s,
        0.0,
    )
