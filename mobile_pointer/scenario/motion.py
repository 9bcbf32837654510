"""Scenario sections for what moves: ``[robot]``, ``[target]``, ``[platform]``.

The target is fixed (the paper's), moves at constant velocity, orbits, or
follows timed waypoints or a CSV track; the platform follows wheel-speed
knots (the paper's), a route through waypoints, or recorded odometry. File
paths are relative to the scenario file.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar, Literal, get_args

from ..keys import Bound, Choice, Real, Reals, Rows, Text, key
from ..motion import (
    MAX_SIDE_SLIP,
    MAX_TILT,
    MAX_TIME,
    Attitude,
    ConstantVelocityTarget,
    Drive,
    FixedTarget,
    OrbitTarget,
    RecordedAttitude,
    RecordedDrive,
    SpeedLimits,
    TargetTrajectory,
    WaveAttitude,
    WaypointDrive,
    WaypointTarget,
    WheelDrive,
    WheelSpeedProfile,
    default_wheel_speed_profile,
    target_from_csv,
)

__all__ = [
    "ATTITUDE_KINDS",
    "PLATFORM_KINDS",
    "TARGET_KINDS",
    "AttitudeConfig",
    "AttitudeKind",
    "PlatformConfig",
    "PlatformKind",
    "RobotConfig",
    "TargetConfig",
    "TargetKind",
]

#: Values of ``target.kind``.
TargetKind = Literal["fixed", "velocity", "orbit", "waypoints", "csv"]
TARGET_KINDS: tuple[TargetKind, ...] = get_args(TargetKind)
#: Values of ``platform.kind``.
PlatformKind = Literal["wheel_speeds", "waypoints", "csv"]
PLATFORM_KINDS: tuple[PlatformKind, ...] = get_args(PlatformKind)
_DISTANCE = Bound(0.0, 1e6, "m", magnitude=True)
_ANGLE = Bound(0.0, 1000.0, "rad", magnitude=True)
_WHEEL_SPEED = Bound(0.0, 1000.0, "rad/s", magnitude=True)
_SPEED = Bound(0.0, 1000.0, "m/s", magnitude=True)
_TIME = Bound(0.0, MAX_TIME, "s")
_DEFAULT_PROFILE = default_wheel_speed_profile()
#: Values of ``platform.attitude.kind``.
AttitudeKind = Literal["none", "waves", "csv"]
ATTITUDE_KINDS: tuple[AttitudeKind, ...] = get_args(AttitudeKind)
# Roll and pitch amplitudes stay below the motion layer's MAX_TILT (open).
_TILT = Bound(0.0, math.nextafter(MAX_TILT, 0.0), "rad")
_PERIOD = Bound(1e-3, MAX_TIME, "s")
_HEAVE = Bound(0.0, 100.0, "m")
_HEIGHT = Bound(0.0, 1000.0, "m", magnitude=True)


def _resolve(path: str, base: Path) -> Path:
    candidate = Path(path)
    return candidate if candidate.is_absolute() else base / candidate


@dataclass(frozen=True)
class RobotConfig:
    """``[robot]``: which robot (the paper's, a shipped one, or a config file)."""

    config: str = key(
        "paper",
        Text("'paper', 'tiago', 'pr2' or a robot config TOML file", empty=False),
        "the robot the scenario runs on",
    )


@dataclass(frozen=True)
class TargetConfig:
    """``[target]``: what the arm points at, fixed or moving."""

    #: The keys each kind reads (every other key of a kind is unused).
    KIND_KEYS: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "fixed": ("position",),
        "velocity": ("position", "velocity"),
        "orbit": (
            "orbit_centre",
            "orbit_radius",
            "orbit_height",
            "orbit_angular_speed",
            "orbit_phase",
        ),
        "waypoints": ("waypoints",),
        "csv": ("csv",),
    }

    kind: TargetKind = key("fixed", Choice(TARGET_KINDS), "how the target moves")
    position: tuple[float, ...] = key(
        (100.0, 100.0, 10.0),
        Reals(_DISTANCE, ("x", "y", "z")),
        "target at t = 0 in the world frame [m] (Table 2)",
    )
    velocity: tuple[float, ...] = key(
        (0.0, 0.0, 0.0), Reals(_SPEED, ("vx", "vy", "vz")), "kind = velocity [m/s]"
    )
    orbit_centre: tuple[float, ...] = key(
        (0.0, 0.0), Reals(_DISTANCE, ("x", "y")), "kind = orbit: centre [m]"
    )
    orbit_radius: float = key(5.0, Real(Bound(1e-3, 1e6, "m")), "orbit radius [m]")
    orbit_height: float = key(1.5, Real(_DISTANCE), "orbit height z [m]")
    orbit_angular_speed: float = key(
        0.2, Real(Bound(0.0, 100.0, "rad/s", magnitude=True)), "CCW, [rad/s]"
    )
    orbit_phase: float = key(0.0, Real(_ANGLE), "angle at t = 0 [rad]")
    waypoints: tuple[tuple[float, ...], ...] = key(
        (),
        Rows(
            ("t", "x", "y", "z"),
            (_TIME, _DISTANCE, _DISTANCE, _DISTANCE),
            rule="at least 2, times strictly increasing",
        ),
        "kind = waypoints: [[t, x, y, z], ...] [s, m, m, m]",
    )
    csv: str = key("", Text("a CSV file with columns t, x, y, z"), "kind = csv")

    def trajectory(self, base: Path) -> TargetTrajectory:
        """The target's motion (CSV paths relative to ``base``)."""
        if self.kind == "velocity":
            return ConstantVelocityTarget(self.position, self.velocity)
        if self.kind == "orbit":
            return OrbitTarget(
                self.orbit_centre,
                self.orbit_radius,
                self.orbit_height,
                self.orbit_angular_speed,
                self.orbit_phase,
            )
        if self.kind == "waypoints":
            return WaypointTarget(
                [row[0] for row in self.waypoints], [row[1:] for row in self.waypoints]
            )
        if self.kind == "csv":
            return target_from_csv(_resolve(self.csv, base))
        return FixedTarget(self.position)


