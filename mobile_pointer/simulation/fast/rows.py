"""The fast path's outputs: scipy's dense output, and the rows sampled on it.

A step row ``(t, h, y, Q)`` gives the state inside its step as scipy's
``RkDenseOutput`` does, the step found as ``OdeSolution`` finds it. The
sampler evaluates the loop at exactly each output time from that state: the
desired angles, torques, errors and accelerations the reference path's
``ClosedLoop.sample`` gives.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .dp5 import S_ERROR
from .kernels import (
    W_ACC,
    W_HEADING_OFFSET,
    W_PAN_ERROR,
    W_PLANT_HEADING,
    W_REACHED,
    W_REFERENCE,
    W_TARGET,
    W_TILT_ERROR,
    W_X,
    W_YAW_ACC,
    W_YAW_RATE,
    prepare,
    solve_arm,
    wrap,
)

__all__ = ["dense", "sample"]


@njit(cache=True, inline="always")
def _dense_one(steps, t, out):
    """Scipy's OdeSolution at t: the step found as it finds it, then Q."""
    n = steps.shape[0]
    k = min(max(np.searchsorted(steps[:, 0], t, side="left") - 1, 0), n - 1)
    row = steps[k]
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


@njit(cache=True)
def dense(steps, times):
    """The state at each time from the steps' dense output, shape (4, n)."""
    out = np.empty((4, times.shape[0]))
    state = np.empty(4)
    for k in range(times.shape[0]):
        _dense_one(steps, times[k], state)
        out[:, k] = state
    return out


@njit(cache=True)
def sample(times, steps, table, io, rows, status, held):
    """The loop at each output time, from the dense state (a generator).

    Row columns: ``LoopSample``'s 21 fields, then pan, tilt, their rates,
    the target's x, y, z, the reach flag, the platform's acceleration and
    yaw acceleration. ``held`` (one row per time, or none for continuous
    control): the commanded pan and tilt torques in force and the angles
    measured at their tick, which replace the controller's.
    """
    tau, mass, bias, work = io[6], io[7], io[8], io[9]
    limits = table.torque_limits
    y = np.empty(4)
    status[S_ERROR] = 0
    for k in range(times.shape[0]):
        _dense_one(steps, times[k], y)
        if not prepare(times[k], y, table, io):
            status[S_ERROR] = 1
            return
        yield 0
        row = rows[k]
        if held.shape[0] > 0:
            command_pan, command_tilt = held[k, 0], held[k, 1]
            row[17], row[18] = held[k, 2], held[k, 3]
        else:
            command_pan, command_tilt = tau[3], tau[4]
            row[17], row[18] = y[0], y[1]  # measured: the true state
        applied_pan = min(max(command_pan, -limits[0]), limits[0])
        applied_tilt = min(max(command_tilt, -limits[1]), limits[1])
        pan_acc, tilt_acc = solve_arm(applied_pan, applied_tilt, mass, bias)
        row[0:5] = work[W_X : W_YAW_RATE + 1]  # x, y, heading, speed, yaw rate
        row[2] = work[W_PLANT_HEADING]  # the plant's heading (disturbed)
        row[5:11] = work[W_REFERENCE : W_REFERENCE + 6]
        row[11], row[12] = command_pan, command_tilt
        row[13], row[14] = work[W_PAN_ERROR], work[W_TILT_ERROR]
        if work[W_HEADING_OFFSET] != 0.0:  # against the plant's heading
            row[13] = wrap(work[W_PAN_ERROR] + work[W_HEADING_OFFSET])
        row[15], row[16] = pan_acc, tilt_acc
        row[19], row[20] = applied_pan, applied_tilt
        row[21:25] = y
        row[25:28] = work[W_TARGET : W_TARGET + 3]
        row[28] = work[W_REACHED]
        row[29], row[30] = work[W_ACC], work[W_YAW_ACC]
