"""Arm equations of motion with the platform prescribed (Eqs. 14-17).

``M_M [pan_acc, tilt_acc] + h_M = [tau_pan, tau_tilt]`` (Eq. 14), two ways:
``"pinocchio"`` (CRBA and RNEA, any URDF) and ``"analytic"`` (our corrected
Eqs. 16-17 in path coordinates, for the URDF's mass layout and a platform
that never slides sideways). The formulas: ``docs/derivations.md``.
"""

from __future__ import annotations

from typing import Literal, get_args

import numpy as np
import pinocchio as pin

from ..errors import InvalidInputError
from ..motion import path_state_from_world
from ..robot import Configuration, PaperRobot, Robot, to_pinocchio
from .terms import ArmMatrices, _make_matrices, hand_derived_terms

__all__ = [
    "DYNAMICS_METHODS",
    "AnalyticArmDynamics",
    "ArmDynamics",
    "DynamicsMethod",
    "PinocchioArmDynamics",
    "arm_dynamics",
]

#: How the arm's M_M and h_M are computed: Pinocchio's CRBA and RNEA, or the
#: hand-derived Eqs. 16-17.
DynamicsMethod = Literal["pinocchio", "analytic"]
#: Names accepted by :func:`arm_dynamics` (and the scenario's
#: ``arm.controller_model``).
DYNAMICS_METHODS: tuple[DynamicsMethod, ...] = get_args(DynamicsMethod)


class PinocchioArmDynamics:
    """M_M and h_M from Pinocchio's CRBA and RNEA (Eq. 14).

    Holds its own ``pinocchio.Data`` and work arrays, so one instance can sit
    in a simulation's hot loop. A call does not check its arrays (Pinocchio
    refuses wrong sizes).

    Args:
        model: Pinocchio model of the robot (nq = 7, nv = 5).
    """

    def __init__(
        self, model: pin.Model, configuration: Configuration = to_pinocchio
    ) -> None:
        self.model = model
        self.configuration = configuration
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
        qp = self.configuration(q, self._q)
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
        if not isinstance(robot, PaperRobot):  # pragma: no cover - checked above
            raise TypeError("the hand-derived model is the paper robot's")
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


def arm_dynamics(robot: Robot, method: DynamicsMethod = "pinocchio") -> ArmDynamics:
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
        return PinocchioArmDynamics(robot.model, robot.to_pinocchio)
    if method == "analytic":
        return AnalyticArmDynamics(robot)
    raise InvalidInputError("method", method, f"one of {DYNAMICS_METHODS}")
