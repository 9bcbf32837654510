"""Configuration layout: our 5 coordinates and Pinocchio's 7-vector.

A configuration is ``q = (x, y, heading, pan, tilt)`` [m, m, rad, rad, rad]
in URDF joint order; ``v`` is its time derivative (Pinocchio's velocity
vector). Pinocchio stores the continuous joints (heading, pan) as
``(cos, sin)`` pairs, so its configuration has 7 numbers.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from .formulas import write_configuration

__all__ = [
    "CONFIGURATION_NAMES",
    "NQ_PINOCCHIO",
    "PLATFORM_JOINTS",
    "Configuration",
    "to_pinocchio",
]

#: Names of the five configuration coordinates, in URDF/Pinocchio joint order.
CONFIGURATION_NAMES = ("x", "y", "heading", "pan", "tilt")
#: Prescribed platform joints of the URDF.
PLATFORM_JOINTS = ("platform_x", "platform_y", "platform_heading")
#: Size of Pinocchio's configuration vector for this robot.
NQ_PINOCCHIO = 7


#: ``(q, out) -> Pinocchio's configuration``: how a robot stores
#: ``(x, y, heading, pan, tilt)`` (``Robot.to_pinocchio``).
Configuration = Callable[[Sequence[float] | np.ndarray, np.ndarray | None], np.ndarray]


def to_pinocchio(
    q: Sequence[float] | np.ndarray, out: np.ndarray | None = None
) -> np.ndarray:
    """Convert ``(x, y, heading, pan, tilt)`` to Pinocchio's configuration.

    Args:
        q: Configuration, 5 numbers.
        out: Optional array of shape (7,) to write into (no allocation).

    Returns:
        ``(x, y, cos heading, sin heading, cos pan, sin pan, tilt)``.
    """
    qp = np.empty(NQ_PINOCCHIO) if out is None else out
    write_configuration(qp, q[0], q[1], q[2], q[3], q[4])
    return qp
