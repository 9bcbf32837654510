"""The target's motion seen from a rolling, pitching, heaving base, in plain ``math``.

:mod:`.spatial` calls it (with the base's pose and twist from
:class:`~mobile_pointer.motion.base_motion.BaseMotion`); like the other
``*_formulas`` modules it takes and returns plain floats, so a compiled loop
can compile it as it stands. The derivation (the Coriolis, centripetal and
Euler terms of the rotating base frame): ``docs/derivations.md`` §17.
"""

from __future__ import annotations

from collections.abc import Sequence

from .head_chain_formulas import cross3, rotate_back

__all__ = ["relative_motion"]


def relative_motion(
    rotation: Sequence[float],
    position: Sequence[float],
    velocity: Sequence[float],
    angular_velocity: Sequence[float],
    acceleration: Sequence[float],
    angular_acceleration: Sequence[float],
    target: Sequence[float],
) -> tuple[float, float, float, float, float, float, float, float, float]:
    """The target's position, velocity and acceleration in the base frame.

    With ``d = p_t - p`` (world), ``w = R^T omega`` and ``w' = R^T alpha``
    (the base's angular velocity and acceleration in its own axes)::

        r   = R^T d
        r'  = R^T d'  - w x r
        r'' = R^T d'' - 2 w x r' - w' x r - w x (w x r)

    the derivatives taken in the base frame (what an observer riding on the
    base sees): ``docs/derivations.md`` (D52)-(D54).

    Args:
        rotation: ``R``, world from base, row-major: 9 floats.
        position: The base origin ``p`` in the world [m], 3 floats.
        velocity: ``p'`` [m/s], 3 floats.
        angular_velocity: ``omega`` (world) with ``R' = [omega]x R`` [rad/s].
        acceleration: ``p''`` [m/s^2], 3 floats.
        angular_acceleration: ``alpha = omega'`` (world) [rad/s^2].
        target: ``(x, y, z, vx, vy, vz, ax, ay, az)`` in the world [m, m/s,
            m/s^2].

    Returns:
        ``(r, r', r'')`` flattened: ``(x, y, z, vx, vy, vz, ax, ay, az)`` of
        the target relative to the base, in the base frame [m, m/s, m/s^2].
    """
    r = rotate_back(
        rotation,
        0,
        (target[0] - position[0], target[1] - position[1], target[2] - position[2]),
    )
    e = rotate_back(
        rotation,
        0,
        (target[3] - velocity[0], target[4] - velocity[1], target[5] - velocity[2]),
    )
    f = rotate_back(
        rotation,
        0,
        (
            target[6] - acceleration[0],
            target[7] - acceleration[1],
            target[8] - acceleration[2],
        ),
    )
    w = rotate_back(
        rotation, 0, (angular_velocity[0], angular_velocity[1], angular_velocity[2])
    )
    w_rate = rotate_back(
        rotation,
        0,
        (angular_acceleration[0], angular_acceleration[1], angular_acceleration[2]),
    )
    spin = cross3(w, r)  # w x r
    rate = (e[0] - spin[0], e[1] - spin[1], e[2] - spin[2])  # (D53)
    coriolis = cross3(w, rate)  # w x r'
    euler = cross3(w_rate, r)  # w' x r
    centripetal = cross3(w, spin)  # w x (w x r)
    return (
        r[0],
        r[1],
        r[2],
        rate[0],
        rate[1],
        rate[2],
        f[0] - 2.0 * coriolis[0] - euler[0] - centripetal[0],  # (D54)
        f[1] - 2.0 * coriolis[1] - euler[1] - centripetal[1],
        f[2] - 2.0 * coriolis[2] - euler[2] - centripetal[2],
    )
