"""The robot: the URDF read once, its parameters, limits and layout.

The bottom layer: it imports nothing else of the package but its errors and
values. Every robot is a :class:`Robot` (``docs/robots.md``): the paper's
(:class:`PaperRobot`) or a real head on a planar base (:class:`HeadRobot`).
"""

from .base import Robot
from .configuration import (
    CONFIGURATION_NAMES,
    NQ_PINOCCHIO,
    PLATFORM_JOINTS,
    Configuration,
    to_pinocchio,
)
from .head import HeadRobot
from .loading import SHIPPED_ROBOTS, load_robot
from .model import PaperRobot, default_urdf_path
from .parameters import GEOMETRY_TOLERANCE, JointLimits, RobotParameters

__all__ = [
    "CONFIGURATION_NAMES",
    "GEOMETRY_TOLERANCE",
    "NQ_PINOCCHIO",
    "PLATFORM_JOINTS",
    "SHIPPED_ROBOTS",
    "Configuration",
    "HeadRobot",
    "JointLimits",
    "PaperRobot",
    "Robot",
    "RobotParameters",
    "default_urdf_path",
    "load_robot",
    "to_pinocchio",
]
