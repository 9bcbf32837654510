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
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..control import ArmRange
from ..errors import ScenarioError
from ..values import ARM_JOINTS, Joints

if TYPE_CHECKING:
    from .parts import LoopParts

__all__ = [
    "BEYOND_STOP",
    "IMPACT_SPEED",
    "RELEASE_TOLERANCE",
    "JointStops",
    "StopEvent",
    "StopRecord",
    "held_accelerations",
    "holding",
    "impact_rates",
    "require_within_stops",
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

#: How far beyond a stop [rad] a path without the stops may go and still
#: be the run with them (the stop never bound).
BEYOND_STOP = 1e-9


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


def _matrix(mass: ArmMass) -> tuple[tuple[float, float], tuple[float, float]]:
    return (mass[0], mass[1]), (mass[1], mass[2])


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
        S3 [rad/s^2, N m]; both joints held: zero accelerations and
        ``lambda = -(tau - h)``.
    """
    m = _matrix(mass)
    force = (  # tau - h = M a_free
        m[0][0] * free[0] + m[0][1] * free[1],
        m[1][0] * free[0] + m[1][1] * free[1],
    )
    if len(locked) == 2:
        return (0.0, 0.0), (-force[0], -force[1])
    (i,) = locked
    j = 1 - i
    acc = [0.0, 0.0]
    acc[j] = force[j] / m[j][j]
    reaction = [0.0, 0.0]
    reaction[i] = m[i][j] * acc[j] - force[i]
    return (acc[0], acc[1]), (reaction[0], reaction[1])


def holding(
    mass: ArmMass, reaction: tuple[float, float], locked: dict[int, float]
) -> dict[int, float]:
    """Each locked joint's ``-side * lambda_i / M_ii`` [rad/s^2] (Eq. S5).

    An upper stop can only push down (``lambda <= 0``), a lower one up; the
    joint is released when this falls below ``-RELEASE_TOLERANCE``: its stop
    would have to pull. Held alone, it is the free acceleration into the
    stop scaled by ``1 - M_ij^2 / (M_ii M_jj)``.
    """
    diagonal = (mass[0], mass[2])
    return {i: -side * reaction[i] / diagonal[i] for i, side in locked.items()}


def impact_rates(
    mass: ArmMass, rates: tuple[float, float], joint: int, locked: dict[int, float]
) -> tuple[float, float]:
    """The rates just after ``joint`` hits its stop (Eq. S4).

    The stop's impulse acts on that joint only (and the platform's drive
    keeps the platform's prescribed rates): the joint's rate goes to zero,
    the other joint's generalized momentum ``(M v)_j`` is continuous, so
    ``dv_j = -M_ji dv_i / M_jj``; a joint already locked stays at rest.
    """
    m = _matrix(mass)
    other = 1 - joint
    out = list(rates)
    change = -rates[joint]
    out[joint] = 0.0
    if other not in locked:
        out[other] = rates[other] - m[other][joint] * change / m[other][other]
    return out[0], out[1]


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


def require_within_stops(parts: LoopParts, angles: np.ndarray) -> None:
    """Refuse a run of a path without stops in which a stop would have bound.

    Args:
        parts: The run's parts (``arm.joint_stops``, the URDF's range).
        angles: ``(pan, tilt)`` rows the path went through [rad], (n, 2).

    Raises:
        ScenarioError: Naming ``simulation.method``, if the stops are on and
            a joint went more than ``BEYOND_STOP`` beyond one.
    """
    sc = parts.scenario
    if not sc.arm.joint_stops:
        return
    stops = JointStops.of(parts.limits)
    for joint, name in enumerate(ARM_JOINTS):
        over = max(
            float(np.max(angles[:, joint] - stops.upper[joint])),
            float(np.max(stops.lower[joint] - angles[:, joint])),
        )
        if over > BEYOND_STOP:
            raise ScenarioError(
                "simulation.method",
                sc.simulation.method,
                "'RK45' here, or arm.joint_stops = false",
                f"RK45-fast does not model the joint stops yet, and the {name} "
                f"went {over:.3g} rad beyond its stop",
            )
