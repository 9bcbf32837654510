"""The robot layer's one formula: ``(x, y, heading, pan, tilt)`` as Pinocchio's q.

:func:`~mobile_pointer.robot.configuration.to_pinocchio` calls it and the
compiled loop (``simulation.fast``) compiles the same function with numba.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["write_configuration"]


def write_configuration(
    out: Any, x: float, y: float, heading: float, pan: float, tilt: float
) -> None:
    """Write the paper's layout of Pinocchio's configuration into ``out``.

    The continuous heading and pan joints are ``(cos, sin)`` pairs, so ``out``
    holds ``(x, y, cos heading, sin heading, cos pan, sin pan, tilt)``; a
    real head's pan with limits is one angle, ``out`` then 6 floats ``(x, y,
    cos heading, sin heading, pan, tilt)``.

    Args:
        out: An array of 7 floats, or 6 (written in place).
        x: World x [m].
        y: World y [m].
        heading: Platform heading [rad].
        pan: Pan [rad].
        tilt: Tilt [rad].
    """
    out[0] = x
    out[1] = y
    out[2] = math.cos(heading)
    out[3] = math.sin(heading)
    if len(out) == 6:
        out[4] = pan
        out[5] = tilt
        return
    out[4] = math.cos(pan)
    out[5] = math.sin(pan)
    out[6] = tilt
