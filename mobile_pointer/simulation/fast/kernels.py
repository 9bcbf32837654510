"""The closed loop at one instant, compiled: everything but the Pinocchio calls.

:func:`prepare` evaluates, from the run's tables, the platform and the target
(:mod:`.motion`), the pointing IK (Eq. 6 corrected, or a real head's from its
chain: ``pointing.head_formulas``), its clamp to the joint
range and Eq. 20's commanded accelerations (the formulas of the pointing and
control layers, compiled), and leaves Pinocchio's inputs in place. The caller
then runs one RNEA for the computed torque (Eqs. 18, 20: ``M_M v + h_M`` is
the arm rows of ``rnea(q, q', (a_platform, v))``) and CRBA + RNEA for the
plant, and :func:`solve_arm` solves the plant's 2 x 2 system (Eq. 17:
``M_M q_M'' = tau - h_M``, with h_M the arm rows of ``rnea(q, q', (a_platform,
0))``). See ``docs/derivations.md`` §15.
"""

from __future__ import annotations

from numba import njit

from ...control.formulas import clamp_joint, commanded_acceleration, saturate
from ...dynamics.stop_formulas import held_accelerations, holding
from ...motion.formulas import motion_in_world, yaw_disturbance
from ...pointing.formulas import (
    MIN_HORIZONTAL_DISTANCE,
    pointing_reference,
    wrap_angle,
)
from ...pointing.head_formulas import head_reference
from ...robot.formulas import write_configuration
from ..samples import COLUMN
from .layout import PROGRESS, SLOT, Status
from .motion import platform_state, target_state

__all__ = [
    "arm_acceleration",
    "begin",
    "derivative",
    "prepare",
    "prepare_plant",
    "solve_arm",
]


@njit(cache=True)
def prepare_plant(t, y, ref):
    """The plant's inputs (:func:`_plant_inputs`) for a held torque.

    Args:
        t: Time [s].
        y: ``(pan, tilt, pan_rate, tilt_rate)``.
        ref: The run's :class:`~.layout.LoopRef`.

    Returns:
        True (an evaluation of the plant alone always exists).
    """
    _plant_inputs(t, y, ref.table, ref.arrays)
    return True


@njit(cache=True, inline="always")
def _plant_inputs(t, y, table, arrays):
    """The platform at t and the plant's Pinocchio inputs for the state y.

    Fills the plant's ``q``, ``v`` and ``a`` (arm acceleration zero) for its
    CRBA and RNEA, whose platform the yaw disturbance turns, and the
    sample's platform and state columns.

    Returns:
        ``(x, y, heading, speed, yaw_rate, acceleration, yaw_acceleration)``
        of the nominal (the controller's) platform.
    """
    q, v, a, sample, scratch = (
        arrays.q_plant,
        arrays.v_plant,
        arrays.a_plant,
        arrays.sample,
        arrays.scratch,
    )
    disturbance, platform = table.disturbance, table.platform
    state = platform_state(t, platform)
    x, yy, heading, speed, yaw_rate, acc, yaw_acc = state
    offset = rate = turn_acc = 0.0
    if disturbance[0] != 0.0:
        offset, rate, turn_acc = yaw_disturbance(disturbance[0], disturbance[1], t)
    scratch[SLOT.time], scratch[SLOT.heading_offset] = t, offset
    sample[COLUMN.x], sample[COLUMN.y] = x, yy
    sample[COLUMN.heading] = heading + offset  # the plant's heading
    sample[COLUMN.speed], sample[COLUMN.yaw_rate] = speed, yaw_rate
    sample[COLUMN.acceleration], sample[COLUMN.yaw_acceleration] = acc, yaw_acc
    sample[COLUMN.pan], sample[COLUMN.tilt] = y[0], y[1]
    sample[COLUMN.pan_rate], sample[COLUMN.tilt_rate] = y[2], y[3]
    vx, vy, ax, ay = motion_in_world(heading, speed, yaw_rate, acc)
    write_configuration(q, x, yy, heading + offset, y[0], y[1])
    v[0], v[1], v[2], v[3], v[4] = vx, vy, yaw_rate + rate, y[2], y[3]
    a[0], a[1], a[2], a[3], a[4] = ax, ay, yaw_acc + turn_acc, 0.0, 0.0
    return state


