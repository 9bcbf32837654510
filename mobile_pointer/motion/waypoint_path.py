"""A platform route through (x, y) waypoints, with a speed profile.

The path is a parametric C^2 cubic spline through every waypoint (scipy's
``CubicSpline`` on the chord length, natural ends), so its curvature is
continuous; the heading is the path's tangent, so the platform never slides
sideways. The speed starts and ends at rest and follows smoothstep ramps
(speed C^2) to one cruise speed, the largest that respects the top speed,
the acceleration limit and, at the sharpest bend, the lateral acceleration
limit. See ``docs/derivations.md``.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Sequence

import numpy as np

from ..errors import InvalidInputError, require_positive
from .drives import PathPoint
from .formulas import ramp_profile, tangent_path
from .piecewise import PiecewiseCubic

__all__ = ["SpeedLimits", "WaypointDrive"]

_SAMPLES_PER_SEGMENT = 256  # arc-length table: u(s) slopes good to ~1e-10
_GAUSS = np.polynomial.legendre.leggauss(8)


class SpeedLimits:
    """Limits the speed profile respects.

    Args:
        top_speed: Largest speed [m/s].
        acceleration: Largest acceleration along the path [m/s^2].
        lateral_acceleration: Largest centripetal acceleration [m/s^2].
    """

    def __init__(
        self,
        top_speed: float = 1.0,
        acceleration: float = 0.5,
        lateral_acceleration: float = 0.5,
    ) -> None:
        self.top_speed = require_positive("top_speed", top_speed, "a speed")
        self.acceleration = require_positive("acceleration", acceleration, "a value")
        self.lateral_acceleration = require_positive(
            "lateral_acceleration", lateral_acceleration, "a value"
        )


class WaypointDrive:
    """Drive through waypoints at a limited speed, from rest to rest.

    Args:
        waypoints: ``(x, y)`` points [m], at least 2, consecutive ones apart.
        limits: Speed, acceleration and lateral acceleration limits.

    Attributes:
        start_pose: ``(x, y, heading)`` at t = 0 (the first waypoint, the
            path's tangent there).
        cruise_speed: The speed between the ramps [m/s].
        ramp_time: Duration of each smoothstep ramp [s].
        length: Path length [m].
        end_time: When the platform stops at the last waypoint [s].
        waypoint_distances: Path length at each waypoint [m].
    """

    def __init__(
        self, waypoints: Sequence[Sequence[float]], limits: SpeedLimits | None = None
    ) -> None:
        from scipy.interpolate import CubicHermiteSpline, CubicSpline

        limits = limits or SpeedLimits()
        points = np.asarray(waypoints, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or len(points) < 2:
            raise InvalidInputError(
                "waypoints", waypoints, "at least 2 points (x, y) in m"
            )
        if not np.all(np.isfinite(points)):
            raise InvalidInputError("waypoints", waypoints, "finite coordinates")
        chords = np.hypot(*np.diff(points, axis=0).T)
        if np.any(chords < 1e-3):
            k = int(np.argmax(chords < 1e-3)) + 1
            raise InvalidInputError(
                f"waypoints[{k}]",
                points[k].tolist(),
                "a point 1 mm or more from the one before",
            )
        knots_u = np.concatenate([[0.0], np.cumsum(chords)])
        self._curve = PiecewiseCubic(
            CubicSpline(knots_u, points, axis=0, bc_type="natural")
        )
        # Arc length s(u) by Gauss quadrature on a fine grid; u(s) by cubic
        # Hermite with du/ds = 1 / |r'(u)| (exact at the nodes).
        grid = np.concatenate(
            [
                np.linspace(a, b, _SAMPLES_PER_SEGMENT, endpoint=False)
                for a, b in itertools.pairwise(knots_u)
            ]
            + [[knots_u[-1]]]
        )
        speed_u = np.array([self._tangent_norm(u) for u in grid])
        lengths = [0.0]
        for a, b in itertools.pairwise(grid):
            half = 0.5 * (b - a)
            nodes = a + half * (1.0 + _GAUSS[0])
            lengths.append(
                lengths[-1]
                + half
                * sum(
                    w * self._tangent_norm(u)
                    for u, w in zip(nodes, _GAUSS[1], strict=True)
                )
            )
        s_grid = np.array(lengths)
        self._u_of_s = PiecewiseCubic(CubicHermiteSpline(s_grid, grid, 1.0 / speed_u))
        self.length = float(s_grid[-1])
        self.waypoint_distances = [
            float(s_grid[k * _SAMPLES_PER_SEGMENT]) for k in range(len(points))
        ]
        curvature = max(abs(self._curvature(u)) for u in grid)
        cruise = limits.top_speed
        if curvature > 0.0:
            cruise = min(cruise, math.sqrt(limits.lateral_acceleration / curvature))
        # Each ramp takes T = 15 v / (8 a) (peak of S' is 15/8) and covers v T / 2.
        cruise = min(cruise, math.sqrt(8.0 * limits.acceleration * self.length / 15.0))
        self.cruise_speed = cruise
        self.ramp_time = 15.0 * cruise / (8.0 * limits.acceleration)
        self._cruise_time = (self.length - cruise * self.ramp_time) / cruise
        self.end_time = 2.0 * self.ramp_time + self._cruise_time
        x0, y0 = points[0]
        _, (dx, dy), _ = self._curve.evaluate(0.0)
        self._heading0 = math.atan2(dy, dx)
        self.start_pose = (float(x0), float(y0), self._heading0)
        # Unwrapped tangent angle on the grid, to keep the heading continuous.
        angles = [math.atan2(*reversed(self._curve.evaluate(u)[1])) for u in grid]
        self._grid_u = grid.tolist()
        self._grid_angle = np.unwrap(angles).tolist()
        times = [self.time_at(s) for s in self.waypoint_distances]
        self.knot_times = sorted(
            {0.0, self.ramp_time, self.end_time - self.ramp_time, self.end_time, *times}
        )

    @property
    def curve(self) -> PiecewiseCubic:
        """The path ``(x, y)`` as a cubic in the chord-length parameter u."""
        return self._curve

    @property
    def arc_parameter(self) -> PiecewiseCubic:
        """u(s): the curve's parameter at path length s (cubic Hermite)."""
        return self._u_of_s

    @property
    def tangent_angles(self) -> tuple[list[float], list[float]]:
        """The u grid and the unwrapped tangent angle on it [rad]."""
        return list(self._grid_u), list(self._grid_angle)

    @property
    def cruise_time(self) -> float:
        """Time at cruise speed, between the ramps [s]."""
        return self._cruise_time

    def _tangent_norm(self, u: float) -> float:
        _, (dx, dy), _ = self._curve.evaluate(u)
        return math.hypot(dx, dy)

    def _curvature(self, u: float) -> float:
        """Kappa at u [1/m] (the yaw rate at unit speed)."""
        _, first, second = self._curve.evaluate(u)
        third = self._curve.third(u)
        return tangent_path(0.0, first, second, third, 0.0, 0.0, 1.0, 0.0)[3]

    def _profile(self, t: float) -> tuple[float, float, float]:
        """s, ds/dt, d2s/dt2 of the speed profile at t."""
        return ramp_profile(
            t,
            self.cruise_speed,
            self.ramp_time,
            self._cruise_time,
            self.end_time,
            self.length,
        )

    def time_at(self, s: float) -> float:
        """When the platform has driven s [m] along the path (bisection)."""
        low, high = 0.0, self.end_time
        for _ in range(80):
            middle = 0.5 * (low + high)
            if self._profile(middle)[0] < s:
                low = middle
            else:
                high = middle
        return 0.5 * (low + high)

    def path(self, t: float) -> PathPoint:
        """Path coordinates; heading change from the first waypoint's tangent."""
        s, speed, acc = self._profile(t)
        (u,), _, _ = self._u_of_s.evaluate(s)
        _, first, second = self._curve.evaluate(u)
        k = min(max(bisect.bisect_right(self._grid_u, u) - 1, 0), len(self._grid_u) - 1)
        return tangent_path(
            s,
            first,
            second,
            self._curve.third(u),
            self._grid_angle[k],
            self._heading0,
            speed,
            acc,
        )
