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

# The names load on first use (PEP 562): ``import mobile_pointer`` and a
# refused command stay quick, and Pinocchio, scipy's splines, the URDF reader
# and the views load only when something needs them.
from importlib import import_module
from typing import TYPE_CHECKING, Any

from ._version import __version__

_HOMES = {
    "ArmMatrices": ".dynamics",
    "GAIN_SETS": ".control",
    "GainReport": ".scenario",
    "HeadRobot": ".robot",
    "InvalidInputError": ".errors",
    "JointLimits": ".robot",
    "Joints": ".values",
    "MobilePointerError": ".errors",
    "ModelAssumptionError": ".errors",
    "NonholonomicConstraintError": ".errors",
    "OutputFolderError": ".errors",
    "PaperRobot": ".robot",
    "PlatformState": ".motion",
    "PlatformTrajectory": ".motion",
    "PointingIK": ".pointing",
    "PointingReference": ".pointing",
    "PointingSingularityError": ".errors",
    "Robot": ".robot",
    "RobotConfigError": ".errors",
    "RobotDescriptionError": ".errors",
    "RobotParameters": ".robot",
    "Run": ".simulation",
    "RunSummary": ".results",
    "Scenario": ".scenario",
    "ScenarioError": ".errors",
    "ScenarioFileError": ".errors",
    "SweepFileError": ".errors",
    "UnstableLoopError": ".errors",
    "arm_dynamics": ".dynamics",
    "default_wheel_speed_profile": ".motion",
    "draw_figures": ".views",
    "gain_report": ".scenario",
    "load_robot": ".robot",
    "load_scenario": ".scenario",
    "platform_reactions": ".dynamics",
    "robot_for": ".scenario",
    "save": ".api",
    "simulate": ".api",
    "summarize": ".results",
    "wrap_angle": ".pointing",
}

if TYPE_CHECKING:
    from .api import save as save
    from .api import simulate as simulate
    from .control import GAIN_SETS as GAIN_SETS
    from .dynamics import ArmMatrices as ArmMatrices
    from .dynamics import arm_dynamics as arm_dynamics
    from .dynamics import platform_reactions as platform_reactions
    from .errors import InvalidInputError as InvalidInputError
    from .errors import MobilePointerError as MobilePointerError
    from .errors import ModelAssumptionError as ModelAssumptionError
    from .errors import NonholonomicConstraintError as NonholonomicConstraintError
    from .errors import OutputFolderError as OutputFolderError
    from .errors import PointingSingularityError as PointingSingularityError
    from .errors import RobotConfigError as RobotConfigError
    from .errors import RobotDescriptionError as RobotDescriptionError
    from .errors import ScenarioError as ScenarioError
    from .errors import ScenarioFileError as ScenarioFileError
    from .errors import SweepFileError as SweepFileError
    from .errors import UnstableLoopError as UnstableLoopError
    from .motion import PlatformState as PlatformState
    from .motion import PlatformTrajectory as PlatformTrajectory
    from .motion import default_wheel_speed_profile as default_wheel_speed_profile
    from .pointing import PointingIK as PointingIK
    from .pointing import PointingReference as PointingReference
    from .pointing import wrap_angle as wrap_angle
    from .results import RunSummary as RunSummary
    from .results import summarize as summarize
    from .robot import HeadRobot as HeadRobot
    from .robot import JointLimits as JointLimits
    from .robot import PaperRobot as PaperRobot
    from .robot import Robot as Robot
    from .robot import RobotParameters as RobotParameters
    from .robot import load_robot as load_robot
    from .scenario import GainReport as GainReport
    from .scenario import Scenario as Scenario
    from .scenario import gain_report as gain_report
    from .scenario import load_scenario as load_scenario
    from .scenario import robot_for as robot_for
    from .simulation import Run as Run
    from .values import Joints as Joints
    from .views import draw_figures as draw_figures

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
    "__version__",
    "arm_dynamics",
    "default_wheel_speed_profile",
    "draw_figures",
    "gain_report",
    "load_robot",
    "load_scenario",
    "platform_reactions",
    "robot_for",
    "save",
    "simulate",
    "summarize",
    "wrap_angle",
]


def __getattr__(name: str) -> Any:
    """Load an exported name from its layer on first use."""
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'mobile_pointer' has no attribute {name!r}")
    value = getattr(import_module(home, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
