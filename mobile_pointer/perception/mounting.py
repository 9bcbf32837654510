"""Where a robot's camera image points: its axes in the pointing frame.

The camera frame (``camera`` module) is fixed in the robot's pointing frame:
``z`` is the pointing axis; ``y`` (image down) is the world's down at the
home configuration (x = y = heading = pan = tilt = 0) made perpendicular to
the axis; ``x = y × z`` (image right). So the image is upright at home, and
stays so while pan turns (about the vertical) and heading turns the
platform; tilt pitches it, and a pan axis off the vertical rolls it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import RobotDescriptionError

if TYPE_CHECKING:
    from ..robot import Robot

__all__ = ["mounting"]

#: Below this sine of the angle between the axis and the vertical at home,
#: no image direction is "down" [-].
VERTICAL_TOLERANCE = 1e-6


def mounting(robot: Robot) -> tuple[float, ...]:
    """The camera frame's axes in ``robot``'s pointing frame.

    Args:
        robot: Any robot of the package.

    Returns:
        A rotation as 9 numbers row by row (columns: the camera's x, y, z
        in the pointing frame), for :class:`CameraModel`'s ``mounting``.

    Raises:
        RobotDescriptionError: If the pointing axis is vertical at home
            (no direction of the image is then down).
    """
    rotation = robot.pointing_frames(np.zeros((1, 5))).rotation[0]
    z = np.asarray(robot.pointing_axis, dtype=float)
    z = z / np.linalg.norm(z)
    down = rotation.T @ np.array([0.0, 0.0, -1.0])  # in the pointing frame
    across = down - (down @ z) * z
    if np.linalg.norm(across) < VERTICAL_TOLERANCE:
        raise RobotDescriptionError(
            robot.pointing_frame,
            "the pointing axis is vertical at the home configuration: "
            "the camera image has no upright",
        )
    y = across / np.linalg.norm(across)
    x = np.cross(y, z)
    return tuple(float(item) for item in np.column_stack([x, y, z]).ravel())
