"""A real head's chain in plain ``math``: its layout, frames and vectors.

The head's chain, read once from the reduced Pinocchio model
(``PointingChain.head_geometry``), is one flat sequence of ``HEAD_SIZE``
floats (:func:`head_chain`; a tuple in Python, an array compiled): the
joints' placements and axes and the pointing ray in the tilt link. These
functions read it (vectors, rotations, the target in the tilt link, the
first guess); :mod:`.head_formulas` solves the pointing problem on it. Both
are compiled by numba for the fast path (``simulation.fast.jit``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..motion.formulas import motion_in_world
from .formulas import wrap_angle

__all__ = [
    "A1",
    "A2",
    "CLOSED",
    "HEAD_GEOMETRY_SIZE",
    "HEAD_SIZE",
    "P0",
    "P2",
    "PAN_OFFSET",
    "PAN_SIGN",
    "R0",
    "R2",
    "S1",
    "S2",
    "TILT_UP",
    "C",
    "U",
    "cross3",
    "dot3",
    "head_axis",
    "head_chain",
    "head_guess",
    "head_layout",
    "head_target",
    "head_tilt_link",
    "rotate",
    "rotate_back",
    "solve_2x2",
    "turn",
    "vector",
]

#: Offsets in a head chain: rotations row-major (9), vectors (3).
R0, P0, A1, R2, P2, A2, C, U, S1, S2 = 0, 9, 12, 15, 24, 27, 30, 33, 36, 39
#: 1.0 where the closed form holds (a2 . u = 0), the initial guess's layout.
CLOSED, TILT_UP, PAN_SIGN, PAN_OFFSET = 42, 43, 44, 45
#: Floats in a head chain.
HEAD_SIZE = 46
#: Floats in the geometry read from Pinocchio: R0, p0, a1, R2, p2, a2, the
#: pointing frame's rotation and origin in the tilt link, its axis.
HEAD_GEOMETRY_SIZE = 45

#: |a2 . u| below which the closed form starts (and one Newton check or step
#: ends: URDFs write pi/2 as 1.5708 or 1.57079632679, a2 . u = 5e-12 then).
_SQUARE = 1e-9


def vector(chain: Sequence[float], i: int) -> tuple[float, float, float]:
    """The 3-vector at offset i."""
    return chain[i], chain[i + 1], chain[i + 2]


def dot3(a: tuple[float, float, float], b: tuple[float, float, float]) -> float:
    """The dot product a . b."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross3(
    a: tuple[float, float, float], b: tuple[float, float, float]
) -> tuple[float, float, float]:
    """The cross product a x b."""
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


def rotate(
    chain: Sequence[float], i: int, v: tuple[float, float, float]
) -> tuple[float, float, float]:
    """R v, R the row-major rotation at offset i."""
    return (
        chain[i] * v[0] + chain[i + 1] * v[1] + chain[i + 2] * v[2],
        chain[i + 3] * v[0] + chain[i + 4] * v[1] + chain[i + 5] * v[2],
        chain[i + 6] * v[0] + chain[i + 7] * v[1] + chain[i + 8] * v[2],
    )


def rotate_back(
    chain: Sequence[float], i: int, v: tuple[float, float, float]
) -> tuple[float, float, float]:
    """R^T v, R the row-major rotation at offset i."""
    return (
        chain[i] * v[0] + chain[i + 3] * v[1] + chain[i + 6] * v[2],
        chain[i + 1] * v[0] + chain[i + 4] * v[1] + chain[i + 7] * v[2],
        chain[i + 2] * v[0] + chain[i + 5] * v[1] + chain[i + 8] * v[2],
    )


def turn(
    a: tuple[float, float, float], angle: float, v: tuple[float, float, float]
) -> tuple[float, float, float]:
    """Rot(a, angle) v for a unit axis a (Rodrigues' formula)."""
    c, s = math.cos(angle), math.sin(angle)
    k = (1.0 - c) * dot3(a, v)
    axv = cross3(a, v)
    return (
        v[0] * c + axv[0] * s + a[0] * k,
        v[1] * c + axv[1] * s + a[1] * k,
        v[2] * c + axv[2] * s + a[2] * k,
    )


