"""Pointing from a base that rolls, pitches and heaves as well as drives.

The planar IK (:class:`~.ik.PointingIK` for the paper robot,
:class:`~.head_ik.HeadPointingIK` for a real head) takes a level base that
moves in the plane. Seen from the base frame, the base is always at rest at
the origin with heading 0, and the pan axis is the frame's z axis however
the base is tilted; so the planar formulas, fed the target's motion
relative to the base in the base frame (:func:`target_in_base`) and a
platform at rest, give the exact pan and tilt with their rates and
accelerations for any base motion. No formula is written twice: the
relative motion is :func:`.spatial_formulas.relative_motion`, the pointing
:func:`.formulas.pointing_reference` or :func:`.head_formulas.head_reference`.
The derivation: ``docs/derivations.md`` §17.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from ..errors import InvalidInputError, PointingSingularityError
from ..motion import TargetState, TargetTrajectory
from ..motion.base_motion import BaseMotion
from ..robot import PaperRobot, Robot
from .formulas import MIN_HORIZONTAL_DISTANCE, pointing_reference
from .head_formulas import head_reference
from .head_ik import HeadPointingIK
from .ik import PointingIK, PointingReference
from .spatial_formulas import relative_motion

__all__ = ["SpatialPointing", "SpatialPointingIK", "target_in_base"]

_make_reference = PointingReference._make
_make_target = TargetState._make
#: The base frame seen from itself, as the planar formulas' platform
#: ``(x, y, heading, speed, yaw_rate, acceleration, yaw_acceleration)``: at
#: rest at the origin, heading 0.
_AT_REST = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def _floats(values: Sequence[float] | np.ndarray) -> list[float]:
    return [float(v) for v in np.asarray(values, dtype=float).ravel()]


def target_in_base(base: BaseMotion, target: Sequence[float]) -> TargetState:
    """The target's motion relative to the base, in the base frame (exact).

    ``r = R^T (p_t - p)``, ``r' = R^T (v_t - v) - w x r`` and ``r'' = R^T
    (a_t - a) - 2 w x r' - w' x r - w x (w x r)``, with ``w = R^T omega``
    and ``w' = R^T alpha``: the derivatives an observer riding on the base
    measures (``docs/derivations.md`` (D52)-(D54)).

    Args:
        base: The base's pose, twist and its rate (world frame).
        target: The target's state in the world: a
            :class:`~mobile_pointer.motion.TargetState`, or any 9 floats
            ``(x, y, z, vx, vy, vz, ax, ay, az)`` [m, m/s, m/s^2].

    Returns:
        The relative position [m], velocity [m/s] and acceleration [m/s^2],
        all in the base frame, as a ``TargetState``.
    """
    return _make_target(
        relative_motion(
            _floats(base.rotation),
            _floats(base.position),
            _floats(base.velocity),
            _floats(base.angular_velocity),
            _floats(base.acceleration),
            _floats(base.angular_acceleration),
            _floats(target),
        )
    )


class SpatialPointing(Protocol):
    """A pointing IK for a base in full spatial motion (:class:`SpatialPointingIK`).

    The counterpart of :class:`~.ik.Pointing`, with the base's
    :class:`~mobile_pointer.motion.base_motion.BaseMotion` in place of the
    planar platform state.

    Attributes:
        target: The target it points at.
    """

    target: TargetTrajectory

    def reference(self, base: BaseMotion) -> PointingReference:
        """The desired arm trajectory at the base's motion."""
        ...

    def reset(self) -> None:
        """Forget the branch followed so far (before a run, or a resampling)."""
        ...


