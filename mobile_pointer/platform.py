"""Prescribed platform motion in path coordinates (s, heading).

The platform is driven by someone else: we only know its right and left
wheel speeds as functions of time. Differential-drive kinematics turns them
into the path coordinates of Section 3 of the paper,

    speed    = ds/dt          = R_w (omega_r + omega_l) / 2,
    yaw_rate = d(heading)/dt  = R_w (omega_r - omega_l) / b,

with R_w the wheel radius and b the track (distance between the wheels).
The world position follows from dx/dt = speed cos(heading), dy/dt = speed
sin(heading): the platform never slides sideways, so the non-holonomic
constraint holds by construction.

Wheel speeds are given at knots and blended between knots by the quintic
smoothstep 6u^5 - 15u^4 + 10u^3, whose first and second derivatives vanish at
both ends: speeds are C^2, so positions are C^3 and accelerations exist
everywhere. After the last knot the speeds stay constant (a straight line or
a circular arc, which have closed forms).
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .errors import InvalidInputError, require_finite

__all__ = [
    "PlatformState",
    "PlatformTrajectory",
    "WheelSpeedProfile",
    "default_wheel_speed_profile",
]

_NODE_SPACING = 0.02  # [s] Hermite nodes for x(t), y(t); error ~ 1e-14 m
_GAUSS_NODES, _GAUSS_WEIGHTS = (
    tuple(float(v) for v in array) for array in np.polynomial.legendre.leggauss(10)
)


@dataclass(frozen=True)
class PlatformState:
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
    """

    time: float
    x: float
    y: float
    heading: float
    speed: float
    yaw_rate: float
    acceleration: float
    yaw_acceleration: float

    @property
    def velocity_in_world(self) -> tuple[float, float]:
        """World-frame velocity ``(dx/dt, dy/dt)`` [m/s]."""
        c, s = math.cos(self.heading), math.sin(self.heading)
        return self.speed * c, self.speed * s

    @property
    def acceleration_in_world(self) -> tuple[float, float]:
        """World-frame acceleration ``(d2x/dt2, d2y/dt2)`` [m/s^2]."""
        c, s = math.cos(self.heading), math.sin(self.heading)
        centripetal = self.speed * self.yaw_rate
        return (
            self.acceleration * c - centripetal * s,
            self.acceleration * s + centripetal * c,
        )


