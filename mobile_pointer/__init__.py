"""mobile-pointer: keep a pan/tilt arm on a moving platform pointed at a target.

A reproduction, and a check, of Gomes & Ferreira, "Manipulator control on a
mobile robot". The data flow, bottom to top (each layer imports only those
below it): :mod:`~mobile_pointer.robot`, :mod:`~mobile_pointer.motion`,
:mod:`~mobile_pointer.pointing`, :mod:`~mobile_pointer.dynamics`,
:mod:`~mobile_pointer.control`, :mod:`~mobile_pointer.scenario`,
:mod:`~mobile_pointer.simulation`, :mod:`~mobile_pointer.results`,
:mod:`~mobile_pointer.sweeps`, :mod:`~mobile_pointer.views`; beside the views,
:mod:`~mobile_pointer.paper` checks the paper. Under them all:
:mod:`~mobile_pointer.errors`, :mod:`~mobile_pointer.values` (the pan/tilt
pair), :mod:`~mobile_pointer.keys` (configuration keys and their bounds) and
:mod:`~mobile_pointer.files` (reading input files safely). ``docs/`` has the
derivations, the errata, the robots, the motion and the studies.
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
    RobotConfigError,
    RobotDescriptionError,
    ScenarioError,
    ScenarioFileError,
    SweepFileError,
    UnstableLoopError,
)
from .motion import PlatformState, PlatformTrajectory, default_wheel_speed_profile
from .pointing import PointingIK, PointingReference, wrap_angle
from .results import RunSummary, summarize
from .robot import (
    HeadRobot,
    JointLimits,
    PaperRobot,
    Robot,
    RobotParameters,
    load_robot,
)
from .scenario import GainReport, Scenario, gain_report, load_scenario, robot_for
from .simulation import Run, simulate
from .values import Joints

__all__ = [
    "GAIN_SETS",
    "ArmMatrices",
    "GainReport",
    "HeadRobot",
    "InvalidInputError",
    "JointLimits",
    "Joints",
    "MobilePointerError",
    "ModelAssumptionError",
    "NonholonomicConstraintError",
    "OutputFolderError",
    "PaperRobot",
    "PlatformState",
    "PlatformTrajectory",
    "PointingIK",
    "PointingReference",
    "PointingSingularityError",
    "Robot",
    "RobotConfigError",
    "RobotDescriptionError",
    "RobotParameters",
    "Run",
    "RunSummary",
    "Scenario",
    "ScenarioError",
    "ScenarioFileError",
    "SweepFileError",
    "UnstableLoopError",
    "arm_dynamics",
    "default_wheel_speed_profile",
    "gain_report",
    "load_robot",
    "load_scenario",
    "platform_reactions",
    "robot_for",
    "simulate",
    "summarize",
    "wrap_angle",
]

try:  # one source: pyproject.toml, through the installed metadata
    __version__ = version("mobile-pointer")
except PackageNotFoundError:  # pragma: no cover - a bare source tree
    __version__ = "0+unknown"