class SpatialPointingIK:
    """Desired pan and tilt from a rolling, pitching, heaving base.

    Wraps a planar IK and feeds its formulas the target's motion in the base
    frame (:func:`target_in_base`) with the platform at rest there. Pan and
    tilt are joint angles, as the planar IK's: pan about the base's own
    (tilted) pan axis, from the base's x axis.

    Args:
        pointing: The planar IK to extend: a :class:`~.ik.PointingIK` (the
            paper robot's closed form; its target and pivot height are
            used) or a :class:`~.head_ik.HeadPointingIK` (a real head; its
            target and chain). Or a robot, for which the IK the simulation
            uses is built: the closed form on the paper robot, the head's IK
            on any other.
        target: With a robot, the target: a trajectory or a fixed ``(x, y,
            z)`` in the world [m]. With a planar IK, None.

    Attributes:
        target: The target it points at.
        planar: The wrapped planar IK (its own branch state is not used).

    Raises:
        InvalidInputError: If a robot comes without a target or a planar IK
            with one, or a fixed target is not 3 finite numbers.
    """

    def __init__(
        self,
        pointing: PointingIK | HeadPointingIK | Robot,
        target: TargetTrajectory | Sequence[float] | None = None,
    ) -> None:
        planar: PointingIK | HeadPointingIK
        if isinstance(pointing, PointingIK | HeadPointingIK):
            if target is not None:
                raise InvalidInputError(
                    "target", target, "None with a planar IK (its own target is used)"
                )
            planar = pointing
        elif target is None:
            raise InvalidInputError("target", target, "a target, with a robot")
        elif isinstance(pointing, PaperRobot):
            planar = PointingIK(target, pointing.pivot_height)
        else:
            planar = HeadPointingIK(pointing, target)
        self.planar = planar
        self.target: TargetTrajectory = planar.target
        self._last: tuple[float, float] | None = None

    def reset(self) -> None:
        """Forget the branch followed so far (the next solve starts afresh).

        Only a real head has one, kept here as
        :class:`~.head_ik.HeadPointingIK` keeps it: the solution nearest the
        previous one, the first time the one nearest the target's azimuth
        and elevation. The closed form has none.
        """
        self._last = None

    def reference(self, base: BaseMotion) -> PointingReference:
        """The desired arm trajectory at the base's motion.

        Args:
            base: The base's pose, twist and its rate at ``base.time``.

        Returns:
            Desired pan and tilt, their rates and accelerations.

        Raises:
            PointingSingularityError: With the closed form (paper robot), if
                the target lies within ``MIN_HORIZONTAL_DISTANCE`` of the
                pan axis (the base's z axis through the pivot), as
                :meth:`.ik.PointingIK.reference` raises. A real head out of
                reach holds its previous pan, asks for the target's
                elevation and stays still, as
                :meth:`.head_ik.HeadPointingIK.reference` does.
        """
        target = self.target.at(base.time)
        relative = target_in_base(base, target)
        rho, reference = self._solve(relative)
        planar = self.planar
        if rho < MIN_HORIZONTAL_DISTANCE and isinstance(planar, PointingIK):
            pivot = base.position + base.rotation[:, 2] * planar.pivot_height
            raise PointingSingularityError(
                "target_in_world",
                tuple(float(v) for v in target[:3]),
                f"a point at least {MIN_HORIZONTAL_DISTANCE} m off the pan axis "
                f"(the base's z axis through the pivot at ({pivot[0]:.6g}, "
                f"{pivot[1]:.6g}, {pivot[2]:.6g}) m)",
                f"distance {rho:.3g} m from it: pan is undefined",
            )
        return reference

    def reference_in_base(self, relative: TargetState) -> PointingReference:
        """The reference from the target's motion already in the base frame.

        Args:
            relative: The target relative to the base, in the base frame
                (:func:`target_in_base`).

        Returns:
            Desired pan and tilt, their rates and accelerations.

        Raises:
            PointingSingularityError: As :meth:`reference`, naming the
                target in the base frame.
        """
        rho, reference = self._solve(relative)
        planar = self.planar
        if rho < MIN_HORIZONTAL_DISTANCE and isinstance(planar, PointingIK):
            height = planar.pivot_height
            raise PointingSingularityError(
                "target_in_base",
                tuple(float(v) for v in relative[:3]),
                f"a point at least {MIN_HORIZONTAL_DISTANCE} m off the pan axis "
                f"(the base's z axis through the pivot at (0, 0, {height:.6g}) m)",
                f"distance {rho:.3g} m from it: pan is undefined",
            )
        return reference

    def _solve(self, relative: TargetState) -> tuple[float, PointingReference]:
        """``(rho, reference)``; rho is inf for a real head (it never raises)."""
        planar = self.planar
        if isinstance(planar, PointingIK):
            rho, *reference = pointing_reference(
                relative, _AT_REST, planar.pivot_height
            )
            return rho, _make_reference(reference)
        last = self._last
        out = head_reference(
            planar.chain,
            relative,
            _AT_REST,
            0.0 if last is None else last[0],
            0.0 if last is None else last[1],
            last is not None,
        )
        if out[0]:
            self._last = (out[1], out[2])
        return float("inf"), _make_reference(out[1:])
