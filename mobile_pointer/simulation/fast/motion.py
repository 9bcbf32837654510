"""The platform's and the target's motion from their tables, compiled.

The formulas are the motion layer's own (:mod:`mobile_pointer.motion.formulas`,
registered with numba by :mod:`.jit`); here only the look-ups the Python
classes do with ``bisect`` are written, on the arrays :mod:`.tables` copied
out of them.
"""

from __future__ import annotations

from numba import njit

from ...motion.curve_formulas import (
    arc_position,
    cubic,
    hermite_sum,
    orbit_state,
    quintic_hermite_basis,
    velocity_state,
)
from ...motion.formulas import (
    constant_rates,
    ramp_profile,
    recorded_path,
    tangent_path,
    wheel_path,
    wheel_segment,
)
from .tables import FIXED, ORBIT, RECORDED, VELOCITY, WAYPOINTS

__all__ = ["bisect_left", "bisect_right", "platform_state", "spline", "target_state"]


@njit(cache=True, inline="always")
def bisect_right(a, x):
    """``bisect.bisect_right``: the index after the last ``a[i] <= x`` (a sorted).

    ``np.searchsorted(a, x, side="right")`` for a sorted ``a`` and x not NaN,
    without numba's ``arraymath``, which a new process would import to load
    the compiled code (about 30 ms).
    """
    lo, hi = 0, a.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if x < a[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


@njit(cache=True, inline="always")
def bisect_left(a, x):
    """``bisect.bisect_left``: the index of the first ``a[i] >= x`` (a sorted).

    ``np.searchsorted(a, x, side="left")`` for a sorted ``a`` and x not NaN.
    """
    lo, hi = 0, a.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if a[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True)
def spline(breaks, coefficients, u, j):
    """``PiecewiseCubic.evaluate`` of component j: value, first, second, third."""
    u = min(max(u, breaks[0]), breaks[-1])
    i = min(bisect_right(breaks, u) - 1, coefficients.shape[0] - 1)
    c = coefficients[i]
    value, first, second = cubic(c[0, j], c[1, j], c[2, j], c[3, j], u - breaks[i])
    return value, first, second, 6.0 * c[0, j]


@njit(cache=True)
def _wheel_path(t, times, right, left, angles, half_radius, ratio):
    """``WheelDrive.path`` from the wheel-speed knots."""
    n = times.shape[0]
    i = bisect_right(times, t) - 1
    if i >= n - 1:  # after the last knot: constant speeds
        wheels = constant_rates(
            angles[n - 1, 0], angles[n - 1, 1], right[n - 1], left[n - 1], t - times[-1]
        )
    else:
        wheels = wheel_segment(
            t,
            times[i],
            times[i + 1],
            (angles[i, 0], angles[i, 1]),
            (right[i], left[i]),
            (right[i + 1], left[i + 1]),
        )
    return wheel_path(wheels, half_radius, ratio)


@njit(cache=True)
def _waypoint_path(t, scalars, grid, grid_angle, curve_breaks, curve, arc_breaks, arc):
    """``WaypointDrive.path``: the speed profile, u(s), the curve's tangent."""
    s, speed, acc = ramp_profile(
        t, scalars[0], scalars[1], scalars[2], scalars[3], scalars[4]
    )
    u = spline(arc_breaks, arc, s, 0)[0]
    _, dx, ddx, dddx = spline(curve_breaks, curve, u, 0)
    _, dy, ddy, dddy = spline(curve_breaks, curve, u, 1)
    k = min(max(bisect_right(grid, u) - 1, 0), grid.shape[0] - 1)
    return tangent_path(
        s, (dx, dy), (ddx, ddy), (dddx, dddy), grid_angle[k], scalars[5], speed, acc
    )


@njit(cache=True)
def _recorded_path(t, scalars, e, xb, xs, yb, ys, hb, hs, db, ds):
    """``RecordedDrive.path``: the smoothed track, constant speeds after it."""
    end_time, heading0 = scalars[3], scalars[5]
    if t > end_time:
        return constant_rates(e[0], e[1], e[2], e[3], t - end_time)
    _, vx, ax, _ = spline(xb, xs, t, 0)
    _, vy, ay, _ = spline(yb, ys, t, 0)
    heading, yaw_rate, yaw_acc, _ = spline(hb, hs, t, 0)
    distance = spline(db, ds, t, 0)[0]
    return recorded_path(
        distance, heading, heading0, (vx, vy), (ax, ay), yaw_rate, yaw_acc
    )


@njit(cache=True)
def _position(t, nodes, nx, ny, heading, speed, yaw_rate):
    """``PlatformTrajectory._position``: Hermite nodes, then a line or arc."""
    m = nodes.shape[0]
    if t >= nodes[m - 1]:
        return arc_position(
            nx[m - 1, 0], ny[m - 1, 0], t - nodes[m - 1], heading, speed, yaw_rate
        )
    k = bisect_right(nodes, t) - 1
    h = nodes[k + 1] - nodes[k]
    basis = quintic_hermite_basis(h, (t - nodes[k]) / h)
    return (
        hermite_sum(basis, (nx[k, 0], nx[k, 1], nx[k, 2]), _next(nx, k)),
        hermite_sum(basis, (ny[k, 0], ny[k, 1], ny[k, 2]), _next(ny, k)),
    )


@njit(cache=True, inline="always")
def _next(nodes, k):
    """Node k + 1's ``(f, f', f'')``."""
    return nodes[k + 1, 0], nodes[k + 1, 1], nodes[k + 1, 2]


@njit(cache=True, inline="always")
def platform_state(t, p):
    """``PlatformTrajectory.state`` (without s).

    Every field is taken out of the table first, before any branch: numba
    compiles a field read after a branch into a copy of the whole table
    (about 0.3 us, a hundred times the arithmetic).

    Returns:
        ``(x, y, heading, speed, yaw_rate, acceleration, yaw_acceleration)``.
    """
    kind, heading0, scalars = p.kind, p.heading0, p.scalars
    nodes, nx, ny = p.node_times, p.node_x, p.node_y
    times, right, left, angles = p.knot_times, p.right, p.left, p.angles
    half_radius, ratio, end = p.half_radius, p.ratio, p.end_point
    b0, s0, b1, s1 = p.spline0_breaks, p.spline0, p.spline1_breaks, p.spline1
    b2, s2, b3, s3 = p.spline2_breaks, p.spline2, p.spline3_breaks, p.spline3
    grid, grid_angle = p.grid_u, p.grid_angle
    if kind == WAYPOINTS:
        _, turned, speed, yaw_rate, acc, yaw_acc = _waypoint_path(
            t, scalars, grid, grid_angle, b0, s0, b1, s1
        )
    elif kind == RECORDED:
        _, turned, speed, yaw_rate, acc, yaw_acc = _recorded_path(
            t, scalars, end, b0, s0, b1, s1, b2, s2, b3, s3
        )
    else:
        _, turned, speed, yaw_rate, acc, yaw_acc = _wheel_path(
            t, times, right, left, angles, half_radius, ratio
        )
    heading = heading0 + turned
    x, y = _position(t, nodes, nx, ny, heading, speed, yaw_rate)
    return x, y, heading, speed, yaw_rate, acc, yaw_acc


@njit(cache=True, inline="always")
def target_state(t, g):
    """The target's ``(x, y, z, vx, vy, vz, ax, ay, az)`` at t (``motion.targets``)."""
    return _target(t, g.kind, g.values, g.breaks, g.coefficients)


@njit(cache=True)
def _target(t, kind, v, breaks, coefficients):
    if kind == VELOCITY:
        return velocity_state((v[0], v[1], v[2]), (v[3], v[4], v[5]), t)
    if kind == ORBIT:
        return orbit_state((v[0], v[1]), v[2], v[3], v[4], v[5], t)
    if kind == FIXED or t <= breaks[0]:  # a spline at rest before its start
        return v[0], v[1], v[2], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if t >= breaks[-1]:  # and after its end
        return v[3], v[4], v[5], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    x, vx, ax, _ = spline(breaks, coefficients, t, 0)
    y, vy, ay, _ = spline(breaks, coefficients, t, 1)
    z, vz, az, _ = spline(breaks, coefficients, t, 2)
    return x, y, z, vx, vy, vz, ax, ay, az
