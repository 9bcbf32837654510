"""Prescribed platform motion: wheel-speed profiles and the platform's path.

Someone else drives the platform; this layer says where it is, how fast it
goes and how it accelerates, at any time (Section 3 of the paper).
"""

from .demands import PlatformDemands, peak_demands
from .drives import Drive, PathPoint, WheelDrive
from .formulas import motion_in_world
from .path_state import (
    NONHOLONOMIC_TOLERANCE,
    PathState,
    path_state_from_world,
    validate_state,
    world_state_from_path,
)
from .platform import PlatformState, PlatformTrajectory
from .recorded_route import MAX_SIDE_SLIP, RecordedDrive
from .tables import read_table
from .targets import (
    ConstantVelocityTarget,
    FixedTarget,
    OrbitTarget,
    TargetState,
    TargetTrajectory,
    WaypointTarget,
    target_from_csv,
)
from .waypoint_path import SpeedLimits, WaypointDrive
from .wheel_speeds import (
    MAX_TIME,
    WheelSpeedProfile,
    WheelState,
    default_wheel_speed_profile,
)

__all__ = [
    "MAX_SIDE_SLIP",
    "MAX_TIME",
    "NONHOLONOMIC_TOLERANCE",
    "ConstantVelocityTarget",
    "Drive",
    "FixedTarget",
    "OrbitTarget",
    "PathPoint",
    "PathState",
    "PlatformDemands",
    "PlatformState",
    "PlatformTrajectory",
    "RecordedDrive",
    "SpeedLimits",
    "TargetState",
    "TargetTrajectory",
    "WaypointDrive",
    "WaypointTarget",
    "WheelDrive",
    "WheelSpeedProfile",
    "WheelState",
    "default_wheel_speed_profile",
    "motion_in_world",
    "path_state_from_world",
    "peak_demands",
    "read_table",
    "target_from_csv",
    "validate_state",
    "world_state_from_path",
]