class WheelSpeedProfile:
    """Right/left wheel angular speeds, smoothly blended between knots.

    Args:
        times: Knot times [s], strictly increasing, the first one 0.
        right: Right-wheel angular speed at each knot [rad/s].
        left: Left-wheel angular speed at each knot [rad/s].

    Raises:
        InvalidInputError: Naming the first bad value.
    """

    def __init__(
        self, times: Sequence[float], right: Sequence[float], left: Sequence[float]
    ) -> None:
        if not (len(times) == len(right) == len(left)) or len(times) < 1:
            raise InvalidInputError(
                "wheel speed knots",
                (len(times), len(right), len(left)),
                "as many right and left speeds as times, at least one",
            )
        self.times = [require_finite(f"times[{i}]", t) for i, t in enumerate(times)]
        self.right = [require_finite(f"right[{i}]", w) for i, w in enumerate(right)]
        self.left = [require_finite(f"left[{i}]", w) for i, w in enumerate(left)]
        if self.times[0] != 0.0:
            raise InvalidInputError(
                "times[0]", self.times[0], "0 (profiles start at t = 0)"
            )
        for i in range(1, len(self.times)):
            if self.times[i] <= self.times[i - 1]:
                raise InvalidInputError(
                    f"times[{i}]",
                    self.times[i],
                    f"> times[{i - 1}] = {self.times[i - 1]}",
                )
        # Angle turned by each wheel up to each knot [rad] (mean speed times
        # duration: the smoothstep averages to 1/2 over a segment).
        self._angle_at_knot = [(0.0, 0.0)]
        for i in range(1, len(self.times)):
            dt = self.times[i] - self.times[i - 1]
            r0, l0 = self._angle_at_knot[-1]
            self._angle_at_knot.append(
                (
                    r0 + 0.5 * dt * (self.right[i - 1] + self.right[i]),
                    l0 + 0.5 * dt * (self.left[i - 1] + self.left[i]),
                )
            )

    @property
    def end_time(self) -> float:
        """Time of the last knot [s]; speeds are constant afterwards."""
        return self.times[-1]

    def evaluate(self, t: float) -> tuple[tuple[float, float], ...]:
        """Wheel angles, speeds and accelerations at time t.

        Args:
            t: Time [s], t >= 0.

        Returns:
            ``((angle_r, angle_l), (speed_r, speed_l), (accel_r, accel_l))`` in
            [rad], [rad/s], [rad/s^2]; angles are zero at t = 0.
        """
        i = bisect.bisect_right(self.times, t) - 1
        if i >= len(self.times) - 1:  # after the last knot: constant speeds
            tau = t - self.times[-1]
            r0, l0 = self._angle_at_knot[-1]
            wr, wl = self.right[-1], self.left[-1]
            return (r0 + wr * tau, l0 + wl * tau), (wr, wl), (0.0, 0.0)
        t0, t1 = self.times[i], self.times[i + 1]
        dt = t1 - t0
        u = (t - t0) / dt
        u2 = u * u
        u3 = u2 * u
        step = u3 * (10.0 + u * (-15.0 + 6.0 * u))  # S(u)
        step_rate = 30.0 * u2 * (1.0 - u) ** 2 / dt  # dS/dt
        step_integral = dt * u3 * u * (2.5 + u * (-3.0 + u))  # int_0^t S dt
        r0, l0 = self._angle_at_knot[i]
        dr = self.right[i + 1] - self.right[i]
        dl = self.left[i + 1] - self.left[i]
        elapsed = t - t0
        return (
            (
                r0 + self.right[i] * elapsed + dr * step_integral,
                l0 + self.left[i] * elapsed + dl * step_integral,
            ),
            (self.right[i] + dr * step, self.left[i] + dl * step),
            (dr * step_rate, dl * step_rate),
        )


def default_wheel_speed_profile() -> WheelSpeedProfile:
    """The default platform path (stands in for the paper's Fig. 4).

    Starts at rest, accelerates straight ahead to 1 m/s (10 rad/s wheels),
    turns left, then right, and drives on straight. The values are wheel
    speeds [rad/s]; with R_w = 0.1 m and b = 0.3 m the turns have a 1 m
    radius at 1 m/s. Its peak accelerations are printed by
    ``examples/kinematics_demo.py`` and listed in the README.
    """
    return WheelSpeedProfile(
        times=[0.0, 2.0, 3.0, 4.0, 5.5, 6.5, 8.0, 9.0],
        right=[0.0, 10.0, 10.0, 11.5, 11.5, 8.5, 8.5, 10.0],
        left=[0.0, 10.0, 10.0, 8.5, 8.5, 11.5, 11.5, 10.0],
    )