def head_axis(
    chain: Sequence[float], pan: float, tilt: float
) -> tuple[float, float, float]:
    """The pointing axis in the platform's frame at (pan, tilt)."""
    u = turn(vector(chain, A2), tilt, vector(chain, U))
    return rotate(chain, R0, turn(vector(chain, A1), pan, rotate(chain, R2, u)))


def head_layout(chain: Sequence[float]) -> tuple[float, float, float]:
    """How the joints turn the axis, for the initial guess (``head_guess``).

    Returns:
        ``(tilt_up, pan_sign, pan_offset)``: +1 if a positive tilt raises the
        axis (else -1); +1 if a positive pan turns it counter-clockwise
        (else -1); its azimuth at pan 0 [rad] (0 within 1e-9). As the
        Newton IK before issue 23 measured them: 1e-3 rad either way.
    """
    low, high = head_axis(chain, 0.0, -1e-3), head_axis(chain, 0.0, 1e-3)
    tilt_up = 1.0 if high[2] > low[2] else -1.0
    rest, turned = head_axis(chain, 0.0, 0.0), head_axis(chain, 1e-3, 0.0)
    azimuth = math.atan2(rest[1], rest[0])
    change = wrap_angle(math.atan2(turned[1], turned[0]) - azimuth)
    offset = azimuth if abs(azimuth) > 1e-9 else 0.0
    return tilt_up, (1.0 if change >= 0.0 else -1.0), offset


def head_chain(geometry: Sequence[float]) -> tuple[float, ...]:
    """A head's chain (``HEAD_SIZE`` floats) from its Pinocchio geometry.

    Args:
        geometry: ``HEAD_GEOMETRY_SIZE`` floats: ``R0`` (row-major), ``p0``,
            ``a1``, ``R2``, ``p2``, ``a2``, the pointing frame's rotation
            ``Rf`` and origin in the tilt link, its pointing axis.
    """
    g = geometry
    a1, a2 = vector(g, 12), vector(g, 27)
    n1, n2 = math.sqrt(dot3(a1, a1)), math.sqrt(dot3(a2, a2))
    axis = vector(g, 42)
    norm = math.sqrt(dot3(axis, axis))
    axis = (axis[0] / norm, axis[1] / norm, axis[2] / norm)
    # Two unit vectors across the axis (in the frame): as the Newton IK
    # before issue 23 had them, then turned into the tilt link's frame.
    size = (abs(axis[0]), abs(axis[1]), abs(axis[2]))
    k = (
        0
        if size[0] <= size[1] and size[0] <= size[2]
        else (1 if size[1] <= size[2] else 2)
    )
    helper = (1.0 if k == 0 else 0.0, 1.0 if k == 1 else 0.0, 1.0 if k == 2 else 0.0)
    first = cross3(axis, helper)
    length = math.sqrt(dot3(first, first))
    first = (first[0] / length, first[1] / length, first[2] / length)
    second = cross3(axis, first)
    u, s1, s2 = rotate(g, 30, axis), rotate(g, 30, first), rotate(g, 30, second)
    a2 = (a2[0] / n2, a2[1] / n2, a2[2] / n2)
    closed = 1.0 if abs(dot3(a2, u)) <= _SQUARE else 0.0
    chain = (
        *g[0:12],
        a1[0] / n1,
        a1[1] / n1,
        a1[2] / n1,
        *g[15:27],
        *a2,
        *g[39:42],
        *u,
        *s1,
        *s2,
        closed,
    )
    return (*chain, *head_layout((*chain, 0.0, 0.0, 0.0)))


