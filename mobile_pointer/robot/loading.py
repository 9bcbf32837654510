"""Loading a robot by name or file: the paper's, a shipped head, or yours."""

from __future__ import annotations

from pathlib import Path

from .base import Robot
from .head import load_head_robot
from .model import PaperRobot, default_urdf_path
from .spec import CONFIGS

__all__ = ["SHIPPED_ROBOTS", "load_robot"]

#: Robots known by name; anything else is a URDF or a robot config file.
SHIPPED_ROBOTS: tuple[str, ...] = (
    "paper",
    *sorted(p.stem for p in CONFIGS.glob("*.toml")),
)


def load_robot(robot: str | Path | None = None) -> Robot:
    """Load a robot: the paper's, a shipped head, or your own.

    Args:
        robot: None or ``"paper"`` (the package's URDF); a ``.urdf`` file laid
            out like it; ``"tiago"`` or ``"pr2"`` (from example-robot-data); or
            a robot config TOML file (``mobile_pointer/robot/configs/``).

    Returns:
        The robot, with its Pinocchio model, limits and pointing frame.

    Raises:
        RobotDescriptionError: If the file is missing or unreadable, or a
            link, joint or frame is missing or of the wrong type or axis.
    """
    if robot is None or str(robot) == "paper":
        return PaperRobot(default_urdf_path())
    if str(robot).endswith(".urdf"):
        return PaperRobot(Path(robot))
    return load_head_robot(robot)
