"""Denavit-Hartenberg kinematics of the 5-DoF chain (Table 1, Eqs. 1-3).

Table 1 with two changes this robot needs: d_3 = h, the pivot height, and a
D-H base frame 0 whose z axis is world x (:data:`WORLD_FROM_DH_BASE`);
:data:`TIP_FROM_DH_TOOL` relates D-H frame 5 to the URDF's ``arm_tip``.
Only checks the paper. The table and the frames: ``docs/derivations.md``.
"""

from __future__ import annotations

import math

import numpy as np

from ..robot import RobotParameters

__all__ = [
    "TIP_FROM_DH_TOOL",
    "WORLD_FROM_DH_BASE",
    "dh_end_effector_in_world",
    "dh_table",
    "dh_transform",
    "tip_in_world_from_dh",
]

#: D-H base frame 0 in the world (columns: x_0, y_0, z_0 in world axes).
WORLD_FROM_DH_BASE = np.array(
    [
        [0.0, 0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
)
#: D-H frame 5 in the URDF ``arm_tip`` frame (x_5 = x, y_5 = z, z_5 = -y).
TIP_FROM_DH_TOOL = np.array(
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
)


def dh_transform(a: float, alpha: float, d: float, theta: float) -> np.ndarray:
    """Homogeneous transform of frame i in frame i-1 (Eq. 1).

    ``Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha)``.

    Args:
        a: Link length a_i [m].
        alpha: Link twist alpha_i [rad].
        d: Link offset d_i [m].
        theta: Joint angle theta_i [rad].

    Returns:
        Transform T_{i-1}^i, shape (4, 4).
    """
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def dh_table(q: np.ndarray, parameters: RobotParameters) -> list[tuple[float, ...]]:
    """D-H rows ``(a, alpha, d, theta)`` of Table 1 at configuration q.

    Args:
        q: Configuration ``(x, y, heading, pan, tilt)`` [m, m, rad, rad, rad].
        parameters: Robot parameters (pivot height h, arm length l).

    Returns:
        Five rows, frames 1 to 5.
    """
    x, y, heading, pan, tilt = (float(v) for v in q)
    half_pi = 0.5 * math.pi
    return [
        (0.0, half_pi, x, half_pi),
        (0.0, half_pi, y, half_pi),
        (0.0, 0.0, parameters.pivot_height, heading),
        (0.0, half_pi, 0.0, pan),
        (parameters.arm_length, 0.0, 0.0, tilt),
    ]


def dh_end_effector_in_world(q: np.ndarray, parameters: RobotParameters) -> np.ndarray:
    """Pose of D-H frame 5 in the world: ``WORLD_FROM_DH_BASE T_0^5`` (Eq. 2).

    Args:
        q: Configuration ``(x, y, heading, pan, tilt)``.
        parameters: Robot parameters.

    Returns:
        Homogeneous transform, shape (4, 4).
    """
    pose = WORLD_FROM_DH_BASE.copy()
    for row in dh_table(q, parameters):
        pose = pose @ dh_transform(*row)
    return pose


def tip_in_world_from_dh(q: np.ndarray, parameters: RobotParameters) -> np.ndarray:
    """The URDF ``arm_tip`` pose in the world, shape (4, 4), by the D-H chain.

    Same arguments as :func:`dh_end_effector_in_world`; frame 5 is turned into
    the URDF's tip axes by ``TIP_FROM_DH_TOOL``.
    """
    return dh_end_effector_in_world(q, parameters) @ TIP_FROM_DH_TOOL.T
