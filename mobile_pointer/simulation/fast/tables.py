"""The fast path's inputs: a scenario's motion, target and gains as arrays.

The compiled loop (:mod:`.kernels`) reads the platform and the target from
the coefficients their Python classes already hold (wheel-speed knots and
the x, y Hermite nodes; a target's position, velocity, orbit or spline), so
it evaluates the very same formulas without calling back into Python.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ...control import ArmRange, GainValues
from ...motion import (
    ConstantVelocityTarget,
    FixedTarget,
    OrbitTarget,
    PlatformTrajectory,
    TargetTrajectory,
    WaypointTarget,
    WheelDrive,
)

__all__ = ["FIXED", "ORBIT", "SPLINE", "VELOCITY", "LoopTable", "loop_table"]

#: Target kinds of :class:`TargetTable`.
FIXED, VELOCITY, ORBIT, SPLINE = 0, 1, 2, 3


class PlatformTable(NamedTuple):
    """A wheel drive and its placement (``WheelDrive``, ``PlatformTrajectory``).

    Attributes:
        knot_times: Wheel-speed knots [s].
        right: Right-wheel speed at each knot [rad/s].
        left: Left-wheel speed at each knot [rad/s].
        angles: ``(right, left)`` wheel angle at each knot [rad], shape (n, 2).
        half_radius: R_w / 2 [m].
        ratio: R_w / b [1].
        heading0: Heading at t = 0 [rad].
        node_times: Hermite nodes of x(t), y(t) [s].
        node_x: ``(x, dx/dt, d2x/dt2)`` at each node, shape (m, 3).
        node_y: The same for y.
    """

    knot_times: np.ndarray
    right: np.ndarray
    left: np.ndarray
    angles: np.ndarray
    half_radius: float
    ratio: float
    heading0: float
    node_times: np.ndarray
    node_x: np.ndarray
    node_y: np.ndarray


class TargetTable(NamedTuple):
    """A target trajectory's kind and numbers.

    Attributes:
        kind: ``FIXED``, ``VELOCITY``, ``ORBIT`` or ``SPLINE``.
        values: Fixed: ``(x, y, z)``; velocity: ``(x, y, z, vx, vy, vz)``;
            orbit: ``(cx, cy, radius, height, angular speed, phase)``;
            spline: first then last waypoint ``(x, y, z)``.
        breaks: The spline's break times [s] (one 0 otherwise).
        coefficients: The spline's ``(c3, c2, c1, c0)`` per interval and
            axis, shape (intervals, 4, 3).
    """

    kind: int
    values: np.ndarray
    breaks: np.ndarray
    coefficients: np.ndarray


class LoopTable(NamedTuple):
    """Everything the compiled loop reads (constant during a run).

    Attributes:
        platform: The platform's motion.
        target: The target's motion.
        pivot_height: Pan/tilt pivot above the platform's reference point [m].
        gains: ``(kp_pan, kv_pan, kp_tilt, kv_tilt)`` [1/s^2, 1/s].
        limits: ``(pan_lower, pan_upper, tilt_lower, tilt_upper)`` [rad].
        torque_limits: ``(pan, tilt)`` effort limits [N m] (inf: none).
        disturbance: The plant's yaw disturbance ``(A [rad/s^2], w
            [rad/s])`` (A = 0: none).
    """

    platform: PlatformTable
    target: TargetTable
    pivot_height: float
    gains: np.ndarray
    limits: np.ndarray
    torque_limits: np.ndarray
    disturbance: np.ndarray


def covers(platform: PlatformTrajectory, target: TargetTrajectory) -> str | None:
    """None if the fast path covers this motion and target, else what it lacks."""
    if not isinstance(platform.drive, WheelDrive):
        return "a wheel-speed platform path (not a waypoint route or a record)"
    kinds = (FixedTarget, ConstantVelocityTarget, OrbitTarget, WaypointTarget)
    if not isinstance(target, kinds):
        return "a fixed, constant-velocity, orbit or waypoint target"
    return None


def platform_table(platform: PlatformTrajectory) -> PlatformTable:
    """The arrays of a wheel-driven platform trajectory."""
    drive = platform.drive
    if not isinstance(drive, WheelDrive):
        raise TypeError(f"a WheelDrive is needed, not {type(drive).__name__}")
    profile = drive.profile
    node_times, node_x, node_y = platform.position_nodes
    return PlatformTable(
        np.array(profile.times, dtype=float),
        np.array(profile.right, dtype=float),
        np.array(profile.left, dtype=float),
        np.array(profile.knot_angles, dtype=float).reshape(-1, 2),
        0.5 * drive.wheel_radius,
        drive.wheel_radius / drive.track,
        float(platform.initial_pose[2]),
        node_times,
        node_x,
        node_y,
    )


def target_table(target: TargetTrajectory) -> TargetTable:
    """The kind and numbers of a target trajectory."""
    no_breaks, no_coefficients = np.zeros(1), np.zeros((1, 4, 3))
    if isinstance(target, FixedTarget):
        return TargetTable(FIXED, np.array(target.position), no_breaks, no_coefficients)
    if isinstance(target, ConstantVelocityTarget):
        values = np.array([*target.position, *target.velocity])
        return TargetTable(VELOCITY, values, no_breaks, no_coefficients)
    if isinstance(target, OrbitTarget):
        values = np.array(
            [
                *target.centre,
                target.radius,
                target.height,
                target.angular_speed,
                target.phase,
            ]
        )
        return TargetTable(ORBIT, values, no_breaks, no_coefficients)
    if isinstance(target, WaypointTarget):
        ends = np.array(
            [*target.at(target.times[0])[:3], *target.at(target.times[-1])[:3]]
        )
        spline = target.spline
        return TargetTable(
            SPLINE, ends, np.array(spline.breaks), spline.coefficients.reshape(-1, 4, 3)
        )
    raise TypeError(f"no table for a {type(target).__name__}")


def loop_table(
    platform: PlatformTrajectory,
    target: TargetTrajectory,
    pivot_height: float,
    gains: GainValues,
    limits: ArmRange,
    torque_limits: tuple[float, float] | None = None,
    disturbance: tuple[float, float] = (0.0, 1.0),
) -> LoopTable:
    """All the compiled loop's constants for one run.

    Args:
        platform: The platform's motion (a wheel drive).
        target: The target's motion.
        pivot_height: [m].
        gains: Constant gains.
        limits: The joints' position limits.
        torque_limits: ``(pan, tilt)`` [N m] at which the applied torque
            saturates (None: never).
        disturbance: ``(A, w)`` of the plant's yaw disturbance ``A cos(w t)``
            [rad/s^2, rad/s] (A = 0: none).
    """
    return LoopTable(
        platform_table(platform),
        target_table(target),
        float(pivot_height),
        np.array(gains, dtype=float),
        np.array(
            [limits.pan_lower, limits.pan_upper, limits.tilt_lower, limits.tilt_upper],
            dtype=float,
        ),
        np.array(torque_limits or (np.inf, np.inf), dtype=float),
        np.array(disturbance, dtype=float),
    )
