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


@njit(cache=True, inline="always")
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


@njit(cache=True, inline="always")
def _wheel_path(t, p):
    """``WheelDrive.path`` from the wheel-speed knots."""
    # Every field taken out of the table here, before any branch: numba
    # compiles a field read after a branch into a copy of the whole table
    # (about 0.3 us, a hundred times the arithmetic).
    times, right, left, angles = p.knot_times, p.right, p.left, p.angles
    half_r, ratio = p.half_radius, p.ratio
    n = times.shape[0]
    i = np.searchsorted(times, t, side="right") - 1
    if i >= n - 1:  # after the last knot: constant speeds
        tau = t - times[n - 1]
        wr, wl = right[n - 1], left[n - 1]
        ar = angles[n - 1, 0] + wr * tau
        al = angles[n - 1, 1] + wl * tau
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
        dr = right[i + 1] - right[i]
        dl = left[i + 1] - left[i]
        elapsed = t - t0
        ar = angles[i, 0] + right[i] * elapsed + dr * step_integral
        al = angles[i, 1] + left[i] * elapsed + dl * step_integral
        wr = right[i] + dr * step
        wl = left[i] + dl * step
        dwr, dwl = dr * step_rate, dl * step_rate
    return (
        half_r * (ar + al),
        ratio * (ar - al),
        half_r * (wr + wl),
        ratio * (wr - wl),
        half_r * (dwr + dwl),
        ratio * (dwr - dwl),
    )


@njit(cache=True, inline="always")
def _smoothstep(u):
    u2 = u * u
    u3 = u2 * u
    return (
        u3 * (10.0 + u * (-15.0 + 6.0 * u)),
        u3 * u * (2.5 + u * (-3.0 + u)),
        30.0 * u2 * (1.0 - u) ** 2,
    )


@njit(cache=True, inline="always")
def _waypoint_path(t, p):
    """``WaypointDrive.path``: the speed profile, u(s), the curve's tangent."""
    scalars, grid, grid_angle = p.scalars, p.grid_u, p.grid_angle
    curve_breaks, curve, arc_breaks, arc = (
        p.spline0_breaks,
        p.spline0,
        p.spline1_breaks,
        p.spline1,
    )
    v, ramp, cruise_time, end_time = scalars[0], scalars[1], scalars[2], scalars[3]
    length, heading0 = scalars[4], scalars[5]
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
    u = cubic(arc_breaks, arc, s, 0)[0]
    _, dx, ddx, dddx = cubic(curve_breaks, curve, u, 0)
    _, dy, ddy, dddy = cubic(curve_breaks, curve, u, 1)
    k = min(max(np.searchsorted(grid, u, side="right") - 1, 0), grid.shape[0] - 1)
    angle = math.atan2(dy, dx)
    angle += math.tau * np.rint((grid_angle[k] - angle) / math.tau)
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


@njit(cache=True, inline="always")
def _recorded_path(t, p):
    """``RecordedDrive.path``: the smoothed track, constant speeds after it."""
    scalars, e = p.scalars, p.end_point
    xb, xs, yb, ys = p.spline0_breaks, p.spline0, p.spline1_breaks, p.spline1
    hb, hs, db, ds = p.spline2_breaks, p.spline2, p.spline3_breaks, p.spline3
    end_time, heading0 = scalars[3], scalars[5]
    if t > end_time:
        tau = t - end_time
        return e[0] + e[2] * tau, e[1] + e[3] * tau, e[2], e[3], 0.0, 0.0
    _, vx, ax, _ = cubic(xb, xs, t, 0)
    _, vy, ay, _ = cubic(yb, ys, t, 0)
    heading, yaw_rate, yaw_acc, _ = cubic(hb, hs, t, 0)
    c, s = math.cos(heading), math.sin(heading)
    lateral = -vx * s + vy * c
    distance = cubic(db, ds, t, 0)[0]
    return (
        distance,
        heading - heading0,
        vx * c + vy * s,
        yaw_rate,
        ax * c + ay * s + yaw_rate * lateral,
        yaw_acc,
    )