class PlatformTrajectory:
    """The platform's prescribed motion, at any time t >= 0.

    Args:
        profile: Wheel-speed profile.
        wheel_radius: R_w [m] (read it from the URDF: ``robot.parameters``).
        track: b, distance between the wheel centres [m].
        initial_pose: ``(x, y, heading)`` at t = 0 [m, m, rad].

    Raises:
        InvalidInputError: For a non-positive radius or track, or a non-finite
            initial pose.
    """

    def __init__(
        self,
        profile: WheelSpeedProfile,
        wheel_radius: float,
        track: float,
        initial_pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> None:
        for name, value in (("wheel_radius", wheel_radius), ("track", track)):
            if not require_finite(name, value) > 0.0:
                raise InvalidInputError(name, value, "a length > 0 m")
        self.profile = profile
        self.wheel_radius = float(wheel_radius)
        self.track = float(track)
        self.initial_pose = tuple(
            require_finite(f"initial_pose[{i}]", v) for i, v in enumerate(initial_pose)
        )
        if len(self.initial_pose) != 3:
            raise InvalidInputError("initial_pose", initial_pose, "(x, y, heading)")
        self._build_position_nodes()

    def path_coordinates(self, t: float) -> tuple[float, ...]:
        """Path coordinates and their derivatives (Eq. 7's q_plat and heading).

        Args:
            t: Time [s], t >= 0.

        Returns:
            ``(s, heading, speed, yaw_rate, acceleration, yaw_acceleration)``.
        """
        (ar, al), (wr, wl), (dwr, dwl) = self.profile.evaluate(t)
        half_r = 0.5 * self.wheel_radius
        ratio = self.wheel_radius / self.track
        return (
            half_r * (ar + al),
            self.initial_pose[2] + ratio * (ar - al),
            half_r * (wr + wl),
            ratio * (wr - wl),
            half_r * (dwr + dwl),
            ratio * (dwr - dwl),
        )

    def state(self, t: float) -> PlatformState:
        """Platform pose, velocity and acceleration at time t.

        Args:
            t: Time [s], finite and >= 0.

        Returns:
            The platform state.

        Raises:
            InvalidInputError: If t is negative or not finite.
        """
        t = require_finite("t", t)
        if t < 0.0:
            raise InvalidInputError("t", t, "a time >= 0 s")
        _, heading, speed, yaw_rate, acc, yaw_acc = self.path_coordinates(t)
        x, y = self._position(t, heading, speed, yaw_rate)
        return PlatformState(t, x, y, heading, speed, yaw_rate, acc, yaw_acc)

    def _world_derivatives(self, t: float) -> tuple[float, ...]:
        _, heading, speed, yaw_rate, acc, _ = self.path_coordinates(t)
        c, s = math.cos(heading), math.sin(heading)
        return (
            speed * c,
            speed * s,
            acc * c - speed * yaw_rate * s,
            acc * s + speed * yaw_rate * c,
        )

    def _build_position_nodes(self) -> None:
        """Integrate x, y to nodes up to the last knot (10-point Gauss)."""
        knots = self.profile.times
        nodes = [0.0]
        for t0, t1 in itertools.pairwise(knots):
            count = max(1, math.ceil((t1 - t0) / _NODE_SPACING))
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
            tau = t - nodes[-1]
            half_turn = 0.5 * yaw_rate * tau
            chord = (
                speed * tau * (math.sin(half_turn) / half_turn if half_turn else 1.0)
            )
            mid = heading - half_turn  # heading halfway along the arc
            return (
                self._node_x[-1][0] + chord * math.cos(mid),
                self._node_y[-1][0] + chord * math.sin(mid),
            )
        k = bisect.bisect_right(nodes, t) - 1
        h = nodes[k + 1] - nodes[k]
        u = (t - nodes[k]) / h
        return (
            _quintic_hermite(self._node_x[k], self._node_x[k + 1], h, u),
            _quintic_hermite(self._node_y[k], self._node_y[k + 1], h, u),
        )


def _quintic_hermite(p0: tuple, p1: tuple, h: float, u: float) -> float:
    """Quintic Hermite interpolation of (value, rate, acceleration) pairs."""
    f0, d0, a0 = p0
    f1, d1, a1 = p1
    d0, d1, a0, a1 = d0 * h, d1 * h, a0 * h * h, a1 * h * h
    u2 = u * u
    u3 = u2 * u
    h0 = 1.0 - u3 * (10.0 - 15.0 * u + 6.0 * u2)
    h1 = u * (1.0 - u2 * (6.0 - 8.0 * u + 3.0 * u2))
    h2 = 0.5 * u2 * (1.0 - u * (3.0 - 3.0 * u + u2))
    h3 = 1.0 - h0
    h4 = u3 * (-4.0 + 7.0 * u - 3.0 * u2)
    h5 = 0.5 * u3 * (1.0 - 2.0 * u + u2)
    return f0 * h0 + d0 * h1 + a0 * h2 + f1 * h3 + d1 * h4 + a1 * h5