@njit(cache=True)
def prepare(t, y, ref):
    """Platform, target, IK, clamp and law at (t, y); Pinocchio's inputs.

    Fills the controller's ``q``, ``v``, ``a`` (platform acceleration and
    the commanded arm acceleration) for its RNEA, the plant's inputs
    (:func:`prepare_plant`) and the sample's columns up to the errors.
    Returns False, and leaves ``Status.ON_PAN_AXIS``, if the target is on
    the pan axis (the caller raises the IK's own error at ``SLOT.time``).

    Args:
        t: Time [s].
        y: ``(pan, tilt, pan_rate, tilt_rate)``.
        ref: The run's :class:`~.layout.LoopRef`.
    """
    table, arrays = ref.table, ref.arrays
    q, v, a, sample = arrays.q, arrays.v, arrays.a, arrays.sample
    lim, gains, pivot_height = table.limits, table.gains, table.pivot_height
    target_table, head, scratch = table.target, table.head, arrays.scratch
    pan, tilt, pan_rate, tilt_rate = y[0], y[1], y[2], y[3]
    platform = _plant_inputs(t, y, table, arrays)
    x, yy, heading, speed, yaw_rate, acc, yaw_acc = platform
    target = target_state(t, target_table)
    sample[COLUMN.target_x], sample[COLUMN.target_y] = target[0], target[1]
    sample[COLUMN.target_z] = target[2]
    if head.shape[0] > 0:  # a real head: its IK (closed form or Newton)
        (
            solved,
            pan_des,
            tilt_des,
            pan_rate_des,
            tilt_rate_des,
            pan_acc_des,
            tilt_acc_des,
        ) = head_reference(
            head,
            target,
            platform,
            scratch[SLOT.previous_pan],
            scratch[SLOT.previous_tilt],
            scratch[SLOT.has_previous] > 0.0,
        )
        if solved > 0.0:
            scratch[SLOT.previous_pan] = pan_des
            scratch[SLOT.previous_tilt] = tilt_des
            scratch[SLOT.has_previous] = 1.0
    else:
        (
            rho,
            pan_des,
            tilt_des,
            pan_rate_des,
            tilt_rate_des,
            pan_acc_des,
            tilt_acc_des,
        ) = pointing_reference(target, platform, pivot_height)
        if rho < MIN_HORIZONTAL_DISTANCE:
            arrays.progress[PROGRESS.status] = Status.ON_PAN_AXIS.value
            return False
    # clamp_reference: outside the range, hold the nearer limit.
    reached = lim[0] <= pan_des <= lim[1] and lim[2] <= tilt_des <= lim[3]
    sample[COLUMN.reached] = 1.0 if reached else 0.0
    pan_des, pan_rate_des, pan_acc_des = clamp_joint(
        pan_des, pan_rate_des, pan_acc_des, lim[0], lim[1]
    )
    tilt_des, tilt_rate_des, tilt_acc_des = clamp_joint(
        tilt_des, tilt_rate_des, tilt_acc_des, lim[2], lim[3]
    )
    sample[COLUMN.pan_des], sample[COLUMN.tilt_des] = pan_des, tilt_des
    sample[COLUMN.pan_rate_des] = pan_rate_des
    sample[COLUMN.tilt_rate_des] = tilt_rate_des
    sample[COLUMN.pan_acc_des], sample[COLUMN.tilt_acc_des] = pan_acc_des, tilt_acc_des
    pan_error = wrap_angle(pan - pan_des)
    tilt_error = tilt - tilt_des
    sample[COLUMN.pan_error], sample[COLUMN.tilt_error] = pan_error, tilt_error
    # Eq. 20: the commanded accelerations, on the controller's platform.
    vx, vy, ax, ay = motion_in_world(heading, speed, yaw_rate, acc)
    write_configuration(q, x, yy, heading, pan, tilt)
    v[0], v[1], v[2], v[3], v[4] = vx, vy, yaw_rate, pan_rate, tilt_rate
    a[0], a[1], a[2] = ax, ay, yaw_acc
    a[3] = commanded_acceleration(
        pan_acc_des, pan_rate, pan_rate_des, pan_error, gains[0], gains[1]
    )
    a[4] = commanded_acceleration(
        tilt_acc_des, tilt_rate, tilt_rate_des, tilt_error, gains[2], gains[3]
    )
    return True


