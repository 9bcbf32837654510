"""Plain math of the base's attitude: sinusoids and Z-Y-X rotation kinematics.

Floats and tuples only (no numpy), so the formulas read as written in
``docs/motion.md`` ("Base attitude"). Angles: yaw psi (the route's heading),
pitch theta, roll phi; ``R = Rz(psi) Ry(theta) Rx(phi)``, world from base.
"""

from __future__ import annotations

import math

__all__ = [
    "Vector",
    "cross",
    "offset_point_motion",
    "sinusoid",
    "zyx_angular_motion",
    "zyx_rotation",
]

#: A 3-vector in the world frame.
Vector = tuple[float, float, float]


def sinusoid(
    amplitude: float, period: float, phase: float, t: float
) -> tuple[float, float, float]:
    """``A sin(2 pi t / T + phase)`` and its first two time derivatives.

    Args:
        amplitude: A [rad or m].
        period: T [s], > 0.
        phase: The phase at t = 0 [rad].
        t: Time [s].

    Returns:
        ``(value, rate, acceleration)``.
    """
    w = 2.0 * math.pi / period
    angle = w * t + phase
    s, c = math.sin(angle), math.cos(angle)
    return amplitude * s, amplitude * w * c, -amplitude * w * w * s


def cross(a: Vector, b: Vector) -> Vector:
    """The cross product ``a x b``."""
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


def zyx_rotation(
    yaw: float, pitch: float, roll: float
) -> tuple[Vector, Vector, Vector]:
    """Rows of ``Rz(yaw) Ry(pitch) Rx(roll)`` [rad in]."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    return (
        (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        (-sp, cp * sr, cp * cr),
    )


def zyx_angular_motion(
    yaw: float,
    pitch: float,
    rates: Vector,
    accelerations: Vector,
) -> tuple[Vector, Vector]:
    """World angular velocity and acceleration of ``Rz(yaw) Ry(pitch) Rx(roll)``.

    ``omega = yaw' e_z + pitch' a + roll' b`` with ``a = Rz e_y`` and
    ``b = Rz Ry e_x``; since ``a' = yaw' e_z x a`` and ``b' = omega_zy x b``
    (``omega_zy = yaw' e_z + pitch' a``, the rate of ``Rz Ry``),
    ``alpha = yaw'' e_z + pitch'' a + pitch' a' + roll'' b + roll' b'``.

    Args:
        yaw: psi [rad].
        pitch: theta [rad].
        rates: ``(yaw', pitch', roll')`` [rad/s].
        accelerations: ``(yaw'', pitch'', roll'')`` [rad/s^2].

    Returns:
        ``(omega, alpha)`` in the world frame [rad/s, rad/s^2].
    """
    yaw_rate, pitch_rate, roll_rate = rates
    yaw_acc, pitch_acc, roll_acc = accelerations
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    a = (-sy, cy, 0.0)
    b = (cy * cp, sy * cp, -sp)
    omega_zy = (pitch_rate * a[0], pitch_rate * a[1], yaw_rate)
    a_dot = cross((0.0, 0.0, yaw_rate), a)
    b_dot = cross(omega_zy, b)
    omega = (
        omega_zy[0] + roll_rate * b[0],
        omega_zy[1] + roll_rate * b[1],
        omega_zy[2] + roll_rate * b[2],
    )
    alpha = tuple(
        pitch_acc * a[k]
        + pitch_rate * a_dot[k]
        + roll_acc * b[k]
        + roll_rate * b_dot[k]
        + (yaw_acc if k == 2 else 0.0)
        for k in range(3)
    )
    return omega, (alpha[0], alpha[1], alpha[2])


def offset_point_motion(
    centre: tuple[Vector, Vector, Vector],
    offset: Vector,
    omega: Vector,
    alpha: Vector,
) -> tuple[Vector, Vector, Vector]:
    """Motion of the point ``centre + offset`` on a body turning about ``centre``.

    The offset is fixed in the body, so ``offset' = omega x offset`` and
    ``offset'' = alpha x offset + omega x (omega x offset)``.

    Args:
        centre: The centre's position, velocity and acceleration [m, m/s,
            m/s^2], world frame.
        offset: From the centre to the point, world frame [m].
        omega: The body's angular velocity, world frame [rad/s].
        alpha: Its angular acceleration, world frame [rad/s^2].

    Returns:
        The point's ``(position, velocity, acceleration)``.
    """
    (c, v, a), r = centre, offset
    w_r = cross(omega, r)
    a_r = cross(alpha, r)
    w_w_r = cross(omega, w_r)
    return (
        (c[0] + r[0], c[1] + r[1], c[2] + r[2]),
        (v[0] + w_r[0], v[1] + w_r[1], v[2] + w_r[2]),
        (
            a[0] + a_r[0] + w_w_r[0],
            a[1] + a_r[1] + w_w_r[1],
            a[2] + a_r[2] + w_w_r[2],
        ),
    )
