"""mobile-pointer: keep a pan/tilt arm on a moving platform pointed at a target.

A reproduction, and a check, of Gomes & Ferreira, "Manipulator control on a
mobile robot": the robot in URDF, Pinocchio dynamics, computed-torque
control with critically damped optimal gains, and a meshcat view.
"""

from .errors import (
    InvalidInputError,
    MobilePointerError,
    ModelAssumptionError,
    NonholonomicConstraintError,
    PointingSingularityError,
    RobotDescriptionError,
    ScenarioError,
)
from .plant import PrescribedPlatformPlant
from .platform import PlatformState, PlatformTrajectory
from .pointing import PointingReference, pointing_reference, wrap_angle
from .reactions import PlatformReactions, platform_reactions
from .robot import JointLimits, Robot, RobotParameters, load_robot
from .wheel_speeds import WheelSpeedProfile, default_wheel_speed_profile

__all__ = [
    "InvalidInputError",
    "JointLimits",
    "MobilePointerError",
    "ModelAssumptionError",
    "NonholonomicConstraintError",
    "PlatformReactions",
    "PlatformState",
    "PlatformTrajectory",
    "PointingReference",
    "PointingSingularityError",
    "PrescribedPlatformPlant",
    "Robot",
    "RobotDescriptionError",
    "RobotParameters",
    "ScenarioError",
    "WheelSpeedProfile",
    "default_wheel_speed_profile",
    "load_robot",
    "platform_reactions",
    "pointing_reference",
    "wrap_angle",
]

__version__ = "0.1.0"
