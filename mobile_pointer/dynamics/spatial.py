"""Arm equations of motion with the base's full spatial motion imposed (Eq. 14).

The base may roll, pitch and heave as well as drive (a ship's deck): the
robot's pan/tilt subtree rides on a Pinocchio free-flyer joint
(``robot.spatial_model``) moved as a :class:`BaseMotion` prescribes.
``M_M [pan_acc, tilt_acc] + h_M = tau`` keeps the form of Eq. 14; h_M holds
what the base's 3-D motion drives (the analogues of Eqs. 16-17's heading,
path-acceleration and centripetal terms) and gravity, which now tilts
relative to the arm. Pinocchio's free-flyer velocity is the base's twist in
the base frame, ``(R^T v_o, R^T omega)``, and its acceleration the time
derivative of that vector, ``(R^T (a_o - omega x v_o), R^T alpha)``; both
checked in ``tests/dynamics/test_spatial_dynamics.py``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..motion.base_motion import BaseMotion
from ..robot import Robot
from ..robot.spatial_model import free_flyer_model
from .terms import ArmMatrices, _make_matrices

__all__ = ["BaseWrench", "SpatialArmDynamics", "base_velocity_and_acceleration"]

_ArmCoordinates = Callable[[float, float], tuple[float, ...]]
# How pan and tilt angles fill Pinocchio's configuration, by (pan nq, tilt nq):
# a continuous joint stores (cos, sin).
_ARM_COORDINATES: dict[tuple[int, int], _ArmCoordinates] = {
    (1, 1): lambda pan, tilt: (pan, tilt),
    (2, 1): lambda pan, tilt: (math.cos(pan), math.sin(pan), tilt),
    (1, 2): lambda pan, tilt: (pan, math.cos(tilt), math.sin(tilt)),
    (2, 2): lambda pan, tilt: (
        math.cos(pan),
        math.sin(pan),
        math.cos(tilt),
        math.sin(tilt),
    ),
}


class BaseWrench(NamedTuple):
    """The wrench the arm exerts on the base, through the pan joint.

    Weight and inertia forces of the pan and tilt links together (what the
    deck's structure must carry for the arm). Both vectors are in the base
    frame; the moment is about the base origin (the platform reference
    point).

    Attributes:
        force: Force on the base [N], base frame, shape (3,).
        moment: Moment on the base about its origin [N m], base frame,
            shape (3,).
    """

    force: np.ndarray
    moment: np.ndarray

    def in_world(self, rotation: np.ndarray) -> BaseWrench:
        """The same wrench in world axes, still about the base origin.

        Args:
            rotation: ``R``, world-from-base (``BaseMotion.rotation``).
        """
        return BaseWrench(rotation @ self.force, rotation @ self.moment)


def base_velocity_and_acceleration(base: BaseMotion) -> tuple[np.ndarray, np.ndarray]:
    """Pinocchio's free-flyer velocity and acceleration for a base motion.

    Args:
        base: The base's motion (world frame).

    Returns:
        ``v = (R^T v_o, R^T omega)`` and its time derivative ``a = (R^T (a_o
        - omega x v_o), R^T alpha)``, each shape (6,): linear part first.
    """
    rt = base.rotation.T
    omega = base.angular_velocity
    velocity = np.concatenate([rt @ base.velocity, rt @ omega])
    coriolis = np.cross(omega, base.velocity)
    acceleration = np.concatenate(
        [rt @ (base.acceleration - coriolis), rt @ base.angular_acceleration]
    )
    return velocity, acceleration


class SpatialArmDynamics:
    """M_M and h_M of Eq. 14 with the base's 3-D motion imposed, by Pinocchio.

    The robot's pan and tilt subtree on a free-flyer joint: CRBA gives M_M
    (the arm block of the mass matrix, Eq. 15), RNEA with the base's
    acceleration and zero arm acceleration gives h_M (what Eqs. 16-17 give
    for a planar base, for any base motion, gravity included). Holds its own
    ``pinocchio.Data`` and work arrays for a hot loop: the robot is checked
    here, a call checks nothing (numpy arrays of shape (3,) and (2,), an
    orthonormal rotation). A level base, ``R = Rz(heading)``, gives
    :class:`~mobile_pointer.dynamics.arm.PinocchioArmDynamics`' values.

    Args:
        robot: Any robot of the package (its ``model``'s pan and tilt).
        model: The planar model to carry (default ``robot.model``): a copy
            laid out as it is, e.g. with a payload or scaled links
            (``dynamics.model_error``).

    Attributes:
        robot: The robot.
        model: The free-flyer model (nv = 8: base linear, base angular,
            pan, tilt).
        data: Its Pinocchio data.

    Raises:
        RobotDescriptionError: If the robot's model is not laid out as
            ``Robot.model`` is.
    """

    def __init__(self, robot: Robot, model: pin.Model | None = None) -> None:
        self.robot = robot
        self.model = free_flyer_model(robot.model if model is None else model)
        self.data = self.model.createData()
        pan, tilt = self.model.joints[2], self.model.joints[3]
        self._arm_coordinates = _ARM_COORDINATES[(pan.nq, tilt.nq)]
        self._q = pin.neutral(self.model)
        self._v = np.zeros(self.model.nv)
        self._a = np.zeros(self.model.nv)

    def __call__(
        self, base: BaseMotion, arm_q: np.ndarray, arm_v: np.ndarray
    ) -> ArmMatrices:
        """M_M and h_M at a state (Eq. 14).

        Args:
            base: The base's pose, twist and its rate (world frame).
            arm_q: ``(pan, tilt)`` [rad].
            arm_v: ``(pan_rate, tilt_rate)`` [rad/s].

        Returns:
            The entries of M_M [kg m^2] and h_M [N m].
        """
        self._load(base, arm_q, arm_v)
        mass = pin.crba(self.model, self.data, self._q)
        bias = pin.rnea(self.model, self.data, self._q, self._v, self._a)
        return _make_matrices(
            (
                mass.item(6, 6),
                mass.item(6, 7),
                mass.item(7, 7),
                bias.item(6),
                bias.item(7),
            )
        )

    def wrench(
        self,
        base: BaseMotion,
        arm_q: np.ndarray,
        arm_v: np.ndarray,
        arm_acceleration: np.ndarray,
    ) -> BaseWrench:
        """The wrench the arm exerts on the base, at its actual acceleration.

        Minus the free-flyer's rows of RNEA (the massless base's joint must
        supply what the arm needs): the spatial force across the pan joint,
        reduced to the base origin, in the base frame.

        Args:
            base: The base's motion (world frame).
            arm_q: ``(pan, tilt)`` [rad].
            arm_v: ``(pan_rate, tilt_rate)`` [rad/s].
            arm_acceleration: ``(pan_acc, tilt_acc)`` [rad/s^2].

        Returns:
            Force [N] and moment about the base origin [N m], base frame.
        """
        self._load(base, arm_q, arm_v)
        a = self._a
        a[6] = arm_acceleration[0]
        a[7] = arm_acceleration[1]
        tau = pin.rnea(self.model, self.data, self._q, self._v, a)
        return BaseWrench(-tau[:3], -tau[3:6])

    def _load(self, base: BaseMotion, arm_q: np.ndarray, arm_v: np.ndarray) -> None:
        """Write q, v and the base's part of a (arm acceleration zero)."""
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = base.rotation.tolist()
        px, py, pz = base.position.tolist()
        vx, vy, vz = base.velocity.tolist()
        wx, wy, wz = base.angular_velocity.tolist()
        ax, ay, az = base.acceleration.tolist()
        bx, by, bz = base.angular_acceleration.tolist()
        # d/dt (R^T v_o) = R^T (a_o - omega x v_o)
        ax -= wy * vz - wz * vy
        ay -= wz * vx - wx * vz
        az -= wx * vy - wy * vx
        pan, tilt = arm_q.tolist()
        self._q[:] = (
            px,
            py,
            pz,
            *_quaternion(r00, r01, r02, r10, r11, r12, r20, r21, r22),
            *self._arm_coordinates(pan, tilt),
        )
        pan_rate, tilt_rate = arm_v.tolist()
        self._v[:] = (
            r00 * vx + r10 * vy + r20 * vz,
            r01 * vx + r11 * vy + r21 * vz,
            r02 * vx + r12 * vy + r22 * vz,
            r00 * wx + r10 * wy + r20 * wz,
            r01 * wx + r11 * wy + r21 * wz,
            r02 * wx + r12 * wy + r22 * wz,
            pan_rate,
            tilt_rate,
        )
        self._a[:] = (
            r00 * ax + r10 * ay + r20 * az,
            r01 * ax + r11 * ay + r21 * az,
            r02 * ax + r12 * ay + r22 * az,
            r00 * bx + r10 * by + r20 * bz,
            r01 * bx + r11 * by + r21 * bz,
            r02 * bx + r12 * by + r22 * bz,
            0.0,
            0.0,
        )


def _quaternion(
    r00: float,
    r01: float,
    r02: float,
    r10: float,
    r11: float,
    r12: float,
    r20: float,
    r21: float,
    r22: float,
) -> tuple[float, float, float, float]:
    """Unit quaternion ``(x, y, z, w)`` of a rotation matrix (Shepperd's method).

    The branch on the largest of ``w, x, y, z`` keeps the square root away
    from zero, so every rotation converts to full precision.
    """
    trace = r00 + r11 + r22
    if trace >= max(r00, r11, r22):
        s = 2.0 * math.sqrt(1.0 + trace)  # 4 w
        return (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s, 0.25 * s
    if r00 >= r11 and r00 >= r22:
        s = 2.0 * math.sqrt(1.0 + r00 - r11 - r22)  # 4 x
        return 0.25 * s, (r01 + r10) / s, (r02 + r20) / s, (r21 - r12) / s
    if r11 >= r22:
        s = 2.0 * math.sqrt(1.0 + r11 - r00 - r22)  # 4 y
        return (r01 + r10) / s, 0.25 * s, (r12 + r21) / s, (r02 - r20) / s
    s = 2.0 * math.sqrt(1.0 + r22 - r00 - r11)  # 4 z
    return (r02 + r20) / s, (r12 + r21) / s, 0.25 * s, (r10 - r01) / s
