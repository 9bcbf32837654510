"""Control laws beside the paper's, and the joint clamp for unreachable targets.

- ``"computed_torque"``: the paper's Eqs. 18, 20
  (:class:`~mobile_pointer.control.controller.ComputedTorqueController`).
- ``"computed_torque_fixed_platform"``: Eq. 18 with the platform treated as
  standing still: the controller's model gets zero platform velocity and
  acceleration (no s, theta_1 terms in h_M) and the reference has no rate or
  acceleration feedforward (a target fixed to a still platform does not
  move in the arm's joints). What the platform coupling terms buy.
- ``"pd_gravity"``: ``u = M_M(q) (-K_p e - K_v e') + g(q)``: PD on the error
  and its rate (desired rates from Eq. 6), gravity compensated, no
  acceleration feedforward, no coupling terms.
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple, get_args

import numpy as np

from ..dynamics import ArmDynamics
from ..errors import InvalidInputError
from ..pointing import PointingReference, wrap_angle
from .controller import ComputedTorqueController, GainSchedule, GainValues
from .formulas import clamp_joint, commanded_acceleration

__all__ = [
    "CONTROL_LAWS",
    "ArmController",
    "ArmRange",
    "ControlLaw",
    "SimplifiedLawController",
    "clamp_reference",
    "controller_for_law",
]

#: A control law (the scenario's ``controller.law``).
ControlLaw = Literal["computed_torque", "computed_torque_fixed_platform", "pd_gravity"]
#: Values of ``controller.law``.
CONTROL_LAWS: tuple[ControlLaw, ...] = get_args(ControlLaw)


class SimplifiedLawController(ComputedTorqueController):
    """``"computed_torque_fixed_platform"`` or ``"pd_gravity"`` (see module).

    Only the commanded accelerations and the model's platform motion differ
    from :class:`ComputedTorqueController`; the torque is formed the same way.

    Args:
        dynamics: The controller's model of the arm.
        schedule: The gains.
        law: One of ``CONTROL_LAWS[1:]``.
    """

    def __init__(
        self, dynamics: ArmDynamics, schedule: GainSchedule, law: ControlLaw
    ) -> None:
        super().__init__(dynamics, schedule)
        self.law = law
        self._fixed = law == "computed_torque_fixed_platform"
        self._v = np.zeros(5)
        self._a = np.zeros(3)

    def _law(
        self,
        gains: GainValues,
        q: np.ndarray,
        v: np.ndarray,
        platform_acceleration: np.ndarray,
        reference: PointingReference,
    ) -> tuple[float, float, float, float, np.ndarray, np.ndarray]:
        """The model's platform stands still (zero velocity and acceleration)."""
        pan, tilt = gains
        pan_error = wrap_angle(q[3] - reference.pan)
        tilt_error = q[4] - reference.tilt
        model_v = self._v
        # No feedforward: fixed platform, the arm's rates against zero;
        # pd_gravity (h_M at rest is g(q)), against the desired rates.
        pan_rate_des = 0.0 if self._fixed else reference.pan_rate
        tilt_rate_des = 0.0 if self._fixed else reference.tilt_rate
        if self._fixed:
            model_v[3], model_v[4] = v[3], v[4]
        pan_cmd = commanded_acceleration(
            0.0, v[3], pan_rate_des, pan_error, pan.kp, pan.kv
        )
        tilt_cmd = commanded_acceleration(
            0.0, v[4], tilt_rate_des, tilt_error, tilt.kp, tilt.kv
        )
        return pan_cmd, tilt_cmd, pan_error, tilt_error, model_v, self._a


#: Either controller: both have ``command(t, q, v, a, reference)``.
ArmController = ComputedTorqueController | SimplifiedLawController


def controller_for_law(
    law: ControlLaw, dynamics: ArmDynamics, schedule: GainSchedule
) -> ArmController:
    """The controller of a law.

    Raises:
        InvalidInputError: For a law that is not one of ``CONTROL_LAWS``.
    """
    if law == "computed_torque":
        return ComputedTorqueController(dynamics, schedule)
    if law in CONTROL_LAWS:
        return SimplifiedLawController(dynamics, schedule, law)
    raise InvalidInputError("law", law, f"one of {list(CONTROL_LAWS)}")


class ArmRange(NamedTuple):
    """The joints' position limits [rad] (infinite for a continuous joint).

    Attributes:
        pan_lower: Lowest pan.
        pan_upper: Highest pan.
        tilt_lower: Lowest tilt.
        tilt_upper: Highest tilt.
    """

    pan_lower: float = -math.inf
    pan_upper: float = math.inf
    tilt_lower: float = -math.inf
    tilt_upper: float = math.inf

    def reaches(self, reference: PointingReference) -> bool:
        """Whether both desired angles are within the limits."""
        return (
            self.pan_lower <= reference.pan <= self.pan_upper
            and self.tilt_lower <= reference.tilt <= self.tilt_upper
        )


def clamp_reference(
    reference: PointingReference, limits: ArmRange
) -> PointingReference:
    """The reference with each angle held at its nearer limit if outside.

    Outside the range the target cannot be pointed at; the arm is asked to
    stay at the limit (zero desired rate and acceleration on that joint).
    Inside, the reference is returned as it is.
    """
    if limits.reaches(reference):
        return reference
    pan, pan_rate, pan_acc = clamp_joint(
        reference.pan,
        reference.pan_rate,
        reference.pan_acc,
        limits.pan_lower,
        limits.pan_upper,
    )
    tilt, tilt_rate, tilt_acc = clamp_joint(
        reference.tilt,
        reference.tilt_rate,
        reference.tilt_acc,
        limits.tilt_lower,
        limits.tilt_upper,
    )
    return PointingReference(pan, tilt, pan_rate, tilt_rate, pan_acc, tilt_acc)
