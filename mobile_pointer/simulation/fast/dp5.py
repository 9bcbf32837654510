"""Dormand-Prince 5(4) as scipy's RK45 runs it, compiled, around the loop.

scipy's tableau (``RK45.A``, ``B``, ``C``, ``E``, ``P``, read from scipy),
error norm (RMS of the error over ``atol + rtol max(|y|, |y_new|)``), step
control (safety 0.9, factors 0.2 to 10, exponent -1/5, no growth after a
rejection), initial step (``select_initial_step``) and dense output,
written as a numba generator: it stops (yields ``NEED_LOOP``) wherever the
right-hand side needs Pinocchio, whose calls the Python driver makes on the
same arrays, so a step pays no Python bookkeeping. Accepted steps are kept
as ``(t, h, y (4), Q (4 x 4))`` rows, scipy's ``RkDenseOutput``; a full
chunk yields ``CHUNK_FULL`` for the driver to keep it. See
``docs/derivations.md`` §15.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.integrate import RK45

from ..piecewise import DIVERGED_RATE
from ..samples import COLUMN
from .kernels import arm_acceleration, prepare, prepare_plant, solve_arm
from .layout import PROGRESS, SLOT, Request, Status

__all__ = ["STEP_COLUMNS", "integrate"]

#: Columns of a step row: t, h, y (4), Q (4 x 4, row-major).
STEP_COLUMNS = 22
_NEED_LOOP, _NEED_PLANT = Request.NEED_LOOP.value, Request.NEED_PLANT.value

# scipy's own tableau: the stages' nodes and weights, with the 5th-order
# weights B as a seventh row (the stage at t + h, y_new), the error weights
# E and the dense output's P.
_C = np.append(RK45.C, 1.0)
_A = np.zeros((7, 6))
_A[:6, :5] = RK45.A
_A[6] = RK45.B
_E = np.array(RK45.E, dtype=float)
_P = np.array(RK45.P, dtype=float)


@njit(cache=True, inline="always")
def _rms_scaled(values, scale):
    total = 0.0
    for j in range(4):
        r = values[j] / scale[j]
        total += r * r
    return math.sqrt(total / 4.0)


@njit(cache=True)
def _begin(t, y, ref, plant_only):
    """Pinocchio's inputs at (t, y): the whole loop, or the plant alone.

    False (and ``Status.ON_PAN_AXIS``) if the target is on the pan axis.
    """
    if plant_only:
        return prepare_plant(t, y, ref)
    return prepare(t, y, ref)


@njit(cache=True)
def _derivative(y, ref, held, out):
    """``d/dt (pan, tilt, pan_rate, tilt_rate)`` once Pinocchio has run."""
    arrays, limits = ref.arrays, ref.table.torque_limits
    if held:
        scratch = arrays.scratch
        pan_acc, tilt_acc = solve_arm(
            scratch[SLOT.held_pan], scratch[SLOT.held_tilt], arrays.mass, arrays.bias
        )
    else:
        pan_acc, tilt_acc, _, _ = arm_acceleration(arrays, limits)
    out[0], out[1], out[2], out[3] = y[2], y[3], pan_acc, tilt_acc
    arrays.progress[PROGRESS.evaluations] += 1


@njit(cache=True)
def _stop(ref, status, t):
    """End the integration with ``status`` at time t [s]."""
    ref.arrays.progress[PROGRESS.status] = status
    ref.arrays.scratch[SLOT.time] = t


@njit(cache=True)
def integrate(t0, t1, y0, rtol, atol, ref, chunk, ticks):
    """Integrate from t0 to t1 [s] (a generator; see the module).

    With no ticks, the whole loop from t0, the first step chosen as scipy
    does. With controller ticks (``run_discrete``'s), one integration per
    interval from each tick, its first step the interval: at each tick it
    leaves the time in ``SLOT.time`` and the state in the sample's ``pan``
    ... ``tilt_rate`` and yields ``Request.NEED_TICK`` for the driver to put
    the held, applied torques in ``SLOT.held_pan``, ``held_tilt``; between
    ticks only the plant runs (``Request.NEED_PLANT``), and a rate past
    ``DIVERGED_RATE`` (``Status.DIVERGED``) stops it.

    Args:
        t0: Start time [s].
        t1: End time [s], > t0.
        y0: ``(pan, tilt, pan_rate, tilt_rate)`` at t0.
        rtol: Relative tolerance.
        atol: Absolute tolerance.
        ref: The run's :class:`~.layout.LoopRef` (its ``progress`` counts).
        chunk: Rows for accepted steps (``STEP_COLUMNS`` wide).
        ticks: Controller tick times [s] (empty: continuous control).
    """
    progress, sample = ref.arrays.progress, ref.arrays.sample
    held = ticks.shape[0] > 0
    code = _NEED_PLANT if held else _NEED_LOOP
    K = np.zeros((7, 4))
    y = y0.copy()
    f = np.empty(4)
    f1 = np.empty(4)
    y_stage = np.empty(4)
    y_new = np.empty(4)
    scale = np.empty(4)
    progress[:] = 0
    intervals = ticks.shape[0] if held else 1
    for k in range(intervals):
        start, end = t0, t1
        if held:
            start = ticks[k]
            end = ticks[k + 1] if k + 1 < intervals else t1
            ref.arrays.scratch[SLOT.time] = start
            sample[COLUMN.pan : COLUMN.tilt_rate + 1] = y
            yield Request.NEED_TICK.value  # the driver runs the controller
            if end <= start and k > 0:
                break  # a last tick at t1: its command is kept, not run
            end = max(end, np.nextafter(start, np.inf))
        if not _begin(start, y, ref, held):
            return
        yield code
        _derivative(y, ref, held, f)
        if held:
            h_abs = end - start  # solve_ivp's first_step
        else:  # scipy's select_initial_step (order 4 + 1)
            for j in range(4):
                scale[j] = atol + abs(y[j]) * rtol
            d0 = _rms_scaled(y, scale)
            d1 = _rms_scaled(f, scale)
            h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
            h0 = min(h0, end - start)
            for j in range(4):
                y_stage[j] = y[j] + h0 * f[j]
            if not _begin(start + h0, y_stage, ref, held):
                return
            yield code
            _derivative(y_stage, ref, held, f1)
            d2 = _rms_scaled(f1 - f, scale) / h0
            if d1 <= 1e-15 and d2 <= 1e-15:
                h1 = max(1e-6, h0 * 1e-3)
            else:
                h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
            h_abs = min(100.0 * h0, h1, end - start)
        t = start
        while t < end:
            min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
            h_abs = max(h_abs, min_step)
            rejected = False
            while True:
                if h_abs < min_step:
                    _stop(ref, Status.STEP_TOO_SMALL.value, t)
                    return
                t_new = min(t + h_abs, end)
                h = t_new - t
                h_abs = abs(h)
                K[0, :] = f
                for s in range(1, 7):
                    for j in range(4):
                        acc = 0.0
                        for m in range(s):
                            acc += K[m, j] * _A[s, m]
                        y_stage[j] = y[j] + acc * h
                    if not _begin(t + _C[s] * h, y_stage, ref, held):
                        return
                    yield code
                    _derivative(y_stage, ref, held, K[s])
                y_new[:] = y_stage  # the seventh stage is at y_new
                total = 0.0
                for j in range(4):
                    err = 0.0
                    for m in range(7):
                        err += K[m, j] * _E[m]
                    sc = atol + max(abs(y[j]), abs(y_new[j])) * rtol
                    r = err * h / sc
                    total += r * r
                error = math.sqrt(total / 4.0)
                if error < 1.0:
                    if error == 0.0:
                        factor = 10.0
                    else:
                        factor = min(10.0, 0.9 * error ** (-1.0 / 5.0))
                    if rejected:
                        factor = min(1.0, factor)
                    h_abs *= factor
                    break
                h_abs *= max(0.2, 0.9 * error ** (-1.0 / 5.0))
                rejected = True
            count = progress[PROGRESS.steps_in_chunk]
            if count == chunk.shape[0]:
                yield Request.CHUNK_FULL.value  # the driver keeps it
                count = 0
            row = chunk[count]
            row[0], row[1] = t, h
            row[2:6] = y
            Q = K.T @ _P
            row[6:22] = Q.ravel()
            progress[PROGRESS.steps_in_chunk] = count + 1
            t = t_new
            y[:] = y_new
            f[:] = K[6]
        if held and not (abs(y[2]) < DIVERGED_RATE and abs(y[3]) < DIVERGED_RATE):
            _stop(ref, Status.DIVERGED.value, end)
            return
