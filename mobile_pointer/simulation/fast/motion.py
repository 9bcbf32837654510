"""The platform's and the target's motion, compiled (numba).

Each function evaluates the same formulas as the Python class it mirrors,
from the coefficients :mod:`.tables` copied out of it: the three drives'
path coordinates (``WheelDrive.path``, ``WaypointDrive.path``,
``RecordedDrive.path``), the x, y Hermite nodes and the line or arc after
them (``PlatformTrajectory.state``), and the targets (``motion.targets``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .tables import FIXED, ORBIT, RECORDED, VELOCITY, WAYPOINTS

__all__ = ["cubic", "platform_state", "target_state"]


@njit(cache=True)
def cubic(breaks, coefficients, u, j):
    """``PiecewiseCubic.evaluate`` of component j: value, first, second, third."""
    u = min(max(u, breaks[0]), breaks[-1])
    segments = coefficients.shape[0]
    i = min(np.searchsorted(breaks, u, side="right") - 1, segments - 1)
    h = u - breaks[i]
    c3, c2, c1, c0 = (
        coefficients[i, 0, j],
        coefficients[i, 1, j],
        coefficients[i, 2, j],
        coefficients[i, 3, j],
    )
    return (
        ((c3 * h + c2) * h + c1) * h + c0,
        (3.0 * c3 * h + 2.0 * c2) * h + c1,
        6.0 * c3 * h + 2.0 * c2,
        6.0 * c3,
    )


@njit(cache=True)
def _wheel_path(t, p):
    """``WheelDrive.path`` from the wheel-speed knots."""
    times = p.knot_times
    n = times.shape[0]
    i = np.searchsorted(times, t, side="right") - 1
    if i >= n - 1:  # after the last knot: constant speeds
        tau = t - times[n - 1]
        wr, wl = p.right[n - 1], p.left[n - 1]
        ar = p.angles[n - 1, 0] + wr * tau
        al = p.angles[n - 1, 1] + wl * tau
        dwr = dwl = 0.0
    else:
        t0 = times[i]
        dt = times[i + 1] - t0
        u = (t - t0) / dt
        u2 = u * u
        u3 = u2 * u
        step = u3 * (10.0 + u * (-15.0 + 6.0 * u))
        step_rate = 30.0 * u2 * (1.0 - u) ** 2 / dt
        step_integral = dt * u3 * u * (2.5 + u * (-3.0 + u))
        dr = p.right[i + 1] - p.right[i]
        dl = p.left[i + 1] - p.left[i]
        elapsed = t - t0
        ar = p.angles[i, 0] + p.right[i] * elapsed + dr * step_integral
        al = p.angles[i, 1] + p.left[i] * elapsed + dl * step_integral
        wr = p.right[i] + dr * step
        wl = p.left[i] + dl * step
        dwr, dwl = dr * step_rate, dl * step_rate
    half_r, ratio = p.half_radius, p.ratio
    return (
        half_r * (ar + al),
        ratio * (ar - al),
        half_r * (wr + wl),
        ratio * (wr - wl),
        half_r * (dwr + dwl),
        ratio * (dwr - dwl),
    )


@njit(cache=True)
def _smoothstep(u):
    u2 = u * u
    u3 = u2 * u
    return (
        u3 * (10.0 + u * (-15.0 + 6.0 * u)),
        u3 * u * (2.5 + u * (-3.0 + u)),
        30.0 * u2 * (1.0 - u) ** 2,
    )


@njit(cache=True)
def _waypoint_path(t, p):
    """``WaypointDrive.path``: the speed profile, u(s), the curve's tangent."""
    v, ramp, cruise_time, end_time, length, heading0 = p.scalars[:6]
    if t <= 0.0:
        s, speed, acc = 0.0, 0.0, 0.0
    elif t >= end_time:
        s, speed, acc = length, 0.0, 0.0
    elif t < ramp:
        step, integral, rate = _smoothstep(t / ramp)
        s, speed, acc = v * ramp * integral, v * step, v * rate / ramp
    elif t <= ramp + cruise_time:
        s, speed, acc = 0.5 * v * ramp + v * (t - ramp), v, 0.0
    else:
        step, integral, rate = _smoothstep((end_time - t) / ramp)
        s, speed, acc = length - v * ramp * integral, v * step, -v * rate / ramp
    u = cubic(p.spline1_breaks, p.spline1, s, 0)[0]
    _, dx, ddx, dddx = cubic(p.spline0_breaks, p.spline0, u, 0)
    _, dy, ddy, dddy = cubic(p.spline0_breaks, p.spline0, u, 1)
    grid = p.grid_u
    k = min(max(np.searchsorted(grid, u, side="right") - 1, 0), grid.shape[0] - 1)
    angle = math.atan2(dy, dx)
    angle += math.tau * np.rint((p.grid_angle[k] - angle) / math.tau)
    g2 = dx * dx + dy * dy
    g = math.sqrt(g2)
    cross = dx * ddy - dy * ddx
    kappa = cross / (g2 * g)
    dcross = dx * dddy - dy * dddx
    dkappa_du = (dcross * g2 - 3.0 * cross * (dx * ddx + dy * ddy)) / (g2 * g2 * g)
    dkappa_ds = dkappa_du / g
    return (
        s,
        angle - heading0,
        speed,
        kappa * speed,
        acc,
        dkappa_ds * speed * speed + kappa * acc,
    )


