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

from ...dynamics.stop_formulas import contact_depth, impact_rates
from ..piecewise import DIVERGED_RATE
from ..samples import COLUMN
from ..stops import IMPACT_SPEED, RELEASE_TOLERANCE
from .events import (
    CONTACT,
    IMPACT,
    RELEASE,
    active,
    armed,
    brent_next,
    brent_start,
    event_side,
    event_value,
    record_event,
    stop_position,
)
from .kernels import begin, derivative, prepare_plant
from .layout import PROGRESS, SLOT, Request, Status
from .rows import FIRST_COLUMN, SIDE_COLUMN, STEP_COLUMNS, dense_row

__all__ = ["STEP_COLUMNS", "integrate"]

_NEED_LOOP, _NEED_PLANT = Request.NEED_LOOP.value, Request.NEED_PLANT.value
_IMPACT, _CONTACT, _RELEASE = IMPACT, CONTACT, RELEASE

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
def _stop(ref, status, t):
    """End the integration with ``status`` at time t [s]."""
    ref.arrays.progress[PROGRESS.status] = status
    ref.arrays.scratch[SLOT.time] = t


@njit(cache=True)
def integrate(t0, t1, y0, rtol, atol, ref, chunk, ticks, stops, events):
    """Integrate from t0 to t1 [s] (a generator; see the module).

    With no ticks, the whole loop from t0, the first step chosen as scipy
    does. With controller ticks (``run_discrete``'s), one integration per
    interval from each tick, its first step the interval: at each tick it
    leaves the time in ``SLOT.time`` and the state in the sample's ``pan``
    ... ``tilt_rate`` and yields ``Request.NEED_TICK`` for the driver to put
    the held, applied torques in ``SLOT.held_pan``, ``held_tilt``; between
    ticks only the plant runs (``Request.NEED_PLANT``), and a rate past
    ``DIVERGED_RATE`` (``Status.DIVERGED``) stops it.

    With stops, the plant is integrated through its modes as the reference
    path's ``hybrid.HybridPlant`` does: segments ended by events located on
    the dense output (:mod:`.events`), impacts (Eq. S4), releases and resting
    contacts settled at each segment's start.

    Args:
        t0: Start time [s].
        t1: End time [s], > t0.
        y0: ``(pan, tilt, pan_rate, tilt_rate)`` at t0.
        rtol: Relative tolerance.
        atol: Absolute tolerance.
        ref: The run's :class:`~.layout.LoopRef` (its ``progress`` counts).
        chunk: Rows for accepted steps (``STEP_COLUMNS`` wide).
        ticks: Controller tick times [s] (empty: continuous control).
        stops: ``(pan_lower, pan_upper, tilt_lower, tilt_upper)`` [rad]
            (infinite: none on that side), or empty: no stops.
        events: Rows for the stop events (``EVENT_COLUMNS`` wide); more
            than it holds ends the run with ``Status.CHATTER``.
    """
    arrays = ref.arrays
    progress, sample, scratch = arrays.progress, arrays.sample, arrays.scratch
    held = ticks.shape[0] > 0
    has_stops = stops.shape[0] > 0
    depth = contact_depth(atol)
    code = _NEED_PLANT if held else _NEED_LOOP
    K = np.zeros((7, 4))
    y = y0.copy()
    f = np.empty(4)
    f1 = np.empty(4)
    y_stage = np.empty(4)
    y_new = np.empty(4)
    scale = np.empty(4)
    g_old = np.zeros(6)
    g_new = np.zeros(6)
    search = np.zeros(10)
    side = np.zeros(2)  # the mode, mirrored in SLOT.side_pan, side_tilt
    pending = np.zeros((2, 3))  # impacts to apply: joint, side, stop [rad]
    progress[:] = 0
    scratch[SLOT.side_pan] = scratch[SLOT.side_tilt] = 0.0
    intervals = ticks.shape[0] if held else 1
    for k in range(intervals):
        start, end = t0, t1
        if held:
            start = ticks[k]
            end = ticks[k + 1] if k + 1 < intervals else t1
            scratch[SLOT.time] = start
            sample[COLUMN.pan : COLUMN.tilt_rate + 1] = y
            yield Request.NEED_TICK.value  # the driver runs the controller
            if end <= start and k > 0:
                break  # a last tick at t1: its command is kept, not run
            end = max(end, np.nextafter(start, np.inf))
        t = start
        n_pending = 0
        released = -1
        if has_stops and k == 0:  # a joint at its stop, at rest or into it
            for joint in range(2):
                for s in (1.0, -1.0):
                    limit = stop_position(stops, joint, s)
                    if (
                        math.isfinite(limit)
                        and s * (y[joint] - limit) >= 0.0
                        and s * y[2 + joint] >= 0.0
                    ):
                        pending[n_pending, 0] = joint
                        pending[n_pending, 1], pending[n_pending, 2] = s, limit
                        n_pending += 1
        while True:  # one segment: a fixed mode, from t
            if has_stops:
                for p in range(n_pending):  # Eq. S4, then held
                    joint = int(pending[p, 0])
                    speed = abs(y[2 + joint])
                    y[joint] = pending[p, 2]
                    prepare_plant(t, y, ref)
                    yield _NEED_PLANT
                    mass = arrays.mass
                    y[2], y[3] = impact_rates(
                        mass[3, 3],
                        mass[3, 4],
                        mass[4, 4],
                        y[2],
                        y[3],
                        joint,
                        side[1 - joint] != 0.0,
                    )
                    side[joint] = pending[p, 1]
                    scratch[SLOT.side_pan + joint] = side[joint]
                    kind = _IMPACT if speed >= IMPACT_SPEED else _CONTACT
                    if not record_event(ref, events, t, joint, kind, speed):
                        return
                n_pending = 0
                # Settle the mode (hybrid's _settle): release the held joints
                # whose stop would pull, hold the resting ones pushed into it.
                for _ in range(4):
                    while side[0] != 0.0 or side[1] != 0.0:
                        if not begin(t, y, ref, held):
                            return
                        yield code
                        derivative(y, ref, held, f1)
                        joint = -1
                        least = 0.0
                        for j in range(2):
                            value = scratch[SLOT.holding_pan + j]
                            if side[j] != 0.0 and (joint < 0 or value < least):
                                joint, least = j, value
                        if least >= -RELEASE_TOLERANCE:
                            break
                        side[joint] = 0.0
                        scratch[SLOT.side_pan + joint] = 0.0
                        if not record_event(ref, events, t, joint, _RELEASE, 0.0):
                            return
                    holds = False
                    for joint in range(2):
                        if side[joint] != 0.0 or joint == released:
                            continue
                        for s in (1.0, -1.0):
                            limit = stop_position(stops, joint, s)
                            if not (y[joint] == limit and y[2 + joint] == 0.0):
                                continue
                            if not begin(t, y, ref, held):
                                return
                            yield code
                            derivative(y, ref, held, f1)
                            if s * f1[2 + joint] > 0.0:
                                side[joint] = s
                                scratch[SLOT.side_pan + joint] = s
                                holds = True
                                if not record_event(
                                    ref, events, t, joint, _CONTACT, 0.0
                                ):
                                    return
                    if not holds:
                        break
                released = -1
            if t >= end:
                break
            if not begin(t, y, ref, held):
                return
            yield code
            derivative(y, ref, held, f)
            if has_stops:
                for e in range(6):
                    if armed(e, stops, side):
                        g_old[e] = event_value(e, y, scratch, stops, depth)
            if held:
                h_abs = end - t  # solve_ivp's first_step: the time left
            else:  # scipy's select_initial_step (order 4 + 1)
                for j in range(4):
                    scale[j] = atol + abs(y[j]) * rtol
                d0 = _rms_scaled(y, scale)
                d1 = _rms_scaled(f, scale)
                h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
                h0 = min(h0, end - t)
                for j in range(4):
                    y_stage[j] = y[j] + h0 * f[j]
                if not begin(t + h0, y_stage, ref, held):
                    return
                yield code
                derivative(y_stage, ref, held, f1)
                d2 = _rms_scaled(f1 - f, scale) / h0
                if d1 <= 1e-15 and d2 <= 1e-15:
                    h1 = max(1e-6, h0 * 1e-3)
                else:
                    h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
                h_abs = min(100.0 * h0, h1, end - t)
            first = 1.0
            fired = -1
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
                        if not begin(t + _C[s] * h, y_stage, ref, held):
                            return
                        yield code
                        derivative(y_stage, ref, held, K[s])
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
                row[SIDE_COLUMN], row[SIDE_COLUMN + 1] = side[0], side[1]
                row[FIRST_COLUMN] = first
                first = 0.0
                progress[PROGRESS.steps_in_chunk] = count + 1
                if has_stops:  # the events across the step (solve_ivp's)
                    root = t_new
                    for e in range(6):  # the holdings are the last stage's
                        if armed(e, stops, side):
                            g_new[e] = event_value(e, y_new, scratch, stops, depth)
                    for e in range(6):
                        direction = -1.0 if e >= 4 else event_side(e)
                        if not (
                            armed(e, stops, side)
                            and active(g_old[e], g_new[e], direction)
                        ):
                            continue
                        x = brent_start(search, t, t_new)
                        done = False
                        while not done:  # the root on the dense output
                            dense_row(row, x, y_stage)
                            if e >= 4:
                                if not begin(x, y_stage, ref, held):
                                    return
                                yield code
                                derivative(y_stage, ref, held, f1)
                            value = event_value(e, y_stage, scratch, stops, depth)
                            x, done = brent_next(search, value)
                        if fired < 0 or x < root:
                            fired, root = e, x
                    if fired >= 0:
                        t = root
                        dense_row(row, root, y)
                        break
                    for e in range(6):
                        g_old[e] = g_new[e]
                t = t_new
                y[:] = y_new
                f[:] = K[6]
            if fired < 0:
                break  # the interval's end
            if fired >= 4:  # a release
                joint = fired - 4
                side[joint] = 0.0
                scratch[SLOT.side_pan + joint] = 0.0
                if not record_event(ref, events, t, joint, _RELEASE, 0.0):
                    return
                released = joint
            else:
                pending[0, 0] = fired // 2
                pending[0, 1] = event_side(fired)
                pending[0, 2] = stop_position(stops, fired // 2, pending[0, 1])
                n_pending = 1
        if held and not (abs(y[2]) < DIVERGED_RATE and abs(y[3]) < DIVERGED_RATE):
            _stop(ref, Status.DIVERGED.value, end)
            return
