"""The fast path's inputs: a scenario's motion, target and gains as arrays.

The compiled loop (:mod:`.motion`, :mod:`.kernels`) reads the platform and
the target from the coefficients their Python classes already hold (a
drive's wheel-speed knots or splines, the x, y Hermite nodes; a target's
position, velocity, orbit or spline), so it evaluates the very same
formulas without calling back into Python.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from ...control import ArmRange, GainValues, PDGains
from ...motion import (
    ConstantVelocityTarget,
    FixedTarget,
    OrbitTarget,
    PlatformTrajectory,
    RecordedDrive,
    TargetTrajectory,
    WaypointDrive,
    WaypointTarget,
    WheelDrive,
    WheelSpeedProfile,
)
from ...motion.piecewise import PiecewiseCubic
from ...values import Joints

__all__ = [
    "FIXED",
    "ORBIT",
    "RECORDED",
    "SPLINE",
    "VELOCITY",
    "WAYPOINTS",
    "WHEELS",
    "LoopTable",
    "example_table",
    "loop_table",
]

#: Target kinds of :class:`TargetTable`.
FIXED, VELOCITY, ORBIT, SPLINE = 0, 1, 2, 3
#: Drive kinds of :class:`PlatformTable`.
WHEELS, WAYPOINTS, RECORDED = 0, 1, 2


class PlatformTable(NamedTuple):
    """A platform trajectory: its drive's numbers and the x, y nodes.

    Fields a drive does not use hold a placeholder.

    Attributes:
        kind: ``WHEELS``, ``WAYPOINTS`` or ``RECORDED``.
        heading0: The trajectory's heading at t = 0 [rad].
        node_times: Hermite nodes of x(t), y(t) [s].
        node_x: ``(x, dx/dt, d2x/dt2)`` at each node, shape (m, 3).
        node_y: The same for y.
        knot_times: Wheels: the speed knots [s].
        right: Wheels: right-wheel speed at each knot [rad/s].
        left: Wheels: left-wheel speed at each knot [rad/s].
        angles: Wheels: ``(right, left)`` angle at each knot [rad], (n, 2).
        half_radius: Wheels: R_w / 2 [m].
        ratio: Wheels: R_w / b [1].
        scalars: Waypoints: cruise speed, ramp time, cruise time, end time,
            length, the drive's start heading; a record: its end time in
            slot 3, start heading in slot 5.
        spline0_breaks: Break points of spline 0 (waypoints: the curve
            ``(x, y)(u)``; a record: x(t)).
        spline0: Its ``(c3, c2, c1, c0)`` per interval and component.
        spline1_breaks: Spline 1 (waypoints: u(s); a record: y(t)).
        spline1: Its coefficients.
        spline2_breaks: Spline 2 (a record: heading(t)).
        spline2: Its coefficients.
        spline3_breaks: Spline 3 (a record: s(t)).
        spline3: Its coefficients.
        grid_u: Waypoints: the u grid of the unwrapped tangent angle.
        grid_angle: Waypoints: that angle [rad].
        end_point: A record: the path point at its end.
    """

    kind: int
    heading0: float
    node_times: np.ndarray
    node_x: np.ndarray
    node_y: np.ndarray
    knot_times: np.ndarray
    right: np.ndarray
    left: np.ndarray
    angles: np.ndarray
    half_radius: float
    ratio: float
    scalars: np.ndarray
    spline0_breaks: np.ndarray
    spline0: np.ndarray
    spline1_breaks: np.ndarray
    spline1: np.ndarray
    spline2_breaks: np.ndarray
    spline2: np.ndarray
    spline3_breaks: np.ndarray
    spline3: np.ndarray
    grid_u: np.ndarray
    grid_angle: np.ndarray
    end_point: np.ndarray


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
        gains: ``(K_p, K_v)`` of pan, then of tilt [1/s^2, 1/s].
        limits: ``(pan_lower, pan_upper, tilt_lower, tilt_upper)`` [rad].
        torque_limits: ``(pan, tilt)`` effort limits [N m] (inf: none).
        disturbance: The plant's yaw disturbance ``(A [rad/s^2], w
            [rad/s])`` (A = 0: none).
        head: A real head's chain (``pointing.head_formulas``, its IK in
            the loop), or empty: the paper robot's closed form (Eq. 6) with
            ``pivot_height``.
    """

    platform: PlatformTable
    target: TargetTable
    pivot_height: float
    gains: np.ndarray
    limits: np.ndarray
    torque_limits: np.ndarray
    disturbance: np.ndarray
    head: np.ndarray


