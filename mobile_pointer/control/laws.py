"""Control laws beside the paper's, and the tilt clamp for unreachable targets.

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

import numpy as np

from ..dynamics import ArmDynamics
from ..pointing import PointingReference, wrap_angle
from .controller import ArmCommand, ComputedTorqueController, GainSchedule

__all__ = [
    "CONTROL_LAWS",
    "ArmController",
    "SimplifiedLawController",
    "clamp_tilt",
    "controller_for_law",
]

#: Values of the scenario's ``controller.law``.
CONTROL_LAWS = ("computed_torque", "computed_torque_fixed_platform", "pd_gravity")


class SimplifiedLawController:
    """``"computed_torque_fixed_platform"`` or ``"pd_gravity"`` (see module).

    Args:
        dynamics: The controller's model of the arm.
        schedule: The gains.
        law: One of ``CONTROL_LAWS[1:]``.
    """

    def __init__(self, dynamics: ArmDynamics, schedule: GainSchedule, law: str) -> None:
        self.dynamics = dynamics
        self.schedule = schedule
        self.law = law
        self._fixed = law == "computed_torque_fixed_platform"
        self._v = np.zeros(5)
        self._a = np.zeros(3)

    def command(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        platform_acceleration: np.ndarray,
        reference: PointingReference,
    ) -> ArmCommand:
        """Torques; arguments as for ``ComputedTorqueController.command``."""
        kp_pan, kv_pan, kp_tilt, kv_tilt = self.schedule.at(t)
        pan_error = wrap_angle(q[3] - reference.pan)
        tilt_error = q[4] - reference.tilt
        model_v = self._v  # platform still: zero platform velocity
        if self._fixed:
            model_v[3], model_v[4] = v[3], v[4]
            pan_cmd = -kv_pan * v[3] - kp_pan * pan_error
            tilt_cmd = -kv_tilt * v[4] - kp_tilt * tilt_error
        else:  # pd_gravity: h_M at rest is g(q)
            pan_cmd = -kv_pan * (v[3] - reference.pan_rate) - kp_pan * pan_error
            tilt_cmd = -kv_tilt * (v[4] - reference.tilt_rate) - kp_tilt * tilt_error
        m11, m12, m22, h1, h2 = self.dynamics(q, model_v, self._a)
        return ArmCommand(
            m11 * pan_cmd + m12 * tilt_cmd + h1,
            m12 * pan_cmd + m22 * tilt_cmd + h2,
            pan_error,
            tilt_error,
        )


#: Either controller: both have ``command(t, q, v, a, reference)``.
ArmController = ComputedTorqueController | SimplifiedLawController


def controller_for_law(
    law: str, dynamics: ArmDynamics, schedule: GainSchedule
) -> ArmController:
    """The controller of a law (one of ``CONTROL_LAWS``)."""
    if law == "computed_torque":
        return ComputedTorqueController(dynamics, schedule)
    return SimplifiedLawController(dynamics, schedule, law)


def clamp_tilt(
    reference: PointingReference, lower: float, upper: float
) -> PointingReference:
    """The reference with the tilt held at the nearer limit if it is outside.

    Outside ``[lower, upper]`` the target cannot be pointed at; the arm is
    asked to stay at the limit (zero desired tilt rate and acceleration).
    Inside, the reference is returned as it is.
    """
    tilt = reference.tilt
    if lower <= tilt <= upper:
        return reference
    held = lower if tilt < lower else upper
    return reference._replace(tilt=held, tilt_rate=0.0, tilt_acc=0.0)
