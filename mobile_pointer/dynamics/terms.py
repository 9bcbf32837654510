"""The terms of the arm's equation of motion (Eqs. 14-17), as named values.

:class:`ArmMatrices` holds M_M and h_M at one state; :class:`ArmTerms` the
same split into the named terms of the hand-derived Eqs. 16-17, corrected
(``docs/derivations.md``), which the errata compare term by term.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..motion import PathState
from ..robot import RobotParameters

__all__ = ["ArmMatrices", "ArmTerms", "hand_derived_terms"]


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
