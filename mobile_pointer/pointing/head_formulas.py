"""A real head's pointing IK in plain ``math``: closed form, or Newton's method.

:class:`~mobile_pointer.pointing.head_ik.HeadPointingIK` calls these and the
compiled loop (``simulation.fast``) compiles the same functions with numba.
The head's chain, read once from the reduced Pinocchio model
(``PointingChain.head_geometry``), is one flat sequence of ``HEAD_SIZE``
floats (:func:`head_chain`; a tuple in Python, an array compiled): the
joints' placements and axes and the pointing ray in the tilt link. Closed
form where the pointing axis is square to the tilt axis (:func:`head_closed`,
then one Newton step), else Newton's method (:func:`head_newton`); rates and
accelerations by implicit differentiation (:func:`head_rates`). The
derivation: ``docs/derivations.md`` §12.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from .formulas import MIN_HORIZONTAL_DISTANCE, wrap_angle
from .head_chain_formulas import (
    A1,
    A2,
    CLOSED,
    P2,
    R2,
    S1,
    S2,
    C,
    U,
    cross3,
    dot3,
    head_guess,
    head_target,
    head_tilt_link,
    rotate,
    rotate_back,
    solve_2x2,
    turn,
    vector,
)

_TOLERANCE = 1e-12  # [rad] of the pointing axis (Newton's method)
_MAX_ITERATIONS = 30

__all__ = [
    "head_closed",
    "head_newton",
    "head_polish",
    "head_rates",
    "head_reference",
    "head_tilt_for",
]


def head_tilt_for(
    chain: Sequence[float], t: tuple[float, float, float], pan: float
) -> tuple[bool, float]:
    """The tilt that puts the target on the ray, at this pan (closed form)."""
    a1, a2, p2 = vector(chain, A1), vector(chain, A2), vector(chain, P2)
    c, u = vector(chain, C), vector(chain, U)
    t1 = turn(a1, -pan, t)
    w = rotate_back(chain, R2, (t1[0] - p2[0], t1[1] - p2[1], t1[2] - p2[2]))
    # |W| = |c + s u|: the ray's point at the target's distance from the
    # tilt link's origin, s > 0 (towards the target).
    cu = dot3(c, u)
    disc = cu * cu - dot3(c, c) + dot3(w, w)
    if disc < 0.0:
        return False, 0.0
    s = -cu + math.sqrt(disc)
    if s <= 0.0:
        return False, 0.0
    v = (c[0] + s * u[0], c[1] + s * u[1], c[2] + s * u[2])
    wa, va = dot3(a2, w), dot3(a2, v)
    wp = (w[0] - wa * a2[0], w[1] - wa * a2[1], w[2] - wa * a2[2])
    vp = (v[0] - va * a2[0], v[1] - va * a2[1], v[2] - va * a2[2])
    if dot3(vp, vp) < MIN_HORIZONTAL_DISTANCE**2:  # the target on the tilt axis
        return False, 0.0
    # Rot(a2, tilt) v_perp = w_perp: the angle from v_perp to w_perp about a2.
    return True, math.atan2(dot3(a2, cross3(vp, wp)), dot3(vp, wp))


def head_closed(
    chain: Sequence[float],
    t: tuple[float, float, float],
    near_pan: float,
    near_tilt: float,
) -> tuple[bool, float, float]:
    """Pan and tilt in closed form (a2 . u = 0), the solution nearest a given one.

    Rotation about the tilt axis keeps a point's component along it, so
    ``a2 . W(pan) = a2 . c``: with b = R2 a2, ``alpha cos(pan) + beta
    sin(pan) = gamma``, two pans; for each, the ray's point at the target's
    distance (s > 0) and the tilt that turns it onto the target.

    Args:
        chain: The head's chain (``chain[CLOSED]`` = 1).
        t: The target in the pan joint's parent frame (:func:`head_target`).
        near_pan: Of the two solutions, the one nearest (near_pan,
            near_tilt) is taken (the previous solution, or the guess).
        near_tilt: See near_pan.

    Returns:
        ``(found, pan, tilt)``; not found with the target on (or within 1e-6
        m of) the pan axis, or inside the camera's offset.
    """
    a1, a2, p2, c = (
        vector(chain, A1),
        vector(chain, A2),
        vector(chain, P2),
        vector(chain, C),
    )
    b = rotate(chain, R2, a2)
    a1t, a1b = dot3(a1, t), dot3(a1, b)
    alpha = dot3(b, t) - a1b * a1t
    beta = -dot3(b, cross3(a1, t))
    gamma = dot3(a2, c) + dot3(b, p2) - a1b * a1t
    r = math.sqrt(alpha * alpha + beta * beta)
    if r < MIN_HORIZONTAL_DISTANCE or abs(gamma) > r:
        return False, near_pan, near_tilt
    phase = math.atan2(beta, alpha)
    spread = math.acos(min(1.0, max(-1.0, gamma / r)))
    found, best_pan, best_tilt, best = False, near_pan, near_tilt, math.inf
    for k in range(2):
        pan = wrap_angle(phase + spread if k == 0 else phase - spread)
        ok, tilt = head_tilt_for(chain, t, pan)
        if ok:
            dp, dt = wrap_angle(pan - near_pan), tilt - near_tilt
            distance = dp * dp + dt * dt
            if distance < best:
                found, best_pan, best_tilt, best = True, pan, tilt, distance
    return found, best_pan, best_tilt


def head_polish(
    chain: Sequence[float], t: tuple[float, float, float], pan: float, tilt: float
) -> tuple[float, float]:
    """One Newton step from (pan, tilt), undamped (near the solution)."""
    c, s1, s2 = vector(chain, C), vector(chain, S1), vector(chain, S2)
    _, t2, along_pan, along_tilt = head_tilt_link(chain, t, pan, tilt)
    p = (t2[0] - c[0], t2[1] - c[1], t2[2] - c[2])
    ok, step_pan, step_tilt = solve_2x2(
        dot3(s1, along_pan),
        dot3(s1, along_tilt),
        dot3(s2, along_pan),
        dot3(s2, along_tilt),
        -dot3(s1, p),
        -dot3(s2, p),
    )
    if not ok:
        return pan, tilt
    return pan + step_pan, tilt + step_tilt


def head_newton(
    chain: Sequence[float], t: tuple[float, float, float], pan: float, tilt: float
) -> tuple[bool, float, float]:
    """Pan and tilt by Newton's method from (pan, tilt) (any geometry).

    Steps ``-B^-1 r`` on ``r = S (T2 - c)`` (S across u), at most 0.5 rad,
    until ``|r| <= 1e-12 |T2 - c|``, within 30 iterations; landing with the
    axis pointing away, once more from (pan + pi, -tilt).

    Returns:
        ``(converged, pan, tilt)``.
    """
    c, u = vector(chain, C), vector(chain, U)
    s1, s2 = vector(chain, S1), vector(chain, S2)
    flipped = False
    for _ in range(_MAX_ITERATIONS):
        _, t2, along_pan, along_tilt = head_tilt_link(chain, t, pan, tilt)
        p = (t2[0] - c[0], t2[1] - c[1], t2[2] - c[2])
        distance = math.sqrt(dot3(p, p))
        r1, r2 = dot3(s1, p), dot3(s2, p)
        if distance > 0.0 and math.sqrt(r1 * r1 + r2 * r2) <= _TOLERANCE * distance:
            if dot3(u, p) > 0.0:
                return True, pan, tilt
            if flipped:  # pointing away on both branches
                return False, pan, tilt
            pan, tilt, flipped = pan + math.pi, -tilt, True
            continue
        ok, step_pan, step_tilt = solve_2x2(
            dot3(s1, along_pan),
            dot3(s1, along_tilt),
            dot3(s2, along_pan),
            dot3(s2, along_tilt),
            -r1,
            -r2,
        )
        if not ok:
            return False, pan, tilt
        # Damped: no step longer than 0.5 rad (Newton overshoots far away).
        scale = min(1.0, 0.5 / max(max(abs(step_pan), abs(step_tilt)), 1e-300))
        pan += scale * step_pan
        tilt += scale * step_tilt
    return False, pan, tilt


def head_rates(
    chain: Sequence[float],
    t: tuple[float, float, float],
    t_rate: tuple[float, float, float],
    t_acc: tuple[float, float, float],
    pan: float,
    tilt: float,
) -> tuple[bool, float, float, float, float]:
    """Pan and tilt rates and accelerations by implicit differentiation.

    Along the motion ``S (T2 - c) = 0``, so ``S T2' = 0`` and ``S T2'' = 0``
    with ``T2' = B q'_arm + T2'|(arm still)`` and ``T2'' = B q''_arm +
    T2''|(arm acceleration 0)``: two 2 x 2 solves with the same B.

    Args:
        chain: The head's chain.
        t: The target in the pan joint's parent frame, ``t_rate``, ``t_acc``
            its derivatives (:func:`head_target`).
        t_rate: See t.
        t_acc: See t.
        pan: The solution [rad].
        tilt: The solution [rad].

    Returns:
        ``(solved, pan_rate, tilt_rate, pan_acc, tilt_acc)``; not solved
        where B is singular.
    """
    a1, a2 = vector(chain, A1), vector(chain, A2)
    s1, s2 = vector(chain, S1), vector(chain, S2)
    t1, t2, cp, ct = head_tilt_link(chain, t, pan, tilt)
    b11, b12, b21, b22 = dot3(s1, cp), dot3(s1, ct), dot3(s2, cp), dot3(s2, ct)
    q1_rate = turn(a1, -pan, t_rate)
    still = turn(a2, -tilt, rotate_back(chain, R2, q1_rate))
    ok, pan_rate, tilt_rate = solve_2x2(
        b11, b12, b21, b22, -dot3(s1, still), -dot3(s2, still)
    )
    if not ok:
        return False, 0.0, 0.0, 0.0, 0.0
    # T1' = -pan' a1 x T1 + Q1 T';  T2' = -tilt' a2 x T2 + Q2 R2^T T1'.
    k1 = cross3(a1, t1)
    t1_rate = (
        q1_rate[0] - pan_rate * k1[0],
        q1_rate[1] - pan_rate * k1[1],
        q1_rate[2] - pan_rate * k1[2],
    )
    q2_rate = turn(a2, -tilt, rotate_back(chain, R2, t1_rate))
    k2 = cross3(a2, t2)
    t2_rate = (
        q2_rate[0] - tilt_rate * k2[0],
        q2_rate[1] - tilt_rate * k2[1],
        q2_rate[2] - tilt_rate * k2[2],
    )
    # With the arm's accelerations zero:
    # T1'' = -pan' a1 x T1' - pan' a1 x Q1 T' + Q1 T'',
    # T2'' = -tilt' a2 x T2' - tilt' a2 x Q2 R2^T T1' + Q2 R2^T T1''.
    m1, n1, q1_acc = cross3(a1, t1_rate), cross3(a1, q1_rate), turn(a1, -pan, t_acc)
    t1_acc = (
        q1_acc[0] - pan_rate * (m1[0] + n1[0]),
        q1_acc[1] - pan_rate * (m1[1] + n1[1]),
        q1_acc[2] - pan_rate * (m1[2] + n1[2]),
    )
    m2, n2 = cross3(a2, t2_rate), cross3(a2, q2_rate)
    q2_acc = turn(a2, -tilt, rotate_back(chain, R2, t1_acc))
    rest = (
        q2_acc[0] - tilt_rate * (m2[0] + n2[0]),
        q2_acc[1] - tilt_rate * (m2[1] + n2[1]),
        q2_acc[2] - tilt_rate * (m2[2] + n2[2]),
    )
    ok, pan_acc, tilt_acc = solve_2x2(
        b11, b12, b21, b22, -dot3(s1, rest), -dot3(s2, rest)
    )
    return ok, pan_rate, tilt_rate, pan_acc, tilt_acc


def head_reference(
    chain: Sequence[float],
    target: tuple[float, float, float, float, float, float, float, float, float],
    platform: tuple[float, float, float, float, float, float, float],
    previous_pan: float,
    previous_tilt: float,
    has_previous: bool,
) -> tuple[float, float, float, float, float, float, float]:
    """A real head's desired pan and tilt with their rates and accelerations.

    Branch: the solution nearest the previous one (Newton's method warm
    started from it), the first time the one nearest the target's azimuth
    and elevation (``head_guess``), the axis pointing towards the target.
    Where no pan and tilt point at it (on the pan axis, say), the
    reference holds the previous pan (the guess's without one), asks for
    the target's elevation, and stays still.

    Args:
        chain: The head's chain.
        target: ``(x, y, z, vx, vy, vz, ax, ay, az)`` in the world.
        platform: ``(x, y, heading, speed, yaw_rate, acceleration,
            yaw_acceleration)``.
        previous_pan: The previous solution [rad] (if ``has_previous``).
        previous_tilt: See previous_pan.
        has_previous: Whether there is one.

    Returns:
        ``(solved, pan, tilt, pan_rate, tilt_rate, pan_acc, tilt_acc)``:
        solved 1.0, or 0.0 out of reach; pan wrapped to (-pi, pi].
    """
    t, t_rate, t_acc = head_target(chain, target, platform)
    guess_pan, guess_tilt = head_guess(chain, t)
    if chain[CLOSED] > 0.0:
        near_pan, near_tilt = guess_pan, guess_tilt
        if has_previous:
            near_pan, near_tilt = previous_pan, previous_tilt
        ok, pan, tilt = head_closed(chain, t, near_pan, near_tilt)
        if ok:  # exact where a2 . u = 0, within a2 . u of it else: one step
            pan, tilt = head_polish(chain, t, pan, tilt)
    else:
        ok, pan, tilt = False, guess_pan, guess_tilt
        if has_previous:
            ok, pan, tilt = head_newton(chain, t, previous_pan, previous_tilt)
        if not ok:
            ok, pan, tilt = head_newton(chain, t, guess_pan, guess_tilt)
    pan_rate = tilt_rate = pan_acc = tilt_acc = 0.0
    if ok:
        ok, pan_rate, tilt_rate, pan_acc, tilt_acc = head_rates(
            chain, t, t_rate, t_acc, pan, tilt
        )
    if not ok:
        held = previous_pan if has_previous else guess_pan
        return 0.0, wrap_angle(held), guess_tilt, 0.0, 0.0, 0.0, 0.0
    return 1.0, wrap_angle(pan), tilt, pan_rate, tilt_rate, pan_acc, tilt_acc