@dataclass(frozen=True)
class AttitudeConfig:
    """``[platform.attitude]``: roll, pitch and heave riding on the route.

    ``kind = "none"`` (the default) is the level base of the paper: the
    loop is today's, bit for bit. ``"waves"``: each of roll, pitch and heave
    a sinusoid ``A sin(2 pi t / T + phase)``; ``"csv"``: an IMU-style log
    ``t,roll,pitch,heave``, smoothed as a recorded route is. Conventions
    (Z-Y-X, the rotation centre, heave): ``docs/motion.md``.
    """

    #: The keys each kind reads (every other key of a kind is unused).
    KIND_KEYS: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "none": (),
        "waves": (
            *(
                f"{channel}_{name}"
                for channel in ("roll", "pitch", "heave")
                for name in ("amplitude", "period", "phase")
            ),
            "centre_height",
        ),
        "csv": ("csv", "centre_height"),
    }

    kind: AttitudeKind = key(
        "none", Choice(ATTITUDE_KINDS), "the base's roll, pitch and heave"
    )
    roll_amplitude: float = key(0.0, Real(_TILT), "kind = waves: roll [rad]")
    roll_period: float = key(1.0, Real(_PERIOD), "kind = waves: roll period [s]")
    roll_phase: float = key(0.0, Real(_ANGLE), "kind = waves: at t = 0 [rad]")
    pitch_amplitude: float = key(0.0, Real(_TILT), "kind = waves: pitch [rad]")
    pitch_period: float = key(1.0, Real(_PERIOD), "kind = waves: pitch period [s]")
    pitch_phase: float = key(0.0, Real(_ANGLE), "kind = waves: at t = 0 [rad]")
    heave_amplitude: float = key(0.0, Real(_HEAVE), "kind = waves: heave [m]")
    heave_period: float = key(1.0, Real(_PERIOD), "kind = waves: heave period [s]")
    heave_phase: float = key(0.0, Real(_ANGLE), "kind = waves: at t = 0 [rad]")
    centre_height: float = key(
        0.0,
        Real(_HEIGHT),
        "height of the rotation centre above the level base origin [m]",
    )
    csv: str = key(
        "", Text("a CSV file with columns t, roll, pitch, heave"), "kind = csv"
    )

    def attitude(self, base: Path) -> Attitude | None:
        """The attitude (a CSV path relative to ``base``); None for ``"none"``."""
        if self.kind == "waves":
            return WaveAttitude(
                self.roll_amplitude,
                self.roll_period,
                self.roll_phase,
                self.pitch_amplitude,
                self.pitch_period,
                self.pitch_phase,
                self.heave_amplitude,
                self.heave_period,
                self.heave_phase,
                self.centre_height,
            )
        if self.kind == "csv":
            return RecordedAttitude(_resolve(self.csv, base), self.centre_height)
        return None


