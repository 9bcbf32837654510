"""Targets that stand still or move: position, velocity and acceleration at t.

A target trajectory answers ``at(t) -> TargetState`` with exact derivatives
(no finite differences), so the pointing IK's rates and accelerations carry
the target's motion. Kinds: fixed, constant velocity, circular orbit, and a
C^2 cubic spline through timed waypoints (which a CSV file also gives).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple, Protocol

import numpy as np

from ..errors import InvalidInputError, require_finite
from .curve_formulas import orbit_state, velocity_state
from .piecewise import PiecewiseCubic
from .tables import read_table

__all__ = [
    "ConstantVelocityTarget",
    "FixedTarget",
    "OrbitTarget",
    "TargetState",
    "TargetTrajectory",
    "WaypointTarget",
    "target_from_csv",
]


class TargetState(NamedTuple):
    """Target position and its derivatives in the world frame at one instant.

    Attributes:
        x: Position x [m].
        y: Position y [m].
        z: Position z [m].
        vx: Velocity x [m/s].
        vy: Velocity y [m/s].
        vz: Velocity z [m/s].
        ax: Acceleration x [m/s^2].
        ay: Acceleration y [m/s^2].
        az: Acceleration z [m/s^2].
    """

    x: float
    y: float
    z: float
    vx: float = 0.0
    vy: float = 0.0
    vz: float = 0.0
    ax: float = 0.0
    ay: float = 0.0
    az: float = 0.0


_make = TargetState._make  # the hot path's constructor


class TargetTrajectory(Protocol):
    """Anything that gives the target's state at a time t >= 0 [s]."""

    def at(self, t: float) -> TargetState:
        """The target's state at time t [s]."""
        ...


def _point(name: str, values: Sequence[float], count: int = 3) -> tuple[float, ...]:
    if len(values) != count:
        raise InvalidInputError(name, list(values), f"{count} numbers")
    return tuple(require_finite(f"{name}[{i}]", v) for i, v in enumerate(values))


class FixedTarget:
    """A target that stands still (the paper's).

    Args:
        position: ``(x, y, z)`` in the world [m].
    """

    def __init__(self, position: Sequence[float]) -> None:
        self.position = _point("position", position)
        self._state = TargetState(*self.position)

    def at(self, t: float) -> TargetState:
        """The (constant) state; t is not used."""
        return self._state


class ConstantVelocityTarget:
    """A target moving in a straight line at constant velocity.

    Args:
        position: Position at t = 0 [m].
        velocity: ``(vx, vy, vz)`` [m/s].
    """

    def __init__(self, position: Sequence[float], velocity: Sequence[float]) -> None:
        self.position = _point("position", position)
        self.velocity = _point("velocity", velocity)

    def at(self, t: float) -> TargetState:
        """Position ``p0 + v t``, velocity v, zero acceleration."""
        return _make(velocity_state(self.position, self.velocity, t))


class OrbitTarget:
    """A target on a horizontal circle at constant angular speed.

    Args:
        centre: ``(x, y)`` of the circle's centre [m].
        radius: Circle radius [m], > 0.
        height: z of the circle [m].
        angular_speed: Counter-clockwise angular speed [rad/s].
        phase: Angle of the target at t = 0, from world x [rad].
    """

    def __init__(
        self,
        centre: Sequence[float],
        radius: float,
        height: float,
        angular_speed: float,
        phase: float = 0.0,
    ) -> None:
        self.centre = _point("centre", centre, 2)
        self.radius = require_finite("radius", radius)
        if not self.radius > 0.0:
            raise InvalidInputError("radius", radius, "a radius > 0 m")
        self.height = require_finite("height", height)
        self.angular_speed = require_finite("angular_speed", angular_speed)
        self.phase = require_finite("phase", phase)

    def at(self, t: float) -> TargetState:
        """Position on the circle, its tangential velocity, centripetal acc."""
        return _make(
            orbit_state(
                self.centre,
                self.radius,
                self.height,
                self.angular_speed,
                self.phase,
                t,
            )
        )


class WaypointTarget:
    """A target through timed waypoints, joined by a cubic spline.

    The spline (scipy's ``CubicSpline``, ``bc_type="clamped"``) is C^2
    between the first and the last time, and starts and ends at rest (zero
    velocity); before the first time and after the last the target stays at
    its end points. Its acceleration at the ends is the spline's, not zero,
    so across the first and last times the motion is C^1 only: the desired
    arm accelerations (Eq. 6) jump there, and the computed torque with them.

    Args:
        times: Waypoint times [s], strictly increasing, at least 2.
        points: ``(x, y, z)`` at each time [m].

    Raises:
        InvalidInputError: Naming the first bad time or point.
    """

    def __init__(
        self, times: Sequence[float], points: Sequence[Sequence[float]]
    ) -> None:
        if len(times) < 2 or len(times) != len(points):
            raise InvalidInputError(
                "waypoints",
                f"{len(times)} times, {len(points)} points",
                "at least 2 waypoints, one (x, y, z) per time",
            )
        self.times = [require_finite(f"waypoints[{i}]", t) for i, t in enumerate(times)]
        for i in range(1, len(self.times)):
            if not self.times[i] > self.times[i - 1]:
                raise InvalidInputError(
                    f"waypoints[{i}][0]",
                    self.times[i],
                    f"a time [s] after row {i - 1}'s, {self.times[i - 1]:g} s "
                    "(strictly increasing)",
                )
        xyz = np.array([_point(f"waypoints[{i}]", p) for i, p in enumerate(points)])
        from scipy.interpolate import CubicSpline

        spline = CubicSpline(self.times, xyz, axis=0, bc_type="clamped")
        self._spline = PiecewiseCubic(spline)
        self._first = TargetState(*xyz[0].tolist())
        self._last = TargetState(*xyz[-1].tolist())

    @property
    def spline(self) -> PiecewiseCubic:
        """The cubic through the waypoints (x, y, z components)."""
        return self._spline

    def at(self, t: float) -> TargetState:
        """The spline's value and first two derivatives at t [s]."""
        if t <= self.times[0]:
            return self._first
        if t >= self.times[-1]:
            return self._last
        position, velocity, acceleration = self._spline.evaluate(t)
        return _make(position + velocity + acceleration)


def target_from_csv(path: str | Path) -> WaypointTarget:
    """A target trajectory from a CSV file with columns ``t, x, y, z``.

    Args:
        path: The file (a header line naming the columns, then one row per
            sample; times strictly increasing).

    Returns:
        The spline through the samples.

    Raises:
        InvalidInputError: Naming the file, the row and the column of the
            first bad value.
    """
    table = read_table(path, ("t", "x", "y", "z"), min_rows=2)
    try:
        return WaypointTarget(
            table["t"], list(zip(table["x"], table["y"], table["z"], strict=True))
        )
    except InvalidInputError as exc:  # a time out of order: name the row
        raise InvalidInputError(
            str(path), exc.value, exc.valid, f"{exc.name} (row {_row(exc.name)})"
        ) from None


def _row(name: str) -> str:
    """The CSV row of ``waypoints[k]`` (the header is row 1)."""
    digits = "".join(ch for ch in name if ch.isdigit())
    return str(int(digits) + 2) if digits else "?"
