"""Arm equations of motion with the platform prescribed (Eqs. 14-17).

``M_M(q) [pan_acc, tilt_acc] + h_M(q, v, platform_acceleration) = [tau_pan,
tau_tilt]`` (Eq. 14), computed two ways:

* ``"pinocchio"``: M_M is the arm block of the CRBA joint-space inertia, h_M
  the arm rows of RNEA with the platform's prescribed acceleration and zero
  arm acceleration. Valid for any URDF.
* ``"analytic"``: our re-derivation of the Lagrangian model in path
  coordinates (s, heading), Eqs. 14-17 corrected (see ``docs/errata.md``)::

      psi_rate = yaw_rate + pan_rate,     A = I2 + M2 C^2,   B = A - I2_axial
      M11 = I1 + I2_axial + B cos^2(tilt),          M22 = A,    M12 = 0
      h11 = M11 yaw_acc - 2 B sin(tilt) cos(tilt) tilt_rate psi_rate
            - M2 C cos(tilt) (s_acc sin(pan) - s_rate yaw_rate cos(pan))
      h21 = B sin(tilt) cos(tilt) psi_rate^2 + M2 g C cos(tilt)
            - M2 C sin(tilt) (s_acc cos(pan) + s_rate yaw_rate sin(pan))

  It needs the URDF's mass layout (``Robot.require_hand_model``) and a
  platform that does not slide sideways.

The Lagrange equations hold for the arm coordinates even though s is not a
true coordinate: the arm's equations involve the platform only through its
velocity and acceleration, which path coordinates describe exactly. (They do
*not* hold for s and heading themselves; see :mod:`mobile_pointer.reactions`.)
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from .configuration import to_pinocchio
from .path_state import PathState, path_state_from_world

if TYPE_CHECKING:
    from .robot import RobotParameters

__all__ = [
    "DYNAMICS_METHODS",
    "AnalyticArmDynamics",
    "ArmTerms",
    "PinocchioArmDynamics",
    "hand_derived_terms",
]

#: Names accepted by ``Robot.arm_dynamics(method=...)``.
DYNAMICS_METHODS = ("pinocchio", "analytic")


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

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(M_M, h_M)`` as arrays of shapes (2, 2) and (2,)."""
        return (
            np.array([[self.m11, self.m12], [self.m12, self.m22]]),
            np.array([sum(self.h_pan.values()), sum(self.h_tilt.values())]),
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
    in a simulation's hot loop. Inputs are not validated here; use
    :func:`validate_state` (``Robot.arm_dynamics`` does).

    Args:
        model: Pinocchio model of the robot (nq = 7, nv = 5).
    """

    def __init__(self, model: pin.Model) -> None:
        self.model = model
        self.data = model.createData()
        self._q = np.zeros(model.nq)
        self._a = np.zeros(model.nv)

    def entries(
        self, q: np.ndarray, v: np.ndarray, platform_acceleration
    ) -> tuple[float, float, float, float, float]:
        """``(M11, M12, M22, h1, h2)`` as floats (for hot loops)."""
        qp = to_pinocchio(q, self._q)
        a = self._a
        a[0], a[1], a[2] = (
            platform_acceleration[0],
            platform_acceleration[1],
            (platform_acceleration[2]),
        )
        mass = pin.crba(self.model, self.data, qp)  # full symmetric in pin >= 4
        bias = pin.rnea(self.model, self.data, qp, v, a)
        return (
            mass.item(3, 3),
            mass.item(3, 4),
            mass.item(4, 4),
            bias.item(3),
            bias.item(4),
        )

    def __call__(
        self, q: np.ndarray, v: np.ndarray, platform_acceleration: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(M_M, h_M)``, shapes (2, 2) and (2,)."""
        return _matrices(*self.entries(q, v, platform_acceleration))


def _matrices(
    m11: float, m12: float, m22: float, h1: float, h2: float
) -> tuple[np.ndarray, np.ndarray]:
    return np.array([[m11, m12], [m12, m22]]), np.array([h1, h2])


class AnalyticArmDynamics:
    """M_M and h_M from the hand-derived model (Eqs. 16-17, corrected).

    Args:
        params: Robot parameters (from the URDF).
    """

    def __init__(self, params: RobotParameters) -> None:
        self.params = params

    def entries(
        self, q: np.ndarray, v: np.ndarray, platform_acceleration
    ) -> tuple[float, float, float, float, float]:
        """``(M11, M12, M22, h1, h2)`` as floats.

        Raises:
            NonholonomicConstraintError: If the platform state slides sideways.
        """
        terms = hand_derived_terms(
            self.params, path_state_from_world(q, v, platform_acceleration)
        )
        return (
            terms.m11,
            terms.m12,
            terms.m22,
            sum(terms.h_pan.values()),
            sum(terms.h_tilt.values()),
        )

    def __call__(
        self, q: np.ndarray, v: np.ndarray, platform_acceleration: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(M_M, h_M)``, shapes (2, 2) and (2,).

        Raises:
            NonholonomicConstraintError: If the platform state slides sideways.
        """
        return _matrices(*self.entries(q, v, platform_acceleration))