def _spline(spline: PiecewiseCubic | None) -> tuple[np.ndarray, np.ndarray]:
    if spline is None:
        return np.zeros(2), np.zeros((1, 4, 1))
    return np.array(spline.breaks, dtype=float), spline.coefficients


@functools.lru_cache(maxsize=64)
def platform_table(platform: PlatformTrajectory) -> PlatformTable:
    """The numbers of a platform trajectory and its drive.

    Kept per trajectory object (the scenario keeps those per platform
    section), so a sweep packs each route once.
    """
    drive = platform.drive
    node_times, node_x, node_y = platform.position_nodes
    wheels: tuple = (np.zeros(2), np.zeros(2), np.zeros(2), np.zeros((2, 2)), 0.0, 0.0)
    splines: list[PiecewiseCubic | None] = [None] * 4
    scalars, grid_u, grid_angle = np.zeros(6), np.zeros(1), np.zeros(1)
    end_point = np.zeros(6)
    if isinstance(drive, WheelDrive):
        kind = WHEELS
        profile = drive.profile
        wheels = (
            np.array(profile.times, dtype=float),
            np.array(profile.right, dtype=float),
            np.array(profile.left, dtype=float),
            np.array(profile.knot_angles, dtype=float).reshape(-1, 2),
            0.5 * drive.wheel_radius,
            drive.wheel_radius / drive.track,
        )
    elif isinstance(drive, WaypointDrive):
        kind = WAYPOINTS
        splines[:2] = [drive.curve, drive.arc_parameter]
        scalars = np.array(
            [
                drive.cruise_speed,
                drive.ramp_time,
                drive.cruise_time,
                drive.end_time,
                drive.length,
                drive.start_pose[2],
            ]
        )
        grid_u, grid_angle = (np.array(v) for v in drive.tangent_angles)
    elif isinstance(drive, RecordedDrive):
        kind = RECORDED
        splines = [*drive.track, drive.distance]
        scalars[3], scalars[5] = drive.end_time, drive.start_pose[2]
        end_point = np.array(drive.end_point, dtype=float)
    else:
        raise TypeError(f"no table for a {type(drive).__name__}")
    (b0, s0), (b1, s1), (b2, s2), (b3, s3) = (_spline(s) for s in splines)
    knot_times, right, left, angles, half_radius, ratio = wheels
    return PlatformTable(
        kind,
        float(platform.initial_pose[2]),
        node_times,
        node_x,
        node_y,
        knot_times,
        right,
        left,
        angles,
        half_radius,
        ratio,
        scalars,
        b0,
        s0,
        b1,
        s1,
        b2,
        s2,
        b3,
        s3,
        grid_u,
        grid_angle,
        end_point,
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
    torque_limits: Joints[float] | None = None,
    disturbance: tuple[float, float] = (0.0, 1.0),
    head: Sequence[float] | None = None,
) -> LoopTable:
    """All the compiled loop's constants for one run.

    Args:
        platform: The platform's motion.
        target: The target's motion.
        pivot_height: [m].
        gains: Constant gains.
        limits: The joints' position limits.
        torque_limits: ``(pan, tilt)`` [N m] at which the applied torque
            saturates (None: never).
        disturbance: ``(A, w)`` of the plant's yaw disturbance ``A cos(w t)``
            [rad/s^2, rad/s] (A = 0: none).
        head: A real head's chain (``HeadPointingIK.chain``), whose IK the
            loop then evaluates (None: Eq. 6 with ``pivot_height``).
    """
    return LoopTable(
        platform_table(platform),
        target_table(target),
        float(pivot_height),
        np.array(
            [gains.pan.kp, gains.pan.kv, gains.tilt.kp, gains.tilt.kv], dtype=float
        ),
        np.array(
            [limits.pan_lower, limits.pan_upper, limits.tilt_lower, limits.tilt_upper],
            dtype=float,
        ),
        np.array(torque_limits or (np.inf, np.inf), dtype=float),
        np.array(disturbance, dtype=float),
        np.array(() if head is None else head, dtype=float),
    )


def example_table() -> LoopTable:
    """A table of the smallest run: its numba type is every run's."""
    drive = WheelDrive(WheelSpeedProfile([0.0], [0.0], [0.0]), 1.0, 1.0)
    return loop_table(
        PlatformTrajectory(drive),
        FixedTarget([1.0, 0.0, 0.0]),
        0.0,
        Joints(PDGains(0.0, 0.0), PDGains(0.0, 0.0)),
        ArmRange(),
    )
