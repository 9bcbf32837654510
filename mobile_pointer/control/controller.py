"""Computed-torque control of the arm joints (Eqs. 18-22).

``u = M_M v + h_M`` (Eq. 18) with ``v = q''_des + K_v (q'_des - q') + K_p
(q_des - q)`` (Eq. 20) leaves each error obeying ``e'' + K_v e' + K_p e = 0``
(Eq. 22). The pan error is wrapped: the arm turns the shortest way. See
``docs/derivations.md``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..choices import GAIN_SETS, GainSet
from ..dynamics import ArmDynamics
from ..errors import InvalidInputError
from ..pointing import PointingReference, wrap_angle
from ..values import Joints
from .formulas import commanded_acceleration
from .optimal import GainWeights, PDGains, critically_damped_gains
from .riccati import FiniteHorizonGains, riccati_gains

__all__ = [
    "GAIN_SETS",
    "ArmCommand",
    "ComputedTorqueController",
    "GainSchedule",
    "GainSet",
    "GainValues",
    "design_joint_gains",
]


def design_joint_gains(
    name: GainSet, weights: GainWeights, horizon: float, e0: float, de0: float
) -> PDGains | FiniteHorizonGains:
    """One joint's gains of the set ``name``.

    Args:
        name: One of ``GAIN_SETS``.
        weights: The criterion's weights (Eqs. 23, 28).
        horizon: t_f [s].
        e0: Design initial error [rad] (optimal gains only).
        de0: Design initial error rate [rad/s] (optimal gains only).

    Returns:
        Constant gains, or finite-horizon time-varying gains.

    Raises:
        InvalidInputError: For an unknown gain set, naming the valid ones.
    """
    if name == "optimal":
        return critically_damped_gains(weights, horizon, e0, de0)
    if name == "riccati":
        return riccati_gains(weights)
    if name == "riccati_finite":
        return FiniteHorizonGains(weights, horizon)
    raise InvalidInputError("gains", name, f"one of {GAIN_SETS}")


#: Both joints' gains at one instant.
GainValues = Joints[PDGains]


class ArmCommand(NamedTuple):
    """What the controller decides at one instant.

    Attributes:
        tau_pan: Pan torque [N m].
        tau_tilt: Tilt torque [N m].
        pan_error: e of Eq. 21 for pan, wrapped to (-pi, pi] [rad].
        tilt_error: e of Eq. 21 for tilt [rad].
    """

    tau_pan: float
    tau_tilt: float
    pan_error: float
    tilt_error: float


_make_command = ArmCommand._make  # the hot path's constructor


class GainSchedule:
    """Pan and tilt gains, constant or time-varying.

    Args:
        pan: Constant gains, or finite-horizon (time-varying) gains.
        tilt: Same, for the tilt joint.
    """

    def __init__(
        self, pan: PDGains | FiniteHorizonGains, tilt: PDGains | FiniteHorizonGains
    ) -> None:
        self.pan = pan
        self.tilt = tilt
        self.time_varying = isinstance(pan, FiniteHorizonGains) or isinstance(
            tilt, FiniteHorizonGains
        )
        self._constant: GainValues | None = None
        if isinstance(pan, PDGains) and isinstance(tilt, PDGains):
            self._constant = Joints(pan, tilt)

    def at(self, t: float) -> GainValues:
        """Both joints' gains at time t [s]."""
        if self._constant is not None:
            return self._constant
        pan = self.pan.at(t) if isinstance(self.pan, FiniteHorizonGains) else self.pan
        tilt = (
            self.tilt.at(t) if isinstance(self.tilt, FiniteHorizonGains) else self.tilt
        )
        return Joints(pan, tilt)


class ComputedTorqueController:
    """Arm torques by computed torque (Eqs. 18, 20).

    Args:
        dynamics: The controller's model of the arm, e.g.
            ``arm_dynamics(robot, "pinocchio")``.
        schedule: The gains.
    """

    def __init__(self, dynamics: ArmDynamics, schedule: GainSchedule) -> None:
        self.dynamics = dynamics
        self.schedule = schedule

    def command(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        platform_acceleration: np.ndarray,
        reference: PointingReference,
    ) -> ArmCommand:
        """Torques for the current state.

        Args:
            t: Time [s] (for time-varying gains).
            q: ``(x, y, heading, pan, tilt)``.
            v: Its time derivative.
            platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)``.
            reference: The desired arm trajectory at this instant.

        Returns:
            The torques and the errors.
        """
        pan_cmd, tilt_cmd, pan_error, tilt_error, model_v, model_a = self._law(
            self.schedule.at(t), q, v, platform_acceleration, reference
        )
        m11, m12, m22, h1, h2 = self.dynamics(q, model_v, model_a)
        return _make_command(
            (
                m11 * pan_cmd + m12 * tilt_cmd + h1,
                m12 * pan_cmd + m22 * tilt_cmd + h2,
                pan_error,
                tilt_error,
            )
        )

    def _law(
        self,
        gains: GainValues,
        q: np.ndarray,
        v: np.ndarray,
        platform_acceleration: np.ndarray,
        reference: PointingReference,
    ) -> tuple[float, float, float, float, np.ndarray, np.ndarray]:
        """Eq. 20's commanded accelerations, the errors, the model's motion."""
        pan_des, tilt_des, pan_rate_des, tilt_rate_des, pan_acc_des, tilt_acc_des = (
            reference
        )
        pan, tilt = gains
        pan_error = wrap_angle(q[3] - pan_des)
        tilt_error = q[4] - tilt_des
        pan_cmd = commanded_acceleration(
            pan_acc_des, v[3], pan_rate_des, pan_error, pan.kp, pan.kv
        )
        tilt_cmd = commanded_acceleration(
            tilt_acc_des, v[4], tilt_rate_des, tilt_error, tilt.kp, tilt.kv
        )
        return pan_cmd, tilt_cmd, pan_error, tilt_error, v, platform_acceleration
