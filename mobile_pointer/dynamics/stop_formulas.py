"""The plant's law at its joint stops, in scalars (Eqs. S2-S5).

With the platform's motion prescribed the arm obeys ``M q'' + h = tau +
lambda`` (Eq. S1, ``docs/derivations.md``, "Joint stops"), ``M`` the 2 x 2
arm block ``(m11, m12; m12, m22)`` of the plant's mass matrix and
``lambda`` the stops' reactions. A joint's mode is a side: 0.0 free, +1.0
held at its upper stop, -1.0 at its lower one. The reference loop
(``simulation.stops``, ``hybrid``) calls these functions and the compiled
loop (``simulation.fast``) compiles the same ones with numba.
"""

from __future__ import annotations

__all__ = ["contact_depth", "held_accelerations", "holding", "impact_rates"]


def contact_depth(atol: float) -> float:
    """How far past its stop [rad] a free joint is when its contact is found.

    The contact event's function is ``q_i - stop - side * depth``, zero half
    the integrator's absolute tolerance beyond the stop, not on it: a joint
    just released on its stop (exactly on it) starts the next segment
    ``depth`` away from the event, which then finds the joint's next
    contact, not the instant it left (where ``brentq`` would stop at the
    bracket's end, and the joint would be released and held there forever).
    The contact is located to the integrator's tolerance, as the stop's
    position is, and the impact puts the joint exactly on its stop.

    Args:
        atol: The integrator's absolute tolerance (``simulation.atol``).
    """
    return 0.5 * atol


def held_accelerations(
    m11: float,
    m12: float,
    m22: float,
    free_pan: float,
    free_tilt: float,
    side_pan: float,
    side_tilt: float,
) -> tuple[float, float, float, float]:
    """The accelerations with the held joints at rest, and the reactions.

    Args:
        m11: ``M`` pan-pan [kg m^2].
        m12: ``M`` pan-tilt [kg m^2].
        m22: ``M`` tilt-tilt [kg m^2].
        free_pan: The pan's acceleration without stops, ``M^-1 (tau - h)``
            [rad/s^2].
        free_tilt: The tilt's [rad/s^2].
        side_pan: The pan's mode (0 free, +1 upper stop, -1 lower).
        side_tilt: The tilt's mode.

    Returns:
        ``(pan_acc, tilt_acc, lambda_pan, lambda_tilt)`` [rad/s^2, N m]:
        a held joint's acceleration is zero, the free one's is ``(tau -
        h)_j / M_jj`` (Eq. S2), the held one's reaction ``M_ij q_j'' - (tau
        - h)_i`` (Eq. S3); both held: ``lambda = -(tau - h)``; none held:
        the free accelerations and no reaction.
    """
    force_pan = m11 * free_pan + m12 * free_tilt  # tau - h = M a_free
    force_tilt = m12 * free_pan + m22 * free_tilt
    if side_pan != 0.0 and side_tilt != 0.0:
        return 0.0, 0.0, -force_pan, -force_tilt
    if side_pan != 0.0:
        tilt_acc = force_tilt / m22
        return 0.0, tilt_acc, m12 * tilt_acc - force_pan, 0.0
    if side_tilt != 0.0:
        pan_acc = force_pan / m11
        return pan_acc, 0.0, 0.0, m12 * pan_acc - force_tilt
    return free_pan, free_tilt, 0.0, 0.0


def holding(diagonal: float, side: float, reaction: float) -> float:
    """A held joint's ``-side * lambda_i / M_ii`` [rad/s^2] (Eq. S5).

    An upper stop can only push down (``lambda <= 0``), a lower one up: the
    joint is released when this falls below zero (beyond a tolerance), its
    stop would have to pull. Held alone, it is the free acceleration into
    the stop scaled by ``1 - M_ij^2 / (M_ii M_jj)``.

    Args:
        diagonal: ``M_ii`` [kg m^2].
        side: The joint's stop (+1 upper, -1 lower).
        reaction: ``lambda_i`` [N m].
    """
    return -side * reaction / diagonal


def impact_rates(
    m11: float,
    m12: float,
    m22: float,
    pan_rate: float,
    tilt_rate: float,
    joint: int,
    other_held: bool,
) -> tuple[float, float]:
    """The rates just after ``joint`` (0 pan, 1 tilt) hits its stop (Eq. S4).

    The stop's impulse acts on that joint alone (the platform's drive keeps
    the platform's prescribed rates): its rate goes to zero and the other
    joint's generalized momentum ``(M v)_j`` is continuous, so ``dv_j =
    -M_ji dv_i / M_jj``; a joint already held stays at rest.

    Returns:
        ``(pan_rate, tilt_rate)`` [rad/s].
    """
    if joint == 0:
        if other_held:
            return 0.0, tilt_rate
        return 0.0, tilt_rate - m12 * (-pan_rate) / m22
    if other_held:
        return pan_rate, 0.0
    return pan_rate - m12 * (-tilt_rate) / m11, 0.0
