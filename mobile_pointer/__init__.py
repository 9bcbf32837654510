"""mobile-pointer: keep a pan/tilt arm on a moving platform pointed at a target.

A reproduction, and a check, of Gomes & Ferreira, "Manipulator control on a
mobile robot". The data flow, bottom to top: :mod:`~mobile_pointer.robot`,
:mod:`~mobile_pointer.motion`, :mod:`~mobile_pointer.pointing`,
:mod:`~mobile_pointer.dynamics`, :mod:`~mobile_pointer.control`,
:mod:`~mobile_pointer.simulation`, :mod:`~mobile_pointer.views`;
:mod:`~mobile_pointer.paper` checks the paper.
"""

from importlib.metadata import PackageNotFoundError, version

from .control import GAIN_SETS
from .dynamics import ArmMatrices, arm_dynamics, platform_reactions
from .errors import (
    InvalidInputError,
    MobilePointerError,
    ModelAssumptionError,
    NonholonomicConstraintError,
    OutputFolderError,
    PointingSingularityError,
    RobotDescriptionError,
    ScenarioError,
    ScenarioFileError,
)
from .motion import PlatformState, PlatformTrajectory, default_wheel_speed_profile
from .pointing import PointingIK, PointingReference, wrap_angle
from .robot import JointLimits, Robot, RobotParameters, load_robot
from .simulation import JointPair, Run, Scenario, load_scenario, simulate

__all__ = [
    "GAIN_SETS",
    "ArmMatrices",
    "InvalidInputError",
    "JointLimits",
    "JointPair",
    "MobilePointerError",
    "ModelAssumptionError",
    "NonholonomicConstraintError",
    "OutputFolderError",
    "PlatformState",
    "PlatformTrajectory",
    "PointingIK",
    "PointingReference",
    "PointingSingularityError",
    "Robot",
    "RobotDescriptionError",
    "RobotParameters",
    "Run",
    "Scenario",
    "ScenarioError",
    "ScenarioFileError",
    "arm_dynamics",
    "default_wheel_speed_profile",
    "load_robot",
    "load_scenario",
    "platform_reactions",
    "simulate",
    "wrap_angle",
]

try:  # one source: pyproject.toml, through the installed metadata
    __version__ = version("mobile-pointer")
except PackageNotFoundError:  # pragma: no cover - a bare source tree
    __version__ = "0+unknown"
