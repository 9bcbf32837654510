"""The fast path's outputs: scipy's dense output, and the rows sampled on it.

A step row ``(t, h, y, Q, mode)`` gives the state inside its step as scipy's
``RkDenseOutput`` does, the step found as ``OdeSolution`` finds it, and the
plant's mode (a joint held at a stop) over it. The
sampler evaluates the loop at exactly each output time from that state: the
desired angles, torques, errors and accelerations the reference path's
``ClosedLoop.sample`` gives.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ...control.formulas import saturate
from ...dynamics.stop_formulas import held_accelerations
from ...pointing.formulas import wrap_angle
from ..samples import COLUMN
from .kernels import prepare, solve_arm
from .layout import PROGRESS, SLOT, Request, Status
from .motion import bisect_left

__all__ = [
    "FIRST_COLUMN",
    "SIDE_COLUMN",
    "STEP_COLUMNS",
    "dense",
    "dense_row",
    "find_step",
    "modes",
    "sample",
]


#: Columns of a step row: t, h, y (4), Q (4 x 4, row-major), the plant's
#: mode over the step (``side_pan``, ``side_tilt``: 0 free, +1/-1 held at
#: the upper/lower stop) and 1.0 on a segment's first step (else 0.0).
STEP_COLUMNS = 25
#: The step row's columns of the mode and of the segment's start.
SIDE_COLUMN, FIRST_COLUMN = 22, 24


@njit(cache=True, inline="always")
def dense_row(row, t, out):
    """The state at t from one step's dense output (scipy's ``RkDenseOutput``)."""
    x = (t - row[0]) / row[1]
    powers = np.empty(4)
    powers[0] = x
    for j in range(1, 4):
        powers[j] = powers[j - 1] * x
    for j in range(4):
        acc = 0.0
        for m in range(4):
            acc += row[6 + 4 * j + m] * powers[m]
        out[j] = row[1] * acc + row[2 + j]


@njit(cache=True, inline="always")
def find_step(steps, t):
    """The step holding t, found as scipy's ``OdeSolution`` finds it.

    A segment's first instant belongs to that segment (the reference path's
    ``Segments``): the state just after an impact, in its new mode.
    """
    n = steps.shape[0]
    k = min(max(bisect_left(steps[:, 0], t) - 1, 0), n - 1)
    if k + 1 < n and steps[k + 1, FIRST_COLUMN] == 1.0 and steps[k + 1, 0] == t:
        k += 1
    return k


@njit(cache=True)
def dense(steps, times):
    """The state at each time from the steps' dense output, shape (4, n)."""
    out = np.empty((4, times.shape[0]))
    state = np.empty(4)
    for k in range(times.shape[0]):
        dense_row(steps[find_step(steps, times[k])], times[k], state)
        out[:, k] = state
    return out


@njit(cache=True)
def modes(steps, times):
    """The plant's mode at each time: ``(side_pan, side_tilt)`` rows, (n, 2)."""
    out = np.empty((times.shape[0], 2))
    for k in range(times.shape[0]):
        row = steps[find_step(steps, times[k])]
        out[k, 0], out[k, 1] = row[SIDE_COLUMN], row[SIDE_COLUMN + 1]
    return out


@njit(cache=True)
def sample(times, steps, ref, rows, held):
    """The loop at each output time, from the dense state (a generator).

    Each row is a ``LoopSample`` (``COLUMN`` layout). ``held`` (one row per
    time, or none for continuous control): the commanded pan and tilt
    torques in force and the angles measured at their tick, which replace
    the controller's.
    """
    arrays = ref.arrays
    tau, mass, bias, scratch = arrays.tau, arrays.mass, arrays.bias, arrays.scratch
    sampled = arrays.sample
    limits = ref.table.torque_limits
    y = np.empty(4)
    arrays.progress[PROGRESS.status] = Status.OK.value
    for k in range(times.shape[0]):
        row = steps[find_step(steps, times[k])]
        dense_row(row, times[k], y)
        if not prepare(times[k], y, ref):
            return
        yield Request.NEED_LOOP.value
        if held.shape[0] > 0:
            command_pan, command_tilt = held[k, 0], held[k, 1]
            measured_pan, measured_tilt = held[k, 2], held[k, 3]
        else:  # continuous control measures the true state
            command_pan, command_tilt = tau[3], tau[4]
            measured_pan, measured_tilt = y[0], y[1]
        applied_pan = saturate(command_pan, limits[0])
        applied_tilt = saturate(command_tilt, limits[1])
        pan_acc, tilt_acc = solve_arm(applied_pan, applied_tilt, mass, bias)
        side_pan, side_tilt = row[SIDE_COLUMN], row[SIDE_COLUMN + 1]
        if side_pan != 0.0 or side_tilt != 0.0:  # in the time's mode
            pan_acc, tilt_acc, _, _ = held_accelerations(
                mass[3, 3],
                mass[3, 4],
                mass[4, 4],
                pan_acc,
                tilt_acc,
                side_pan,
                side_tilt,
            )
        sampled[COLUMN.tau_pan], sampled[COLUMN.tau_tilt] = command_pan, command_tilt
        offset = scratch[SLOT.heading_offset]
        if offset != 0.0:  # the error against the plant's heading
            sampled[COLUMN.pan_error] = wrap_angle(sampled[COLUMN.pan_error] + offset)
        sampled[COLUMN.pan_acc], sampled[COLUMN.tilt_acc] = pan_acc, tilt_acc
        sampled[COLUMN.pan_measured] = measured_pan
        sampled[COLUMN.tilt_measured] = measured_tilt
        sampled[COLUMN.tau_pan_applied] = applied_pan
        sampled[COLUMN.tau_tilt_applied] = applied_tilt
        rows[k] = sampled
