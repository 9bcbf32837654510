"""Pointing IK for any pan/tilt head: offsets, a camera off the axes, a base.

The head's chain is read once from the robot's reduced Pinocchio model
(``PointingChain.head_geometry``: the fixed placements, the two joint axes,
the pointing frame and axis) and the pointing problem is solved in plain
math (:mod:`.head_formulas`, which the compiled loop compiles too): in
closed form where the pointing axis is square to the tilt axis (TIAGo, PR2,
the paper's arm), by Newton's method warm-started from the previous
solution otherwise; rates and accelerations by implicit differentiation.
Branch: the solution nearest the previous one, the first time the one
nearest the target's azimuth and elevation, with the axis pointing towards
the target. See ``docs/derivations.md`` §12.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..errors import PointingSingularityError
from ..motion import FixedTarget, PlatformState, TargetTrajectory
from ..robot import Robot
from ..robot.chain import PointingChain
from .head_chain_formulas import head_chain
from .head_formulas import head_reference
from .ik import PointingReference

__all__ = ["HeadPointingIK", "head_chain_of"]

_make_reference = PointingReference._make


def head_chain_of(robot: Robot) -> tuple[float, ...]:
    """The robot's head chain (``head_chain_formulas.HEAD_SIZE`` floats)."""
    chain = PointingChain(robot.model, robot.pointing_frame, robot.pointing_axis)
    return head_chain(chain.head_geometry())


class HeadPointingIK:
    """Desired pan and tilt of a real head (closed form or Newton's method).

    Args:
        robot: The robot (its pointing frame and axis).
        target: A target trajectory or a fixed ``(x, y, z)`` [m].

    Attributes:
        chain: The head's chain (``head_formulas``), as the compiled loop
            reads it.
    """

    def __init__(
        self, robot: Robot, target: TargetTrajectory | Sequence[float]
    ) -> None:
        if not hasattr(target, "at"):
            target = FixedTarget(list(target))
        self.target: TargetTrajectory = target
        self.robot = robot
        self.chain = head_chain_of(robot)
        self._last: tuple[float, float] | None = None

    def reset(self) -> None:
        """Forget the branch followed so far (the next solve starts afresh).

        The next solve starts from the target's azimuth and elevation
        (``head_guess``). A run resets it before it integrates and again
        before it samples its rows in time order, so each follows the branch
        from t = 0 and no state carries over from the integrator's order.
        """
        self._last = None

    def _reference(
        self, platform: PlatformState, target: Sequence[float]
    ) -> tuple[float, ...]:
        _, x, y, heading, speed, yaw_rate, acc, yaw_acc, _ = platform
        last = self._last
        out = head_reference(
            self.chain,
            tuple(target),  # type: ignore[arg-type]
            (x, y, heading, speed, yaw_rate, acc, yaw_acc),
            0.0 if last is None else last[0],
            0.0 if last is None else last[1],
            last is not None,
        )
        if out[0]:
            self._last = (out[1], out[2])
        return out

    def solve(self, platform: PlatformState, target: np.ndarray) -> np.ndarray:
        """``(x, y, heading, pan, tilt)`` pointing the axis at a fixed point.

        Raises:
            PointingSingularityError: If no pan and tilt point at it (the
                target on, or too close to, the pan axis).
        """
        point = [float(v) for v in target[:3]]
        out = self._reference(
            platform._replace(speed=0.0, yaw_rate=0.0), point + [0.0] * 6
        )
        if not out[0]:
            raise PointingSingularityError(
                "target_in_world",
                tuple(point),
                "a target the pointing axis can reach (off the pan axis)",
                "no pan and tilt point at it",
            )
        return np.array([platform.x, platform.y, platform.heading, out[1], out[2]])

    def reference(self, platform: PlatformState) -> PointingReference:
        """The desired arm trajectory at the platform's state (any target).

        Out of reach (no pan and tilt point at the target), the reference
        holds the previous pan, asks for the target's elevation and stays
        still; the simulation clamps it and reports the time out of reach.
        """
        return _make_reference(
            self._reference(platform, self.target.at(platform.time))[1:]
        )
