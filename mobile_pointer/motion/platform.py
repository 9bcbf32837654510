"""Prescribed platform motion: a drive's path coordinates, placed in the world.

A :class:`~.drives.Drive` gives s and the heading; x and y follow without
side slip, integrated once (10-point Gauss between nodes 0.02 s apart) and
read by quintic Hermite interpolation (~1e-13 m). See ``docs/derivations.md``.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from ..errors import InvalidInputError, require_finite
from .curve_formulas import arc_position, hermite_sum, quintic_hermite_basis
from .drives import Drive
from .formulas import motion_in_world

__all__ = ["PlatformState", "PlatformTrajectory"]

_NODE_SPACING = 0.02  # [s] Hermite nodes for x(t), y(t); error ~ 1e-14 m
_GAUSS_NODES, _GAUSS_WEIGHTS = (
    tuple(float(v) for v in array) for array in np.polynomial.legendre.leggauss(10)
)


class PlatformState(NamedTuple):
    """Platform pose and its derivatives at one instant.

    Attributes:
        time: t [s].
        x: World x of the reference point (wheel-axle midpoint) [m].
        y: World y of the reference point [m].
        heading: theta_1, counter-clockwise from world x [rad].
        speed: ds/dt, along the heading [m/s].
        yaw_rate: d(theta_1)/dt [rad/s].
        acceleration: d^2 s/dt^2, along the path [m/s^2].
        yaw_acceleration: d^2(theta_1)/dt^2 [rad/s^2].
        distance: s, path length driven since t = 0 (signed) [m].
    """

    time: float
    x: float
    y: float
    heading: float
    speed: float
    yaw_rate: float
    acceleration: float
    yaw_acceleration: float
    distance: float = 0.0

    @property
    def velocity_in_world(self) -> tuple[float, float]:
        """World-frame velocity ``(dx/dt, dy/dt)`` [m/s]."""
        return motion_in_world(self.heading, self.speed, 0.0, 0.0)[:2]

    @property
    def acceleration_in_world(self) -> tuple[float, float]:
        """World-frame acceleration ``(d2x/dt2, d2y/dt2)`` [m/s^2]."""
        return motion_in_world(
            self.heading, self.speed, self.yaw_rate, self.acceleration
        )[2:]


_make_state = PlatformState._make  # the hot path's constructor (no Python frame)
_INF = math.inf


class PlatformTrajectory:
    """The platform's prescribed motion, at any time t >= 0.

    Args:
        drive: The source of path coordinates, e.g. ``WheelDrive``.
        initial_pose: ``(x, y, heading)`` at t = 0 [m, m, rad].

    Raises:
        InvalidInputError: For a non-finite initial pose.
    """

    def __init__(
        self,
        drive: Drive,
        initial_pose: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        self.drive = drive
        self.initial_pose = tuple(
            require_finite(f"initial_pose[{i}]", v) for i, v in enumerate(initial_pose)
        )
        if len(self.initial_pose) != 3:
            raise InvalidInputError("initial_pose", initial_pose, "(x, y, heading)")
        self._build_position_nodes()

    def state(self, t: float) -> PlatformState:
        """Platform pose, velocity and acceleration at time t.

        Args:
            t: Time [s], finite and >= 0.

        Returns:
            The platform state.

        Raises:
            InvalidInputError: If t is negative or not finite.
        """
        if not 0.0 <= t < _INF:
            raise InvalidInputError("t", t, "a finite time >= 0 s")
        distance, heading, speed, yaw_rate, acc, yaw_acc = self._path(t)
        x, y = self._position(t, heading, speed, yaw_rate)
        return _make_state((t, x, y, heading, speed, yaw_rate, acc, yaw_acc, distance))

    @property
    def position_nodes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The Hermite nodes of x(t) and y(t).

        Returns:
            Node times (n,) [s], then ``(value, first, second derivative)``
            of x and of y at each, shape (n, 3) [m, m/s, m/s^2]. After the
            last node the motion is a line or an arc.
        """
        return (
            np.array(self._node_times),
            np.array(self._node_x),
            np.array(self._node_y),
        )

    def _path(self, t: float) -> tuple[float, float, float, float, float, float]:
        """``(s, heading, speed, yaw_rate, acceleration, yaw_acceleration)``."""
        s, turned, speed, yaw_rate, acc, yaw_acc = self.drive.path(t)
        return s, self.initial_pose[2] + turned, speed, yaw_rate, acc, yaw_acc

    def _world_derivatives(self, t: float) -> tuple[float, float, float, float]:
        _, heading, speed, yaw_rate, acc, _ = self._path(t)
        return motion_in_world(heading, speed, yaw_rate, acc)

    def _build_position_nodes(self) -> None:
        """Integrate x, y to nodes up to the last knot (10-point Gauss)."""
        knots = self.drive.knot_times
        spacing = getattr(self.drive, "node_spacing", _NODE_SPACING)
        nodes = [0.0]
        for t0, t1 in itertools.pairwise(knots):
            count = max(1, math.ceil((t1 - t0) / spacing))
            nodes.extend(t0 + (t1 - t0) * k / count for k in range(1, count + 1))
        self._node_times = nodes
        xs, ys = [self.initial_pose[0]], [self.initial_pose[1]]
        for a, b in itertools.pairwise(nodes):
            half = 0.5 * (b - a)
            dx = dy = 0.0
            for g, w in zip(_GAUSS_NODES, _GAUSS_WEIGHTS, strict=True):
                vx, vy, _, _ = self._world_derivatives(a + half * (1.0 + g))
                dx += w * vx
                dy += w * vy
            xs.append(xs[-1] + half * dx)
            ys.append(ys[-1] + half * dy)
        derivs = [self._world_derivatives(t) for t in nodes]
        self._node_x = [(x, d[0], d[2]) for x, d in zip(xs, derivs, strict=True)]
        self._node_y = [(y, d[1], d[3]) for y, d in zip(ys, derivs, strict=True)]

    def _position(
        self, t: float, heading: float, speed: float, yaw_rate: float
    ) -> tuple[float, float]:
        nodes = self._node_times
        if t >= nodes[-1]:  # constant speeds: straight line or circular arc
            x, y = self._node_x[-1][0], self._node_y[-1][0]
            return arc_position(x, y, t - nodes[-1], heading, speed, yaw_rate)
        k = bisect.bisect_right(nodes, t) - 1
        h = nodes[k + 1] - nodes[k]
        basis = quintic_hermite_basis(h, (t - nodes[k]) / h)
        return (
            hermite_sum(basis, self._node_x[k], self._node_x[k + 1]),
            hermite_sum(basis, self._node_y[k], self._node_y[k + 1]),
        )
