"""The robot model: the URDF read once, its parameters, limits and layout.

The bottom layer: it imports nothing else of the package but its errors.
"""

from .configuration import (
    ARM_JOINTS,
    CONFIGURATION_NAMES,
    NQ_PINOCCHIO,
    PLATFORM_JOINTS,
    Configuration,
    to_pinocchio,
)
from .model import Robot, default_urdf_path, load_robot
from .parameters import GEOMETRY_TOLERANCE, JointLimits, RobotParameters

__all__ = [
    "ARM_JOINTS",
    "CONFIGURATION_NAMES",
    "GEOMETRY_TOLERANCE",
    "NQ_PINOCCHIO",
    "PLATFORM_JOINTS",
    "Configuration",
    "JointLimits",
    "Robot",
    "RobotParameters",
    "default_urdf_path",
    "load_robot",
    "to_pinocchio",
]
