"""Dormand-Prince 5(4) as scipy's RK45 runs it, compiled, around the loop.

scipy's tableau (``RK45.A``, ``B``, ``C``, ``E``, ``P``, read from scipy),
error norm (RMS of the error over ``atol + rtol max(|y|, |y_new|)``), step
control (safety 0.9, factors 0.2 to 10, exponent -1/5, no growth after a
rejection), initial step (``select_initial_step``) and dense output, written as a numba
generator: it stops (yields 0) wherever the right-hand side needs
Pinocchio, whose calls the Python driver makes on the same arrays, so a step
pays no Python bookkeeping. Accepted steps are kept as
``(t, h, y (4), Q (4 x 4))`` rows, scipy's ``RkDenseOutput``; a full chunk
yields 1 for the driver to keep it. See ``docs/derivations.md`` §15.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy.integrate import RK45

from ..piecewise import DIVERGED_RATE
from .kernels import (
    W_HELD,
    W_TICK_STATE,
    W_TIME,
    arm_acceleration,
    prepare,
    prepare_plant,
    solve_arm,
)

__all__ = ["STEP_COLUMNS", "integrate"]

#: Columns of a step row: t, h, y (4), Q (4 x 4, row-major).
STEP_COLUMNS = 22
# Status slots: steps in the chunk, evaluations, error (0, 1 on the pan
# axis, 2 step too small).
S_COUNT, S_EVALUATIONS, S_ERROR = 0, 1, 2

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


@njit(cache=True, inline="always")
def _begin(t, y, table, io, held):
    """Pinocchio's inputs at (t, y): the whole loop, or the plant alone."""
    if held:
        prepare_plant(t, y, table, io)
        return True
    return prepare(t, y, table, io)


@njit(cache=True, inline="always")
def _derivative(y, io, limits, held, out):
    """``d/dt (pan, tilt, pan_rate, tilt_rate)`` once Pinocchio has run."""
    tau, mass, bias, work = io[6], io[7], io[8], io[9]
    if held:
        pan_acc, tilt_acc = solve_arm(work[W_HELD], work[W_HELD + 1], mass, bias)
    else:
        pan_acc, tilt_acc, _, _ = arm_acceleration(tau, mass, bias, limits)
    out[0], out[1], out[2], out[3] = y[2], y[3], pan_acc, tilt_acc


@njit(cache=True)
def integrate(t0, t1, y0, rtol, atol, table, io, chunk, status, ticks):
    """Integrate from t0 to t1 [s] (a generator; see the module).

    With no ticks, the whole loop from t0, the first step chosen as scipy
    does. With controller ticks (``run_discrete``'s), one integration per
    interval from each tick, its first step the interval: at each tick it
    leaves the state in ``work[W_TICK_STATE:]`` and yields 2 for the driver
    to put the held, applied torques in ``work[W_HELD:]``; between ticks
    only the plant runs (yields 3), and a rate past ``diverged`` (status
    error 3) stops it.

    Args:
        t0: Start time [s].
        t1: End time [s], > t0.
        y0: ``(pan, tilt, pan_rate, tilt_rate)`` at t0.
        rtol: Relative tolerance.
        atol: Absolute tolerance.
        table: The run's :class:`~.tables.LoopTable`.
        io: ``(qp, v, a, qp_plant, v_plant, a0, tau, mass, bias, work,
            target)``: Pinocchio's inputs (:func:`~.kernels.prepare`), the
            controller's ``data.tau``, the plant's ``data.M`` and
            ``data.tau``, and scratch.
        chunk: Rows for accepted steps (``STEP_COLUMNS`` wide).
        status: ``S_COUNT``, ``S_EVALUATIONS``, ``S_ERROR`` slots.
        ticks: Controller tick times [s] (empty: continuous control).
    """
    work = io[9]
    limits = table.torque_limits
    held = ticks.shape[0] > 0
    code = 3 if held else 0
    K = np.zeros((7, 4))
    y = y0.copy()
    f = np.empty(4)
    f1 = np.empty(4)
    y_stage = np.empty(4)
    y_new = np.empty(4)
    scale = np.empty(4)
    status[S_COUNT] = 0
    status[S_ERROR] = 0
    evaluations = 0
    intervals = ticks.shape[0] if held else 1
    for k in range(intervals):
        start, end = t0, t1
        if held:
            start = ticks[k]
            end = ticks[k + 1] if k + 1 < intervals else t1
            work[W_TIME] = start
            work[W_TICK_STATE : W_TICK_STATE + 4] = y
            yield 2  # the driver runs the controller and holds its torque
            if end <= start and k > 0:
                break  # a last tick at t1: its command is kept, not run
            end = max(end, np.nextafter(start, np.inf))
        if not _begin(start, y, table, io, held):
            status[S_ERROR] = 1
            status[S_EVALUATIONS] = evaluations
            return
        yield code
        _derivative(y, io, limits, held, f)
        evaluations += 1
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
            if not _begin(start + h0, y_stage, table, io, held):
                status[S_ERROR] = 1
                status[S_EVALUATIONS] = evaluations
                return
            yield code
            _derivative(y_stage, io, limits, held, f1)
            evaluations += 1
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
                    status[S_ERROR] = 2
                    work[W_TIME] = t
                    status[S_EVALUATIONS] = evaluations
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
                    if not _begin(t + _C[s] * h, y_stage, table, io, held):
                        status[S_ERROR] = 1
                        status[S_EVALUATIONS] = evaluations
                        return
                    yield code
                    _derivative(y_stage, io, limits, held, K[s])
                y_new[:] = y_stage  # the seventh stage is at y_new
                evaluations += 6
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
            if status[S_COUNT] == chunk.shape[0]:
                yield 1  # the driver keeps the full chunk
                status[S_COUNT] = 0
            row = chunk[status[S_COUNT]]
            row[0], row[1] = t, h
            row[2:6] = y
            Q = K.T @ _P
            row[6:22] = Q.ravel()
            status[S_COUNT] += 1
            t = t_new
            y[:] = y_new
            f[:] = K[6]
        if held and not (abs(y[2]) < DIVERGED_RATE and abs(y[3]) < DIVERGED_RATE):
            status[S_ERROR] = 3
            work[W_TIME] = end
            status[S_EVALUATIONS] = evaluations
            return
    status[S_EVALUATIONS] = evaluations
