"""The control layer's scalar formulas: Eq. 20, the clamp, saturation.

The controllers call them and the compiled loop (``simulation.fast``)
compiles the same functions with numba. See ``docs/derivations.md``.
"""

from __future__ import annotations

__all__ = ["clamp_joint", "commanded_acceleration", "saturate"]


def commanded_acceleration(
    acc_des: float, rate: float, rate_des: float, error: float, kp: float, kv: float
) -> float:
    """One joint's commanded acceleration v of Eq. 20.

    ``v = q''_des + K_v (q'_des - q') + K_p (q_des - q)``, written with the
    error ``e = q - q_des`` (wrapped for pan).

    Args:
        acc_des: Desired acceleration [rad/s^2].
        rate: Joint rate [rad/s].
        rate_des: Desired rate [rad/s].
        error: ``q - q_des`` [rad].
        kp: K_p [1/s^2].
        kv: K_v [1/s].

    Returns:
        v [rad/s^2].
    """
    return acc_des - kv * (rate - rate_des) - kp * error


def clamp_joint(
    angle: float, rate: float, acc: float, lower: float, upper: float
) -> tuple[float, float, float]:
    """One joint's reference held at its nearer limit when outside the range.

    Outside ``[lower, upper]`` the target cannot be pointed at: the joint is
    asked to stay at the limit, at rest. Inside, the reference is unchanged.

    Returns:
        ``(angle, rate, acceleration)`` [rad, rad/s, rad/s^2].
    """
    if lower <= angle <= upper:
        return angle, rate, acc
    return (lower if angle < lower else upper), 0.0, 0.0


def saturate(torque: float, limit: float) -> float:
    """A torque clipped to ``[-limit, limit]`` [N m] (inf: never clipped)."""
    return min(max(torque, -limit), limit)
