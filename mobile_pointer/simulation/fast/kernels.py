"""The fused closed loop compiled by numba: everything but the Pinocchio calls.

The same formulas as the Python classes, evaluated from :mod:`.tables`:
the wheel drive (``WheelSpeedProfile.evaluate``, ``WheelDrive.path``), the
x, y Hermite nodes (``PlatformTrajectory``), the target (``motion.targets``),
the pointing IK (``PointingIK.reference``, Eq. 6 corrected), the clamp to the
joint range and Eq. 20's commanded accelerations. :func:`prepare` leaves
Pinocchio's inputs in place; the caller then runs one RNEA for the computed
torque (Eqs. 18, 20: ``M_M v + h_M`` is the arm rows of
``rnea(q, q', (a_platform, v))``) and CRBA + RNEA for the plant, and
:func:`arm_acceleration` solves the plant's 2 x 2 system (Eq. 17:
``M_M q_M'' = tau - h_M``, with h_M the arm rows of
``rnea(q, q', (a_platform, 0))``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ...pointing import MIN_HORIZONTAL_DISTANCE
from .tables import FIXED, ORBIT, VELOCITY

__all__ = ["WORK_SIZE", "arm_acceleration", "prepare"]

_TAU = 2.0 * math.pi
#: Slots of the work array :func:`prepare` fills (see ``_W_*``).
WORK_SIZE = 24
# Work slots: platform state, reference, errors, target, reach flag.
W_X, W_Y, W_HEADING, W_SPEED, W_YAW_RATE, W_ACC, W_YAW_ACC = range(7)
W_REFERENCE = 7  # 6 slots: pan, tilt, their rates, their accelerations
W_PAN_ERROR, W_TILT_ERROR = 13, 14
W_TARGET = 15  # 3 slots
W_REACHED, W_TIME = 18, 19
W_PLANT_HEADING, W_HEADING_OFFSET = 20, 21


@njit(cache=True)
def wrap(angle: float) -> float:
    """``wrap_angle``: to (-pi, pi]."""
    wrapped = angle - _TAU * np.rint(angle / _TAU)
    return math.pi if wrapped == -math.pi else wrapped


@njit(cache=True)
def platform_state(t, p):
    """``PlatformTrajectory.state`` of a wheel drive (without s).

    Returns:
        ``(x, y, heading, speed, yaw_rate, acceleration, yaw_acceleration)``.
    """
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
    heading = p.heading0 + p.ratio * (ar - al)
    speed = p.half_radius * (wr + wl)
    yaw_rate = p.ratio * (wr - wl)
    acc = p.half_radius * (dwr + dwl)
    yaw_acc = p.ratio * (dwr - dwl)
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


@njit(cache=True)
def prepare(t, y, table, io):
    """Platform, target, IK, clamp and law at (t, y); Pinocchio's inputs.

    Fills, in ``io``: ``qp`` (Pinocchio's configuration), ``v``, ``a``
    (platform acceleration and the commanded arm acceleration) for the
    controller's RNEA; ``qp_plant``, ``v_plant``, ``a0`` (arm acceleration
    zero) for the plant's CRBA and RNEA, whose platform the yaw disturbance
    turns; and the work slots. Returns False if the target is on the pan
    axis (the caller raises the IK's own error at ``work[W_TIME]``).
    """
    qp, v, a, qpp, vp, a0, _, _, _, work, target = io
    pan, tilt, pan_rate, tilt_rate = y[0], y[1], y[2], y[3]
    x, yy, heading, speed, yaw_rate, acc, yaw_acc = platform_state(t, table.platform)
    work[W_TIME] = t
    work[W_X], work[W_Y], work[W_HEADING] = x, yy, heading
    work[W_SPEED], work[W_YAW_RATE], work[W_ACC], work[W_YAW_ACC] = (
        speed,
        yaw_rate,
        acc,
        yaw_acc,
    )
    target_state(t, table.target, target)
    work[W_TARGET], work[W_TARGET + 1], work[W_TARGET + 2] = (
        target[0],
        target[1],
        target[2],
    )
    # PointingIK.reference: the target relative to the pivot.
    c, s = math.cos(heading), math.sin(heading)
    centripetal = speed * yaw_rate
    px, py = speed * c, speed * s
    pax, pay = acc * c - centripetal * s, acc * s + centripetal * c
    dx, dy, dz = target[0] - x, target[1] - yy, target[2] - table.pivot_height
    vx, vy = target[3] - px, target[4] - py
    ax, ay = target[6] - pax, target[7] - pay
    tvz, taz = target[5], target[8]
    rho2 = dx * dx + dy * dy
    rho = math.sqrt(rho2)
    if rho < MIN_HORIZONTAL_DISTANCE:
        return False
    cross = dx * vy - dy * vx
    phi_rate = cross / rho2
    dot = dx * vx + dy * vy
    phi_acc = (dx * ay - dy * ax) / rho2 - 2.0 * dot * cross / (rho2 * rho2)
    dist2 = rho2 + dz * dz
    rho_rate = dot / rho
    rho_acc = (vx * vx + vy * vy + dx * ax + dy * ay - rho_rate * rho_rate) / rho
    tilt_rate_des = (-dz * rho_rate + rho * tvz) / dist2
    tilt_acc_des = (
        -dz * rho_acc / dist2
        + 2.0 * dz * rho * rho_rate * rho_rate / (dist2 * dist2)
        + rho * taz / dist2
        + 2.0 * tvz * (rho_rate * (dz * dz - rho2) - rho * dz * tvz) / (dist2 * dist2)
    )
    pan_des = wrap(math.atan2(dy, dx) - heading)
    tilt_des = math.atan2(dz, rho)
    pan_rate_des, pan_acc_des = phi_rate - yaw_rate, phi_acc - yaw_acc
    # clamp_reference: outside the range, hold the nearer limit.
    lim = table.limits
    pan_in = lim[0] <= pan_des <= lim[1]
    tilt_in = lim[2] <= tilt_des <= lim[3]
    work[W_REACHED] = 1.0 if pan_in and tilt_in else 0.0
    if not pan_in:
        pan_des = lim[0] if pan_des < lim[0] else lim[1]
        pan_rate_des = pan_acc_des = 0.0
    if not tilt_in:
        tilt_des = lim[2] if tilt_des < lim[2] else lim[3]
        tilt_rate_des = tilt_acc_des = 0.0
    r = W_REFERENCE
    work[r], work[r + 1], work[r + 2] = pan_des, tilt_des, pan_rate_des
    work[r + 3], work[r + 4], work[r + 5] = tilt_rate_des, pan_acc_des, tilt_acc_des
    # Eq. 20: the commanded accelerations.
    kp_pan, kv_pan, kp_tilt, kv_tilt = (
        table.gains[0],
        table.gains[1],
        table.gains[2],
        table.gains[3],
    )
    pan_error = wrap(pan - pan_des)
    tilt_error = tilt - tilt_des
    work[W_PAN_ERROR], work[W_TILT_ERROR] = pan_error, tilt_error
    qp[0], qp[1], qp[2], qp[3] = x, yy, c, s
    qp[4], qp[5], qp[6] = math.cos(pan), math.sin(pan), tilt
    v[0], v[1], v[2], v[3], v[4] = px, py, yaw_rate, pan_rate, tilt_rate
    a[0], a[1], a[2] = pax, pay, yaw_acc
    a[3] = pan_acc_des - kv_pan * (pan_rate - pan_rate_des) - kp_pan * pan_error
    a[4] = tilt_acc_des - kv_tilt * (tilt_rate - tilt_rate_des) - kp_tilt * tilt_error
    # The plant's platform: the yaw disturbance A / w^2 (1 - cos w t).
    amplitude, omega = table.disturbance[0], table.disturbance[1]
    offset = rate = turn_acc = 0.0
    if amplitude != 0.0:
        cw, sw = math.cos(omega * t), math.sin(omega * t)
        offset = amplitude / (omega * omega) * (1.0 - cw)
        rate = amplitude / omega * sw
        turn_acc = amplitude * cw
        qpp[2], qpp[3] = math.cos(heading + offset), math.sin(heading + offset)
    else:
        qpp[2], qpp[3] = c, s
    work[W_PLANT_HEADING], work[W_HEADING_OFFSET] = heading + offset, offset
    qpp[0], qpp[1], qpp[4], qpp[5], qpp[6] = x, yy, qp[4], qp[5], tilt
    vp[0], vp[1], vp[2], vp[3], vp[4] = px, py, yaw_rate + rate, pan_rate, tilt_rate
    a0[0], a0[1], a0[2], a0[3], a0[4] = pax, pay, yaw_acc + turn_acc, 0.0, 0.0
    return True


@njit(cache=True)
def arm_acceleration(tau, mass, bias, limits):
    """The plant: solve ``M_M q_M'' = tau_M - h_M`` (Eq. 17) for pan, tilt.

    Args:
        tau: The controller's RNEA torques (the arm rows are commanded).
        mass: The plant's CRBA mass matrix (5 x 5).
        bias: The plant's RNEA at zero arm acceleration.
        limits: ``(pan, tilt)`` effort limits [N m] (inf: none).

    Returns:
        ``(pan_acc, tilt_acc, applied pan torque, applied tilt torque)``.
    """
    applied_pan = min(max(tau[3], -limits[0]), limits[0])
    applied_tilt = min(max(tau[4], -limits[1]), limits[1])
    r_pan = applied_pan - bias[3]
    r_tilt = applied_tilt - bias[4]
    m11, m12, m22 = mass[3, 3], mass[3, 4], mass[4, 4]
    det = m11 * m22 - m12 * m12
    return (
        (m22 * r_pan - m12 * r_tilt) / det,
        (m11 * r_tilt - m12 * r_pan) / det,
        applied_pan,
        applied_tilt,
    )
