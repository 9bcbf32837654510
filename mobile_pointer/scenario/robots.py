"""The robot a scenario runs on: ``[robot] config`` resolved and loaded.

One function for the command line and the sweeps: a relative config file is
taken from the scenario file's folder (or the working folder for a scenario
given as a table), and a problem with it names ``robot.config``.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from ..errors import InvalidInputError, RobotDescriptionError, ScenarioError
from ..robot import SHIPPED_ROBOTS, Robot, load_robot
from .schema import Scenario

__all__ = ["robot_for", "robot_source"]


def robot_source(scenario: Scenario) -> str:
    """``[robot] config`` as :func:`~mobile_pointer.robot.load_robot` takes it.

    A shipped name, or a file path resolved against the scenario's folder.
    """
    config = scenario.robot.config
    if config in SHIPPED_ROBOTS or Path(config).is_absolute():
        return config
    return str(scenario.base_dir / config)


def robot_for(scenario: Scenario) -> Robot:
    """The robot of ``[robot] config`` (loaded once per process and source).

    Raises:
        ScenarioError: Naming ``robot.config`` if the robot cannot be loaded.
    """
    source = robot_source(scenario)
    try:
        return _load(source)
    except (RobotDescriptionError, InvalidInputError) as exc:
        raise ScenarioError(
            "robot.config",
            scenario.robot.config,
            f"one of {list(SHIPPED_ROBOTS)} or a robot config TOML file",
            str(exc),
        ) from None


@lru_cache(maxsize=8)
def _load(source: str) -> Robot:
    return load_robot(source)