@njit(cache=True, inline="always")
def solve_arm(tau_pan, tau_tilt, mass, bias):
    """``(pan_acc, tilt_acc)`` from ``M_M q_M'' = u - b`` (D51) for u applied."""
    r_pan = tau_pan - bias[3]
    r_tilt = tau_tilt - bias[4]
    m11, m12, m22 = mass[3, 3], mass[3, 4], mass[4, 4]
    det = m11 * m22 - m12 * m12
    return (m22 * r_pan - m12 * r_tilt) / det, (m11 * r_tilt - m12 * r_pan) / det


@njit(cache=True, inline="always")
def arm_acceleration(arrays, limits):
    """The plant: Eq. 17 solved for pan and tilt under the saturated torque.

    Args:
        arrays: The loop's arrays after the Pinocchio calls (the controller's
            RNEA torques in ``tau``, the plant's CRBA in ``mass`` and RNEA at
            zero arm acceleration in ``bias``).
        limits: ``(pan, tilt)`` effort limits [N m] (inf: none).

    Returns:
        ``(pan_acc, tilt_acc, applied pan torque, applied tilt torque)``.
    """
    tau = arrays.tau
    applied_pan = saturate(tau[3], limits[0])
    applied_tilt = saturate(tau[4], limits[1])
    pan_acc, tilt_acc = solve_arm(applied_pan, applied_tilt, arrays.mass, arrays.bias)
    return pan_acc, tilt_acc, applied_pan, applied_tilt


@njit(cache=True)
def begin(t, y, ref, plant_only):
    """Pinocchio's inputs at (t, y): the whole loop, or the plant alone.

    False (and ``Status.ON_PAN_AXIS``) if the target is on the pan axis.
    """
    if plant_only:
        return prepare_plant(t, y, ref)
    return prepare(t, y, ref)


@njit(cache=True)
def derivative(y, ref, held, out):
    """``d/dt (pan, tilt, pan_rate, tilt_rate)`` once Pinocchio has run.

    In the plant's mode (``SLOT.side_pan``, ``side_tilt``): a held joint's
    acceleration is zero (Eq. S2), and its ``holding`` (Eq. S5) is left in
    ``SLOT.holding_pan``, ``holding_tilt``.
    """
    arrays, limits = ref.arrays, ref.table.torque_limits
    scratch, mass = arrays.scratch, arrays.mass
    if held:
        pan_acc, tilt_acc = solve_arm(
            scratch[SLOT.held_pan], scratch[SLOT.held_tilt], mass, arrays.bias
        )
    else:
        pan_acc, tilt_acc, _, _ = arm_acceleration(arrays, limits)
    side_pan, side_tilt = scratch[SLOT.side_pan], scratch[SLOT.side_tilt]
    if side_pan != 0.0 or side_tilt != 0.0:
        pan_acc, tilt_acc, reaction_pan, reaction_tilt = held_accelerations(
            mass[3, 3], mass[3, 4], mass[4, 4], pan_acc, tilt_acc, side_pan, side_tilt
        )
        if side_pan != 0.0:
            scratch[SLOT.holding_pan] = holding(mass[3, 3], side_pan, reaction_pan)
        if side_tilt != 0.0:
            scratch[SLOT.holding_tilt] = holding(mass[4, 4], side_tilt, reaction_tilt)
    out[0], out[1], out[2], out[3] = y[2], y[3], pan_acc, tilt_acc
    arrays.progress[PROGRESS.evaluations] += 1
