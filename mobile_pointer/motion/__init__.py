"""Prescribed platform motion: wheel-speed profiles and the platform's path.

Someone else drives the platform; this layer says where it is, how fast it
goes and how it accelerates, at any time (Section 3 of the paper). An
attitude (roll, pitch, heave) may ride on the planar route; ``spatial_motion``
joins the two into the base's spatial motion.
"""

from .attitude import (
    MAX_TILT,
    Attitude,
    AttitudeState,
    NoAttitude,
    WaveAttitude,
    spatial_motion,
)
from .base_motion import BaseMotion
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
from .recorded_attitude import ATTITUDE_COLUMNS, RecordedAttitude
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
    "ATTITUDE_COLUMNS",
    "MAX_SIDE_SLIP",
    "MAX_TILT",
    "MAX_TIME",
    "NONHOLONOMIC_TOLERANCE",
    "Attitude",
    "AttitudeState",
    "BaseMotion",
    "ConstantVelocityTarget",
    "Drive",
    "FixedTarget",
    "NoAttitude",
    "OrbitTarget",
    "PathPoint",
    "PathState",
    "PlatformDemands",
    "PlatformState",
    "PlatformTrajectory",
    "RecordedAttitude",
    "RecordedDrive",
    "SpeedLimits",
    "TargetState",
    "TargetTrajectory",
    "WaveAttitude",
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
    "spatial_motion",
    "target_from_csv",
    "validate_state",
    "world_state_from_path",
]