@njit(cache=True, inline="always")
def platform_state(t, p):
    """``PlatformTrajectory.state`` (without s).

    Returns:
        ``(x, y, heading, speed, yaw_rate, acceleration, yaw_acceleration)``.
    """
    kind, heading0 = p.kind, p.heading0  # before any branch (see _wheel_path)
    if kind == WAYPOINTS:
        _, turned, speed, yaw_rate, acc, yaw_acc = _waypoint_path(t, p)
    elif kind == RECORDED:
        _, turned, speed, yaw_rate, acc, yaw_acc = _recorded_path(t, p)
    else:
        _, turned, speed, yaw_rate, acc, yaw_acc = _wheel_path(t, p)
    heading = heading0 + turned
    x, y = _position(t, p, heading, speed, yaw_rate)
    return x, y, heading, speed, yaw_rate, acc, yaw_acc


@njit(cache=True, inline="always")
def _position(t, p, heading, speed, yaw_rate):
    nodes, nx, ny = p.node_times, p.node_x, p.node_y
    m = nodes.shape[0]
    if t >= nodes[m - 1]:  # a straight line or a circular arc
        tau = t - nodes[m - 1]
        half_turn = 0.5 * yaw_rate * tau
        chord = speed * tau * (math.sin(half_turn) / half_turn if half_turn else 1.0)
        mid = heading - half_turn
        return (
            nx[m - 1, 0] + chord * math.cos(mid),
            ny[m - 1, 0] + chord * math.sin(mid),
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
    return (
        _hermite(nx, k, h0, b1, b2, b3, b4, b5),
        _hermite(ny, k, h0, b1, b2, b3, b4, b5),
    )


@njit(cache=True, inline="always")
def _hermite(nodes, k, b0, b1, b2, b3, b4, b5):
    """The quintic Hermite sum of one coordinate on interval k."""
    return (
        b0 * nodes[k, 0]
        + b1 * nodes[k, 1]
        + b2 * nodes[k, 2]
        + b3 * nodes[k + 1, 0]
        + b4 * nodes[k + 1, 1]
        + b5 * nodes[k + 1, 2]
    )


@njit(cache=True, inline="always")
def target_state(t, g, out):
    """The target's position, velocity, acceleration at t into ``out[0:9]``."""
    kind, v, breaks, coefficients = g.kind, g.values, g.breaks, g.coefficients
    out[:] = 0.0
    if kind == FIXED:
        out[0], out[1], out[2] = v[0], v[1], v[2]
    elif kind == VELOCITY:
        for j in range(3):
            out[j] = v[j] + v[3 + j] * t
            out[3 + j] = v[3 + j]
    elif kind == ORBIT:
        r, w = v[2], v[4]
        angle = v[5] + w * t
        c, s = math.cos(angle), math.sin(angle)
        out[0], out[1], out[2] = v[0] + r * c, v[1] + r * s, v[3]
        out[3], out[4] = -r * w * s, r * w * c
        out[6], out[7] = -r * w * w * c, -r * w * w * s
    else:  # a clamped cubic spline, at rest beyond its ends
        if t <= breaks[0]:
            out[0], out[1], out[2] = v[0], v[1], v[2]
        elif t >= breaks[-1]:
            out[0], out[1], out[2] = v[3], v[4], v[5]
        else:
            segments = coefficients.shape[0]
            i = min(np.searchsorted(breaks, t, side="right") - 1, segments - 1)
            h = t - breaks[i]
            c = coefficients[i]
            for j in range(3):
                out[j] = ((c[0, j] * h + c[1, j]) * h + c[2, j]) * h + c[3, j]
                out[3 + j] = (3.0 * c[0, j] * h + 2.0 * c[1, j]) * h + c[2, j]
                out[6 + j] = 6.0 * c[0, j] * h + 2.0 * c[1, j]
