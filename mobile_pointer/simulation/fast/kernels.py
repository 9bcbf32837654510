"""The fused closed loop compiled by numba: everything but the Pinocchio calls.

The same formulas as the Python classes, evaluated from :mod:`.tables`:
the platform and the target (:mod:`.motion`), the pointing IK
(``PointingIK.reference``, Eq. 6 corrected), the clamp to the joint range
and Eq. 20's commanded accelerations. :func:`prepare` leaves
Pinocchio's inputs in place; the caller then runs one RNEA for the computed
torque (Eqs. 18, 20: ``M_M v + h_M`` is the arm rows of
``rnea(q, q', (a_platform, v))``) and CRBA + RNEA for the plant, and
:func:`arm_acceleration` solves the plant's 2 x 2 system (Eq. 17:
``M_M q_M'' = tau - h_M``, with h_M the arm rows of
``rnea(q, q', (a_platform, 0))``). See ``docs/derivations.md`` §15.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ...pointing import MIN_HORIZONTAL_DISTANCE
from .motion import platform_state, target_state

__all__ = [
    "WORK_SIZE",
    "arm_acceleration",
    "prepare",
    "prepare_plant",
    "solve_arm",
]

#: Slots of the work array :func:`prepare` fills (the ``W_*`` indices).
WORK_SIZE = 28
# Work slots: platform state, reference, errors, target, reach flag.
W_X, W_Y, W_HEADING, W_SPEED, W_YAW_RATE, W_ACC, W_YAW_ACC = range(7)
W_REFERENCE = 7  # 6 slots: pan, tilt, their rates, their accelerations
W_PAN_ERROR, W_TILT_ERROR = 13, 14
W_TARGET = 15  # 3 slots
W_REACHED, W_TIME = 18, 19
W_PLANT_HEADING, W_HEADING_OFFSET = 20, 21
W_TICK_STATE = 22  # 4 slots: the state at a controller tick
W_HELD = 26  # 2 slots: the applied (held, saturated) pan and tilt torques


@njit(cache=True, inline="always")
def wrap(angle: float) -> float:
    """``wrap_angle``: to (-pi, pi], exactly (fmod and one exact step)."""
    wrapped = np.fmod(angle, math.tau)
    if wrapped > math.pi:
        wrapped -= math.tau
    elif wrapped < -math.pi:
        wrapped += math.tau
    return math.pi if wrapped == -math.pi else wrapped


@njit(cache=True, inline="always")
def prepare_plant(t, y, table, io):
    """The platform at t and the plant's Pinocchio inputs for the state y.

    Fills ``qp_plant``, ``v_plant``, ``a0`` (arm acceleration zero) for the
    plant's CRBA and RNEA, whose platform the yaw disturbance turns, and
    the platform's work slots.

    Returns:
        ``(x, y, heading, speed, yaw_rate, acc, yaw_acc, cos, sin of the
        heading, world acceleration x, y)``.
    """
    qpp, vp, a0, work = io[3], io[4], io[5], io[9]
    disturbance, platform = table.disturbance, table.platform
    x, yy, heading, speed, yaw_rate, acc, yaw_acc = platform_state(t, platform)
    work[W_TIME] = t
    work[W_X], work[W_Y], work[W_HEADING] = x, yy, heading
    work[W_SPEED], work[W_YAW_RATE], work[W_ACC], work[W_YAW_ACC] = (
        speed,
        yaw_rate,
        acc,
        yaw_acc,
    )
    c, s = math.cos(heading), math.sin(heading)
    centripetal = speed * yaw_rate
    pax, pay = acc * c - centripetal * s, acc * s + centripetal * c
    # The plant's platform: the yaw disturbance A / w^2 (1 - cos w t).
    amplitude, omega = disturbance[0], disturbance[1]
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
    qpp[0], qpp[1] = x, yy
    qpp[4], qpp[5], qpp[6] = math.cos(y[0]), math.sin(y[0]), y[1]
    vp[0], vp[1], vp[2] = speed * c, speed * s, yaw_rate + rate
    vp[3], vp[4] = y[2], y[3]
    a0[0], a0[1], a0[2], a0[3], a0[4] = pax, pay, yaw_acc + turn_acc, 0.0, 0.0
    return x, yy, heading, speed, yaw_rate, acc, yaw_acc, c, s, pax, pay


@njit(cache=True, inline="always")
def prepare(t, y, table, io):
    """Platform, target, IK, clamp and law at (t, y); Pinocchio's inputs.

    Fills, in ``io``: ``qp`` (Pinocchio's configuration), ``v``, ``a``
    (platform acceleration and the commanded arm acceleration) for the
    controller's RNEA; the plant's inputs (:func:`prepare_plant`); and the
    work slots. Returns False if the target is on the pan axis (the caller
    raises the IK's own error at ``work[W_TIME]``).
    """
    qp, v, a, work, target = io[0], io[1], io[2], io[9], io[10]
    lim, gains, pivot_height = table.limits, table.gains, table.pivot_height
    target_table = table.target
    pan, tilt, pan_rate, tilt_rate = y[0], y[1], y[2], y[3]
    x, yy, heading, speed, yaw_rate, _, yaw_acc, c, s, pax, pay = prepare_plant(
        t, y, table, io
    )
    target_state(t, target_table, target)
    work[W_TARGET], work[W_TARGET + 1], work[W_TARGET + 2] = (
        target[0],
        target[1],
        target[2],
    )
    # PointingIK.reference: the target relative to the pivot.
    px, py = speed * c, speed * s
    dx, dy, dz = target[0] - x, target[1] - yy, target[2] - pivot_height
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
        gains[0],
        gains[1],
        gains[2],
        gains[3],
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
    return True


@njit(cache=True, inline="always")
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
    pan_acc, tilt_acc = solve_arm(applied_pan, applied_tilt, mass, bias)
    return pan_acc, tilt_acc, applied_pan, applied_tilt


@njit(cache=True, inline="always")
def solve_arm(tau_pan, tau_tilt, mass, bias):
    """``(pan_acc, tilt_acc)`` from ``M_M q_M'' = u - b`` (D51) for u applied."""
    r_pan = tau_pan - bias[3]
    r_tilt = tau_tilt - bias[4]
    m11, m12, m22 = mass[3, 3], mass[3, 4], mass[4, 4]
    det = m11 * m22 - m12 * m12
    return (m22 * r_pan - m12 * r_tilt) / det, (m11 * r_tilt - m12 * r_pan) / det