def head_target(
    chain: Sequence[float],
    target: tuple[float, float, float, float, float, float, float, float, float],
    platform: tuple[float, float, float, float, float, float, float],
) -> tuple[
    tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]
]:
    """The target and its first two derivatives in the pan joint's parent frame.

    Args:
        chain: The head's chain.
        target: ``(x, y, z, vx, vy, vz, ax, ay, az)`` in the world.
        platform: ``(x, y, heading, speed, yaw_rate, acceleration,
            yaw_acceleration)``.

    Returns:
        ``T, T', T''``: ``T = R0^T (Rz(-heading) (target - (x, y, 0)) - p0)``,
        differentiated in that (turning) frame.
    """
    tx, ty, tz, tvx, tvy, tvz, tax, tay, taz = target
    x, y, heading, speed, w, acc, w_acc = platform
    vx, vy, ax, ay = motion_in_world(heading, speed, w, acc)
    c, s = math.cos(heading), math.sin(heading)
    dx, dy = tx - x, ty - y
    ex, ey = tvx - vx, tvy - vy
    fx, fy = tax - ax, tay - ay
    # In the platform's frame: D = Rz(-h) d, E1 = Rz(-h) d', E2 = Rz(-h) d''.
    d = (c * dx + s * dy, -s * dx + c * dy, tz)
    e1 = (c * ex + s * ey, -s * ex + c * ey, tvz)
    e2 = (c * fx + s * fy, -s * fx + c * fy, taz)
    # D' = -w z x D + E1; D'' = -w' z x D - w z x D' - w z x E1 + E2.
    d1 = (w * d[1] + e1[0], -w * d[0] + e1[1], e1[2])
    d2 = (
        w_acc * d[1] + w * d1[1] + w * e1[1] + e2[0],
        -w_acc * d[0] - w * d1[0] - w * e1[0] + e2[1],
        e2[2],
    )
    p0 = vector(chain, P0)
    relative = (d[0] - p0[0], d[1] - p0[1], d[2] - p0[2])
    return (
        rotate_back(chain, R0, relative),
        rotate_back(chain, R0, d1),
        rotate_back(chain, R0, d2),
    )


def head_guess(
    chain: Sequence[float], t: tuple[float, float, float]
) -> tuple[float, float]:
    """The target's azimuth and elevation seen from the pan joint [rad].

    ``pan = wrap(atan2(d_y, d_x) - heading)`` (turned by the pan's sense and
    offset), ``tilt = tilt_up atan2(d_z, rho)``: the start of Newton's
    method, and the reference out of reach.
    """
    d = rotate(chain, R0, t)
    azimuth = math.atan2(d[1], d[0])
    sign, offset = chain[PAN_SIGN], chain[PAN_OFFSET]
    if offset != 0.0 or sign < 0.0:
        azimuth = sign * (azimuth - offset)
    return (
        wrap_angle(azimuth),
        chain[TILT_UP] * math.atan2(d[2], math.sqrt(d[0] * d[0] + d[1] * d[1])),
    )


def head_tilt_link(
    chain: Sequence[float], t: tuple[float, float, float], pan: float, tilt: float
) -> tuple[
    tuple[float, float, float],
    tuple[float, float, float],
    tuple[float, float, float],
    tuple[float, float, float],
]:
    """``T1`` (pan link), ``T2`` (tilt link) and ``dT2/dpan``, ``dT2/dtilt``."""
    a1, a2, p2 = vector(chain, A1), vector(chain, A2), vector(chain, P2)
    t1 = turn(a1, -pan, t)
    w = rotate_back(chain, R2, (t1[0] - p2[0], t1[1] - p2[1], t1[2] - p2[2]))
    t2 = turn(a2, -tilt, w)
    swept = cross3(a1, t1)
    along_pan = turn(
        a2, -tilt, rotate_back(chain, R2, (-swept[0], -swept[1], -swept[2]))
    )
    turned = cross3(a2, t2)
    return t1, t2, along_pan, (-turned[0], -turned[1], -turned[2])


def solve_2x2(
    b11: float, b12: float, b21: float, b22: float, r1: float, r2: float
) -> tuple[bool, float, float]:
    """``B x = r`` for a 2 x 2 B (False if singular)."""
    det = b11 * b22 - b12 * b21
    if det == 0.0 or not math.isfinite(det):
        return False, 0.0, 0.0
    return True, (b22 * r1 - b12 * r2) / det, (b11 * r2 - b21 * r1) / det
