"""The target as an estimator believes it: a target trajectory for the IK.

The pointing IK reads its target through ``target.at(t)`` (position,
velocity, acceleration). :class:`EstimatedTarget` answers with the estimate
the loop last set (at the controller's tick): the IK then points at what the
camera and the estimator believe, not at the truth.
"""

from __future__ import annotations

from collections.abc import Iterable

from ..motion import TargetState

__all__ = ["EstimatedTarget"]


class EstimatedTarget:
    """The estimate of the target at the current tick, as a target trajectory.

    Args:
        feedforward: Whether :meth:`at` gives the estimate's velocity and
            acceleration (False: zero, position-only pointing).

    Attributes:
        state: The last estimate set (nan until one is).
    """

    def __init__(self, feedforward: bool = True) -> None:
        self.feedforward = feedforward
        self.state = TargetState(float("nan"), float("nan"), float("nan"))

    def set(
        self,
        position: Iterable[float],
        velocity: Iterable[float],
        acceleration: Iterable[float],
    ) -> None:
        """The estimate at the tick [m, m/s, m/s²], each of 3 numbers."""
        if not self.feedforward:
            velocity = acceleration = (0.0, 0.0, 0.0)
        self.state = TargetState(
            *(float(v) for v in (*position, *velocity, *acceleration))
        )

    def at(self, t: float) -> TargetState:
        """The estimate last set (whatever ``t``: the tick's) [m, m/s, m/s²]."""
        return self.state
