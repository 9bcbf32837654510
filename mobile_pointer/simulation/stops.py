"""The joints' hard stops: the plant's law at a stop and the run's record.

The URDF's position limits are inelastic stops of the plant
(``docs/derivations.md``, "Joint stops"). With the platform's motion
prescribed, the arm obeys ``M q'' + h = tau + lambda`` (Eq. S1), ``M`` the
2 x 2 arm block of the plant's mass matrix, ``h`` the arm's bias with the
platform's prescribed acceleration in it, and ``lambda`` the stops'
reactions, non-zero only on a joint held at its stop. A held joint i has
``q_i'' = 0``; the free joint j then has ``q_j'' = (tau - h)_j / M_jj``
(Eq. S2) and the reaction is ``lambda_i = M_ij q_j'' - (tau - h)_i`` (Eq.
S3). An impact (Eq. S4) zeroes the joint's rate and keeps the free joint's
generalized momentum ``(M v)_j``. :mod:`.hybrid` integrates the modes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

from ..control import ArmRange
from ..dynamics import stop_formulas as formulas
from ..values import Joints

__all__ = [
    "IMPACT_SPEED",
    "MAX_STOP_EVENTS",
    "RELEASE_TOLERANCE",
    "JointStops",
    "StopChatterError",
    "StopEvent",
    "StopRecord",
    "held_accelerations",
    "holding",
    "impact_rates",
    "stop_record",
]

#: ``(M_pan_pan, M_pan_tilt, M_tilt_tilt)`` of the plant's arm [kg m^2].
ArmMass = tuple[float, float, float]

#: How far below zero [rad/s^2] a held joint's ``holding`` may fall before
#: it is released: far above the rounding of a reaction that is zero (a
#: joint the controller holds exactly at its stop, its reference clamped
#: there), far below any motion (1e-9 rad/s^2 moves a joint 5e-10 rad in 1 s).
RELEASE_TOLERANCE = 1e-9

#: Slowest contact [rad/s] counted as an impact: a slower one (a joint that
#: left its stop by rounding and rests on it again) is held, not counted.
IMPACT_SPEED = 1e-6

#: Most impacts, contacts and releases in one run: more is a joint
#: chattering on its stop (a model or a loop to look at), and the run stops.
MAX_STOP_EVENTS = 10_000


class JointStops(NamedTuple):
    """Each joint's stops [rad] (infinite: no stop, a continuous joint).

    Attributes:
        lower: ``(pan, tilt)`` lower stops.
        upper: ``(pan, tilt)`` upper stops.
    """

    lower: tuple[float, float]
    upper: tuple[float, float]

    @classmethod
    def of(cls, limits: ArmRange) -> JointStops:
        """The stops at the joints' URDF range."""
        return cls(
            (limits.pan_lower, limits.tilt_lower), (limits.pan_upper, limits.tilt_upper)
        )

    def sides(self, joint: int) -> tuple[tuple[float, float], ...]:
        """``(side, position)`` of the joint's finite stops: +1 upper, -1 lower."""
        return tuple(
            (side, limit)
            for side, limit in ((1.0, self.upper[joint]), (-1.0, self.lower[joint]))
            if math.isfinite(limit)
        )


def _sides(locked: dict[int, float]) -> tuple[float, float]:
    """``(pan, tilt)`` modes: 0 free, the side of the stop if held."""
    return locked.get(0, 0.0), locked.get(1, 0.0)


def held_accelerations(
    mass: ArmMass, free: tuple[float, float], locked: dict[int, float]
) -> tuple[tuple[float, float], tuple[float, float]]:
    """The accelerations with the locked joints held, and the reactions.

    Args:
        mass: The arm's mass matrix ``M`` (its three entries).
        free: The accelerations without stops, ``M^-1 (tau - h)``.
        locked: Joint index (0 pan, 1 tilt) -> side of its stop (+1 upper,
            -1 lower).

    Returns:
        ``((pan_acc, tilt_acc), (lambda_pan, lambda_tilt))``: Eq. S2 and Eq.
        S3 [rad/s^2, N m] (``stop_formulas.held_accelerations``).
    """
    pan_acc, tilt_acc, reaction_pan, reaction_tilt = formulas.held_accelerations(
        *mass, *free, *_sides(locked)
    )
    return (pan_acc, tilt_acc), (reaction_pan, reaction_tilt)


def holding(
    mass: ArmMass, reaction: tuple[float, float], locked: dict[int, float]
) -> dict[int, float]:
    """Each locked joint's ``-side * lambda_i / M_ii`` [rad/s^2] (Eq. S5).

    The joint is released when this falls below ``-RELEASE_TOLERANCE``
    (``stop_formulas.holding``).
    """
    diagonal = (mass[0], mass[2])
    return {
        i: formulas.holding(diagonal[i], side, reaction[i])
        for i, side in locked.items()
    }


def impact_rates(
    mass: ArmMass, rates: tuple[float, float], joint: int, locked: dict[int, float]
) -> tuple[float, float]:
    """The rates just after ``joint`` hits its stop (Eq. S4).

    ``stop_formulas.impact_rates``, the other joint held if it is locked.
    """
    return formulas.impact_rates(*mass, *rates, joint, (1 - joint) in locked)


class StopEvent(NamedTuple):
    """A joint reaching or leaving its stop.

    Attributes:
        time: When [s] (located by the integrator's event search).
        joint: 0 pan, 1 tilt.
        kind: ``"impact"``, ``"contact"`` (held at a rate below
            ``IMPACT_SPEED``, or resting on the stop) or ``"release"``.
        speed: ``|rate|`` just before an impact or contact [rad/s] (0 for a
            release).
    """

    time: float
    joint: int
    kind: str
    speed: float


class StopRecord(NamedTuple):
    """What the stops did in a run (``summary.json``'s stop metrics).

    Attributes:
        time_at_stop: Time each joint was held at a stop [s].
        stop_impacts: Impacts on each joint's stops.
        max_impact_speed: Each joint's largest rate at an impact [rad/s]
            (0 without impacts).
        events: Every impact and release, in time order.
    """

    time_at_stop: Joints[float] = Joints(0.0, 0.0)
    stop_impacts: Joints[int] = Joints(0, 0)
    max_impact_speed: Joints[float] = Joints(0.0, 0.0)
    events: tuple[StopEvent, ...] = ()


def stop_record(events: Sequence[StopEvent], time_at_stop: Joints[float]) -> StopRecord:
    """The run's stop metrics from its events and the time each joint was held."""
    impacts = [e for e in events if e.kind == "impact"]
    return StopRecord(
        time_at_stop,
        Joints(*(sum(e.joint == j for e in impacts) for j in (0, 1))),
        Joints(
            *(
                max((e.speed for e in impacts if e.joint == j), default=0.0)
                for j in (0, 1)
            )
        ),
        tuple(events),
    )


class StopChatterError(RuntimeError):
    """More than ``MAX_STOP_EVENTS`` stop events by ``time`` [s]."""

    def __init__(self, time: float) -> None:
        super().__init__(
            f"the joints chatter on their stops: {MAX_STOP_EVENTS} impacts "
            f"and releases by t = {time:.6g} s"
        )
        self.time = time
