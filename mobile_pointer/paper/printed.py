"""Eqs. 10 and 16-17 *exactly as printed* in the paper. Never used for control.

These transcriptions exist to measure the paper's errata: ``mobile-pointer
check`` and ``tests/test_errata.py`` compare them, term by term, with the
corrected model of :mod:`mobile_pointer.dynamics.terms` and with Pinocchio. The
symbols follow the paper: theta_1 heading, theta_2 pan, theta_3 tilt, I_2 the
arm's transverse inertia (the paper has no axial inertia). The trigonometric
products are kept unsimplified, as printed. Every discrepancy is listed in
``docs/errata.md``.
"""

from __future__ import annotations

import math

from ..dynamics import ArmTerms
from ..motion import PathState
from ..robot import RobotParameters

__all__ = ["printed_arm_terms", "printed_kinetic_energy"]


def printed_arm_terms(
    params: RobotParameters, state: PathState, pan_acceleration: float
) -> ArmTerms:
    """M_M and h_M of Eqs. 16-17 as printed, with the same term names.

    Args:
        params: Robot parameters.
        state: Robot state in path coordinates.
        pan_acceleration: d^2(theta_2)/dt^2 [rad/s^2]: the printed h_11
            multiplies one of its terms by it (where s_acc belongs).

    Returns:
        The printed M_M entries and h_M terms.
    """
    i1, i2 = params.pan_link_yaw_inertia, params.arm_transverse_inertia
    m2, c, g = params.arm_mass, params.arm_com_distance, params.gravity
    t1, t2, t3 = state.heading, state.pan, state.tilt
    d1, d2, d3 = state.yaw_rate, state.pan_rate, state.tilt_rate
    sd, sdd, dd1 = state.speed, state.acceleration, state.yaw_acceleration
    c1, s1 = math.cos(t1), math.sin(t1)
    c12, s12 = math.cos(t1 + t2), math.sin(t1 + t2)
    c3, s3 = math.cos(t3), math.sin(t3)
    m11 = i1 + i2 * c3**2 + m2 * c**2 * c3**2
    return ArmTerms(
        m11=m11,
        m22=i2 + m2 * c**2,
        m12=0.0,
        h_pan={
            "heading_acceleration": (i1 + i2 * c3**2 + m2 * c**2 * c3**2) * dd1,
            "path_acceleration": m2 * c * c3 * (s1 * c12 - c1 * s12) * pan_acceleration,
            "tilt_pan_coupling": -2 * s3 * c3 * i2 * (d1 * d3 + d2 * d3)
            - 2 * m2 * c**2 * s3 * c3 * d3 * (d1 + d2),
            "centripetal": -m2 * c * sd * d2 * c3 * (c1 * c12 + s1 * s12),
        },
        h_tilt={
            "path_acceleration": (s1 * s12 + c1 * c12) * (-m2 * c * s3 * sdd),
            # Printed "- M2 s' cos(theta_3) theta_3' C - + ...": the dangling
            # "- +" is read as this term's minus sign.
            "speed_tilt_rate": -m2 * sd * c3 * d3 * c,
            "centrifugal": c3 * i2 * s3 * (d1**2 + d2**2)
            + 2 * d1 * d2 * c3 * s3 * (i2 + m2 * c**2)
            + m2 * c**2 * s3 * c3 * (d1**2 + d2**2),
            "centripetal": m2 * c * sd * d1 * s3 * (s1 * c12 - c1 * s12),
            "gravity": m2 * c * g * c3,
        },
    )


def printed_kinetic_energy(params: RobotParameters, state: PathState) -> float:
    """Total kinetic energy of Eq. 10 as printed [J].

    ``K_plat + K_1 + K_2``, with the printed ``(theta_1'^2 + theta_2'^2)`` in
    K_1 and the printed ``theta_3^2`` (an angle, not a rate) in K_2.

    Args:
        params: Robot parameters.
        state: Robot state in path coordinates.

    Returns:
        The printed kinetic energy [J].
    """
    m_plat, i_plat = params.platform_mass, params.platform_yaw_inertia
    m1, i1 = params.pan_link_mass, params.pan_link_yaw_inertia
    m2, i2, c = params.arm_mass, params.arm_transverse_inertia, params.arm_com_distance
    t1, t2, t3 = state.heading, state.pan, state.tilt
    d1, d2, d3 = state.yaw_rate, state.pan_rate, state.tilt_rate
    sd = state.speed
    c1, s1 = math.cos(t1), math.sin(t1)
    c12, s12 = math.cos(t1 + t2), math.sin(t1 + t2)
    c3, s3 = math.cos(t3), math.sin(t3)
    k_plat = 0.5 * m_plat * sd**2 + 0.5 * i_plat * d1**2
    k_1 = 0.5 * m1 * sd**2 + 0.5 * i1 * (d1**2 + d2**2)
    vx = c1 * sd - c * (s12 * c3 * d1 + s12 * c3 * d2 + c12 * s3 * d3)
    vy = s1 * sd + c * (c12 * c3 * d1 + c12 * c3 * d2 - s12 * s3 * d3)
    k_2 = 0.5 * m2 * (vx**2 + vy**2 + t3**2 * c3**2 * c**2) + 0.5 * (
        c3**2 * (d1 + d2) ** 2 * i2 + i2 * d3**2
    )
    return k_plat + k_1 + k_2
