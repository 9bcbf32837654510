"""Arm equations of motion with the platform prescribed (Eqs. 14-17).

``M_M [pan_acc, tilt_acc] + h_M = [tau_pan, tau_tilt]`` (Eq. 14), two ways:
``"pinocchio"`` (CRBA and RNEA, any URDF) and ``"analytic"`` (our corrected
Eqs. 16-17 in path coordinates, for the URDF's mass layout and a platform
that never slides sideways). The formulas: ``docs/derivations.md``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..errors import InvalidInputError
from ..motion import PathState, path_state_from_world
from ..robot import Robot, RobotParameters, to_pinocchio

__all__ = [
    "DYNAMICS_METHODS",
    "AnalyticArmDynamics",
    "ArmDynamics",
    "ArmMatrices",
    "ArmTerms",
    "PinocchioArmDynamics",
    "arm_dynamics",
    "hand_derived_terms",
]

#: Names accepted by :func:`arm_dynamics` (and the scenario's
#: ``arm.controller_model``).
DYNAMICS_METHODS = ("pinocchio", "analytic")


class ArmMatrices(NamedTuple):
    """M_M and h_M of Eq. 14 at one state, as plain floats.

    Attributes:
        m11: Pan inertia [kg m^2].
        m12: Pan/tilt coupling inertia [kg m^2].
        m22: Tilt inertia [kg m^2].
        h_pan: First entry of h_M [N m].
        h_tilt: Second entry of h_M [N m].
    """

    m11: float
    m12: float
    m22: float
    h_pan: float
    h_tilt: float

    @property
    def mass_matrix(self) -> np.ndarray:
        """M_M, shape (2, 2) [kg m^2]."""
        return np.array([[self.m11, self.m12], [self.m12, self.m22]])

    @property
    def bias(self) -> np.ndarray:
        """h_M, shape (2,) [N m]."""
        return np.array([self.h_pan, self.h_tilt])


_make_matrices = ArmMatrices._make  # the hot path's constructor


class ArmTerms(NamedTuple):
    """The entries of M_M and h_M (Eqs. 15-17), h split into named terms.

    Attributes:
        m11: Pan inertia [kg m^2].
        m22: Tilt inertia [kg m^2].
        m12: Pan/tilt coupling inertia [kg m^2].
        h_pan: Terms of h_11 [N m], by name.
        h_tilt: Terms of h_21 [N m], by name.
    """

    m11: float
    m22: float
    m12: float
    h_pan: dict[str, float]
    h_tilt: dict[str, float]

    def matrices(self) -> ArmMatrices:
        """The terms summed into M_M and h_M."""
        return ArmMatrices(
            self.m11,
            self.m12,
            self.m22,
            sum(self.h_pan.values()),
            sum(self.h_tilt.values()),
        )


def hand_derived_terms(params: RobotParameters, state: PathState) -> ArmTerms:
    """Eqs. 16-17, re-derived and corrected, term by term.

    Args:
        params: Robot parameters (from the URDF).
        state: Robot state in path coordinates.

    Returns:
        M_M entries and the named terms of h_M.
    """
    m2c = params.arm_mass * params.arm_com_distance
    a = params.arm_transverse_inertia + m2c * params.arm_com_distance
    b = a - params.arm_axial_inertia
    c2, s2 = math.cos(state.pan), math.sin(state.pan)
    c3, s3 = math.cos(state.tilt), math.sin(state.tilt)
    psi_rate = state.yaw_rate + state.pan_rate
    m11 = params.pan_link_yaw_inertia + params.arm_axial_inertia + b * c3 * c3
    centripetal = state.speed * state.yaw_rate  # lateral accel. of the pivot
    return ArmTerms(
        m11=m11,
        m22=a,
        m12=0.0,
        h_pan={
            "heading_acceleration": m11 * state.yaw_acceleration,
            "path_acceleration": -m2c * c3 * s2 * state.acceleration,
            "tilt_pan_coupling": -2.0 * b * s3 * c3 * state.tilt_rate * psi_rate,
            "centripetal": m2c * c3 * c2 * centripetal,
        },
        h_tilt={
            "path_acceleration": -m2c * s3 * c2 * state.acceleration,
            "speed_tilt_rate": 0.0,
            "centrifugal": b * s3 * c3 * psi_rate * psi_rate,
            "centripetal": -m2c * s3 * s2 * centripetal,
            "gravity": m2c * params.gravity * c3,
        },
    )


class PinocchioArmDynamics:
    """M_M and h_M from Pinocchio's CRBA and RNEA (Eq. 14).

    Holds its own ``pinocchio.Data`` and work arrays, so one instance can sit
    in a simulation's hot loop. A call does not check its arrays (Pinocchio
    refuses wrong sizes).

    Args:
        model: Pinocchio model of the robot (nq = 7, nv = 5).
    """

    def __init__(self, model: pin.Model) -> None:
        self.model = model
        self.data = model.createData()
        self._q = np.zeros(model.nq)
        self._a = np.zeros(model.nv)

    def __call__(
        self, q: np.ndarray, v: np.ndarray, platform_acceleration: np.ndarray
    ) -> ArmMatrices:
        """M_M and h_M at a state.

        Args:
            q: ``(x, y, heading, pan, tilt)`` [m, m, rad, rad, rad].
            v: Its time derivative [m/s, m/s, rad/s, rad/s, rad/s].
            platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)`` in the
                world [m/s^2, m/s^2, rad/s^2].

        Returns:
            The entries of M_M and h_M.
        """
        qp = to_pinocchio(q, self._q)
        a = self._a
        a[0] = platform_acceleration[0]
        a[1] = platform_acceleration[1]
        a[2] = platform_acceleration[2]
        mass = pin.crba(self.model, self.data, qp)  # full symmetric in pin >= 4
        bias = pin.rnea(self.model, self.data, qp, v, a)
        return _make_matrices(
            (
                mass.item(3, 3),
                mass.item(3, 4),
                mass.item(4, 4),
                bias.item(3),
                bias.item(4),
            )
        )


class AnalyticArmDynamics:
    """M_M and h_M from the hand-derived model (Eqs. 16-17, corrected).

    Args:
        robot: The robot; its URDF must have the mass layout the model
            assumes.

    Raises:
        ModelAssumptionError: If it does not.
    """

    def __init__(self, robot: Robot) -> None:
        robot.require_hand_model()
        self.params = robot.parameters

    def __call__(
        self, q: np.ndarray, v: np.ndarray, platform_acceleration: np.ndarray
    ) -> ArmMatrices:
        """M_M and h_M at a state; arguments as for :class:`PinocchioArmDynamics`.

        Raises:
            NonholonomicConstraintError: If the platform state slides sideways.
        """
        state = path_state_from_world(q, v, platform_acceleration)
        return hand_derived_terms(self.params, state).matrices()


#: Either model of Eq. 14.
ArmDynamics = PinocchioArmDynamics | AnalyticArmDynamics


def arm_dynamics(robot: Robot, method: str = "pinocchio") -> ArmDynamics:
    """A model of the arm's dynamics with the platform prescribed (Eq. 14).

    Args:
        robot: The robot.
        method: ``"pinocchio"`` (CRBA and RNEA) or ``"analytic"`` (the
            hand-derived Eqs. 16-17, corrected).

    Returns:
        A callable ``(q, v, platform_acceleration) -> ArmMatrices``.

    Raises:
        InvalidInputError: For an unknown method.
        ModelAssumptionError: With ``"analytic"``, if the URDF's mass layout is
            not the one the hand-derived model assumes.
    """
    if method == "pinocchio":
        return PinocchioArmDynamics(robot.model)
    if method == "analytic":
        return AnalyticArmDynamics(robot)
    raise InvalidInputError("method", method, f"one of {DYNAMICS_METHODS}")
