"""The joint stops' events on the compiled path: detection and root search.

The compiled integrator (:mod:`.dp5`) ends a segment where an event
function changes sign across an accepted step, as ``solve_ivp`` does
(``find_active_events``), and locates it on the step's dense output with
Brent's method as scipy's ``brentq`` runs it (``xtol = rtol = 4 eps``).
The search is a state machine (:func:`brent_start`, :func:`brent_next`): an
event function that needs the loop (a held joint's reaction) is evaluated
by the generator between calls, with the Pinocchio calls the driver makes.
The plant's law at the stops is ``dynamics.stop_formulas``'s.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..stops import RELEASE_TOLERANCE
from .layout import PROGRESS, SLOT, Status

__all__ = [
    "CONTACT",
    "EVENT_COLUMNS",
    "IMPACT",
    "KIND_NAMES",
    "RELEASE",
    "active",
    "armed",
    "brent_next",
    "brent_start",
    "event_side",
    "event_value",
    "record_event",
    "stop_position",
]

#: Columns of a stop event row: time [s], joint (0 pan, 1 tilt), kind
#: (:class:`EventKind`), speed [rad/s].
EVENT_COLUMNS = 4

#: scipy's ``solve_event_equation`` tolerances: ``4 * EPS`` in x and relative.
_TOLERANCE = 4.0 * np.finfo(float).eps
#: Brent's method's iteration limit (scipy's ``brentq`` default).
_MAX_ITERATIONS = 100


#: Codes of an event row's kind, and their names (``stops.StopEvent.kind``).
IMPACT, CONTACT, RELEASE = 0.0, 1.0, 2.0
KIND_NAMES = ("impact", "contact", "release")


@njit(cache=True, inline="always")
def stop_position(stops, joint, side):
    """The position [rad] of a joint's stop on a side (+1 upper, -1 lower).

    ``stops`` is ``(pan_lower, pan_upper, tilt_lower, tilt_upper)``.
    """
    return stops[2 * joint + (1 if side > 0.0 else 0)]


@njit(cache=True, inline="always")
def active(g_old, g_new, direction):
    """True if the event fired across the step (``find_active_events``)."""
    up = g_old <= 0.0 and g_new >= 0.0
    down = g_old >= 0.0 and g_new <= 0.0
    if direction > 0.0:
        return up
    if direction < 0.0:
        return down
    return up or down


# The search's state: xpre, xcur, xblk, fpre, fcur, fblk, spre, scur, phase,
# iterations.
_XPRE, _XCUR, _XBLK, _FPRE, _FCUR, _FBLK, _SPRE, _SCUR, _PHASE, _COUNT = range(10)


@njit(cache=True)
def brent_start(state, a, b):
    """Begin a search for the root in [a, b]; the first abscissa to evaluate.

    Args:
        state: A float array of 10, the search's state.
        a: The bracket's left end [s] (the step's start).
        b: Its right end [s] (the step's end).
    """
    state[:] = 0.0
    state[_XPRE], state[_XCUR] = a, b
    return a


@njit(cache=True)
def brent_next(state, value):
    """Take the event function's value at the last abscissa; the next one.

    Returns:
        ``(x, done)``: with ``done`` x is the root (or the best estimate
        after ``_MAX_ITERATIONS``); otherwise evaluate at x and call again.
        If the bracket's ends have one sign, x is the right end (the event
        fired at the step's end, as ``find_active_events`` saw it).
    """
    phase = state[_PHASE]
    if phase == 0.0:  # f(xa) came
        state[_FPRE], state[_PHASE] = value, 1.0
        return state[_XCUR], False
    if phase == 1.0:  # f(xb) came
        state[_FCUR], state[_PHASE] = value, 2.0
        if state[_FPRE] == 0.0:
            return state[_XPRE], True
        if value == 0.0:
            return state[_XCUR], True
        if math.copysign(1.0, state[_FPRE]) == math.copysign(1.0, value):
            return state[_XCUR], True
    else:
        state[_FCUR] = value
    return _iterate(state)


@njit(cache=True)
def _iterate(state):
    """One iteration of scipy's ``brentq`` (its C loop body), with f(xcur) in."""
    xpre, xcur, xblk = state[_XPRE], state[_XCUR], state[_XBLK]
    fpre, fcur, fblk = state[_FPRE], state[_FCUR], state[_FBLK]
    spre, scur = state[_SPRE], state[_SCUR]
    if fpre != 0.0 and fcur != 0.0 and (fpre < 0.0) != (fcur < 0.0):
        xblk, fblk = xpre, fpre
        spre = scur = xcur - xpre
    if abs(fblk) < abs(fcur):
        xpre, xcur, xblk = xcur, xblk, xcur
        fpre, fcur, fblk = fcur, fblk, fcur
    delta = (_TOLERANCE + _TOLERANCE * abs(xcur)) / 2.0
    sbis = (xblk - xcur) / 2.0
    if fcur == 0.0 or abs(sbis) < delta or state[_COUNT] >= _MAX_ITERATIONS:
        return xcur, True
    if abs(spre) > delta and abs(fcur) < abs(fpre):
        if xpre == xblk:  # interpolate
            stry = -fcur * (xcur - xpre) / (fcur - fpre)
        else:  # extrapolate
            dpre = (fpre - fcur) / (xpre - xcur)
            dblk = (fblk - fcur) / (xblk - xcur)
            stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
        if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
            spre, scur = scur, stry  # a good short step
        else:
            spre = scur = sbis
    else:
        spre = scur = sbis
    xpre, fpre = xcur, fcur
    if abs(scur) > delta:
        xcur += scur
    else:
        xcur += delta if sbis > 0.0 else -delta
    state[_XPRE], state[_XCUR], state[_XBLK] = xpre, xcur, xblk
    state[_FPRE], state[_FCUR], state[_FBLK] = fpre, fcur, fblk
    state[_SPRE], state[_SCUR] = spre, scur
    state[_COUNT] += 1.0
    return xcur, False


@njit(cache=True)
def record_event(ref, events, t, joint, kind, speed):
    """Add a stop event row; False (and ``Status.CHATTER``) past the limit."""
    progress = ref.arrays.progress
    n = progress[PROGRESS.stop_events]
    if n >= events.shape[0]:
        progress[PROGRESS.status] = Status.CHATTER.value
        ref.arrays.scratch[SLOT.time] = t
        return False
    events[n, 0], events[n, 1], events[n, 2], events[n, 3] = t, joint, kind, speed
    progress[PROGRESS.stop_events] = n + 1
    return True


@njit(cache=True)
def event_value(event, y, scratch, stops, depth):
    """An event function at the state y (its loop evaluated for a release).

    Events 0-3: the pan's upper, lower, the tilt's upper, lower stop being
    reached (``q_i - stop - side * depth``, ``contact_depth``); 4, 5: the
    held pan's, tilt's ``holding`` plus ``RELEASE_TOLERANCE`` (Eq. S5).
    """
    if event >= 4:
        joint = event - 4
        return scratch[SLOT.holding_pan + joint] + RELEASE_TOLERANCE
    joint, side = event // 2, event_side(event)
    return y[joint] - stop_position(stops, joint, side) - side * depth


@njit(cache=True, inline="always")
def event_side(event):
    """The stop's side of a reaching event (+1 upper, -1 lower); 0 a release."""
    if event >= 4:
        return 0.0
    return 1.0 if event % 2 == 0 else -1.0


@njit(cache=True)
def armed(event, stops, side):
    """Whether the event is watched in the mode (``hybrid``'s ``_events``)."""
    if event >= 4:
        return side[event - 4] != 0.0
    joint = event // 2
    return side[joint] == 0.0 and math.isfinite(
        stop_position(stops, joint, event_side(event))
    )