@njit(cache=True)
def _recorded_path(t, p):
    """``RecordedDrive.path``: the smoothed track, constant speeds after it."""
    end_time, heading0 = p.scalars[3], p.scalars[5]
    if t > end_time:
        e = p.end_point
        tau = t - end_time
        return e[0] + e[2] * tau, e[1] + e[3] * tau, e[2], e[3], 0.0, 0.0
    _, vx, ax, _ = cubic(p.spline0_breaks, p.spline0, t, 0)
    _, vy, ay, _ = cubic(p.spline1_breaks, p.spline1, t, 0)
    heading, yaw_rate, yaw_acc, _ = cubic(p.spline2_breaks, p.spline2, t, 0)
    c, s = math.cos(heading), math.sin(heading)
    lateral = -vx * s + vy * c
    distance = cubic(p.spline3_breaks, p.spline3, t, 0)[0]
    return (
        distance,
        heading - heading0,
        vx * c + vy * s,
        yaw_rate,
        ax * c + ay * s + yaw_rate * lateral,
        yaw_acc,
    )


@njit(cache=True)
def platform_state(t, p):
    """``PlatformTrajectory.state`` (without s).

    Returns:
        ``(x, y, heading, speed, yaw_rate, acceleration, yaw_acceleration)``.
    """
    if p.kind == WAYPOINTS:
        _, turned, speed, yaw_rate, acc, yaw_acc = _waypoint_path(t, p)
    elif p.kind == RECORDED:
        _, turned, speed, yaw_rate, acc, yaw_acc = _recorded_path(t, p)
    else:
        _, turned, speed, yaw_rate, acc, yaw_acc = _wheel_path(t, p)
    heading = p.heading0 + turned
    x, y = _position(t, p, heading, speed, yaw_rate)
    return x, y, heading, speed, yaw_rate, acc, yaw_acc


@njit(cache=True)
def _position(t, p, heading, speed, yaw_rate):
    nodes = p.node_times
    m = nodes.shape[0]
    if t >= nodes[m - 1]:  # a straight line or a circular arc
        tau = t - nodes[m - 1]
        half_turn = 0.5 * yaw_rate * tau
        chord = speed * tau * (math.sin(half_turn) / half_turn if half_turn else 1.0)
        mid = heading - half_turn
        return (
            p.node_x[m - 1, 0] + chord * math.cos(mid),
            p.node_y[m - 1, 0] + chord * math.sin(mid),
        )
    k = np.searchsorted(nodes, t, side="right") - 1
    h = nodes[k + 1] - nodes[k]
    u = (t - nodes[k]) / h
    u2 = u * u
    u3 = u2 * u
    h0 = 1.0 - u3 * (10.0 - 15.0 * u + 6.0 * u2)
    b1 = h * u * (1.0 - u2 * (6.0 - 8.0 * u + 3.0 * u2))
    b2 = h * h * 0.5 * u2 * (1.0 - u * (3.0 - 3.0 * u + u2))
    b3 = 1.0 - h0
    b4 = h * u3 * (-4.0 + 7.0 * u - 3.0 * u2)
    b5 = h * h * 0.5 * u3 * (1.0 - 2.0 * u + u2)
    nx, ny = p.node_x, p.node_y
    x = (
        h0 * nx[k, 0]
        + b1 * nx[k, 1]
        + b2 * nx[k, 2]
        + b3 * nx[k + 1, 0]
        + b4 * nx[k + 1, 1]
        + b5 * nx[k + 1, 2]
    )
    y = (
        h0 * ny[k, 0]
        + b1 * ny[k, 1]
        + b2 * ny[k, 2]
        + b3 * ny[k + 1, 0]
        + b4 * ny[k + 1, 1]
        + b5 * ny[k + 1, 2]
    )
    return x, y


@njit(cache=True)
def target_state(t, g, out):
    """The target's position, velocity, acceleration at t into ``out[0:9]``."""
    v = g.values
    out[:] = 0.0
    if g.kind == FIXED:
        out[0], out[1], out[2] = v[0], v[1], v[2]
    elif g.kind == VELOCITY:
        for j in range(3):
            out[j] = v[j] + v[3 + j] * t
            out[3 + j] = v[3 + j]
    elif g.kind == ORBIT:
        r, w = v[2], v[4]
        angle = v[5] + w * t
        c, s = math.cos(angle), math.sin(angle)
        out[0], out[1], out[2] = v[0] + r * c, v[1] + r * s, v[3]
        out[3], out[4] = -r * w * s, r * w * c
        out[6], out[7] = -r * w * w * c, -r * w * w * s
    else:  # a clamped cubic spline, at rest beyond its ends
        breaks = g.breaks
        if t <= breaks[0]:
            out[0], out[1], out[2] = v[0], v[1], v[2]
        elif t >= breaks[-1]:
            out[0], out[1], out[2] = v[3], v[4], v[5]
        else:
            segments = g.coefficients.shape[0]
            i = min(np.searchsorted(breaks, t, side="right") - 1, segments - 1)
            h = t - breaks[i]
            c = g.coefficients[i]
            for j in range(3):
                out[j] = ((c[0, j] * h + c[1, j]) * h + c[2, j]) * h + c[3, j]
                out[3 + j] = (3.0 * c[0, j] * h + 2.0 * c[1, j]) * h + c[2, j]
                out[6 + j] = 6.0 * c[0, j] * h + 2.0 * c[1, j]