@dataclass(frozen=True)
class PlatformConfig:
    """``[platform]``: the prescribed motion."""

    #: The keys each kind reads (every other key of a kind is unused).
    KIND_KEYS: ClassVar[Mapping[str, tuple[str, ...]]] = {
        "wheel_speeds": (
            "initial_pose",
            "knot_times",
            "right_wheel_speeds",
            "left_wheel_speeds",
        ),
        "waypoints": (
            "waypoints",
            "top_speed",
            "acceleration_limit",
            "lateral_acceleration_limit",
        ),
        "csv": ("csv", "max_side_slip"),
    }

    kind: PlatformKind = key(
        "wheel_speeds", Choice(PLATFORM_KINDS), "how the platform moves"
    )
    initial_pose: tuple[float, ...] = key(
        (0.0, 0.0, 0.0),
        Reals((_DISTANCE, _DISTANCE, _ANGLE), ("x", "y", "heading")),
        "pose at t = 0 [m, m, rad] (kind = wheel_speeds)",
    )
    knot_times: tuple[float, ...] = key(
        tuple(_DEFAULT_PROFILE.times),
        Reals(
            _TIME,
            at_least=1,
            rule="strictly increasing from 0, as many as each wheel-speed list",
        ),
        "knot times [s], strictly increasing from 0",
    )
    right_wheel_speeds: tuple[float, ...] = key(
        tuple(_DEFAULT_PROFILE.right),
        Reals(_WHEEL_SPEED),
        "right-wheel speed at each knot [rad/s]",
    )
    left_wheel_speeds: tuple[float, ...] = key(
        tuple(_DEFAULT_PROFILE.left),
        Reals(_WHEEL_SPEED),
        "left-wheel speed at each knot [rad/s]",
    )
    waypoints: tuple[tuple[float, ...], ...] = key(
        (),
        Rows(("x", "y"), (_DISTANCE, _DISTANCE), rule="at least 2, 1 mm apart"),
        "kind = waypoints: [[x, y], ...] [m]",
    )
    top_speed: float = key(1.0, Real(Bound(1e-3, 100.0, "m/s")), "kind = waypoints")
    acceleration_limit: float = key(
        0.5, Real(Bound(1e-3, 100.0, "m/s^2")), "kind = waypoints"
    )
    lateral_acceleration_limit: float = key(
        0.5, Real(Bound(1e-3, 100.0, "m/s^2")), "kind = waypoints"
    )
    csv: str = key("", Text("a CSV file with columns t, x, y, heading"), "kind = csv")
    max_side_slip: float = key(
        MAX_SIDE_SLIP, Real(Bound(1e-6, 10.0, "m/s")), "kind = csv: refused above"
    )
    attitude: AttitudeConfig = field(default_factory=AttitudeConfig)

    def wheel_speed_profile(self) -> WheelSpeedProfile:
        """The platform's wheel-speed profile (kind = wheel_speeds)."""
        return WheelSpeedProfile(
            self.knot_times, self.right_wheel_speeds, self.left_wheel_speeds
        )

    def drive(self, wheel_radius: float, track: float, base: Path) -> Drive:
        """The drive of this section, on wheels of R_w and b [m]."""
        if self.kind == "waypoints":
            limits = SpeedLimits(
                self.top_speed, self.acceleration_limit, self.lateral_acceleration_limit
            )
            return WaypointDrive(self.waypoints, limits)
        if self.kind == "csv":
            return RecordedDrive(_resolve(self.csv, base), self.max_side_slip)
        return WheelDrive(self.wheel_speed_profile(), wheel_radius, track)
