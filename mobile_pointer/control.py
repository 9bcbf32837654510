"""Computed-torque control of the arm joints (Eqs. 18-22).

``u = M_M(q) v + h_M(q, q', q''_plat)`` (Eq. 18) cancels the arm dynamics of
Eq. 14, leaving ``q''_M = v`` (Eq. 19). With

    v = q''_des + K_v (q'_des - q') + K_p (q_des - q)            (Eq. 20)

the tracking error ``e = q_M - q_M^des`` (Eq. 21) obeys ``e'' + K_v e' + K_p e
= 0`` (Eq. 22). The pan error is wrapped to (-pi, pi]: the arm turns the
shortest way to the target.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .gains import FiniteHorizonGains, PDGains
from .pointing import PointingReference, wrap_angle

__all__ = ["ComputedTorqueController", "GainSchedule"]

ArmDynamics = Callable[
    [np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]
]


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
        if not self.time_varying:
            self._constant = (pan.kp, pan.kv, tilt.kp, tilt.kv)

    def at(self, t: float) -> tuple[float, float, float, float]:
        """``(kp_pan, kv_pan, kp_tilt, kv_tilt)`` at time t [s]."""
        if not self.time_varying:
            return self._constant
        pan = self.pan.at(t) if isinstance(self.pan, FiniteHorizonGains) else self.pan
        tilt = (
            self.tilt.at(t) if isinstance(self.tilt, FiniteHorizonGains) else self.tilt
        )
        return pan.kp, pan.kv, tilt.kp, tilt.kv


class ComputedTorqueController:
    """Arm torques by computed torque (Eqs. 18, 20).

    Args:
        dynamics: ``(q, v, platform_acceleration) -> (M_M, h_M)``, e.g.
            ``robot.arm_dynamics_function("pinocchio")``: the controller's
            model of the arm.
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
    ) -> tuple[np.ndarray, float, float, float, float]:
        """Torques for the current state.

        Args:
            t: Time [s] (for time-varying gains).
            q: ``(x, y, heading, pan, tilt)``.
            v: Its time derivative.
            platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)``.
            reference: Desired pan/tilt and derivatives (pointing IK).

        Returns:
            ``(tau, pan_acc_cmd, tilt_acc_cmd, pan_error, tilt_error)``:
            ``tau = (tau_pan, tau_tilt)`` [N m], the commanded accelerations
            v of Eq. 20 [rad/s^2], and the errors e of Eq. 21 [rad].
        """
        kp_pan, kv_pan, kp_tilt, kv_tilt = self.schedule.at(t)
        pan_error = wrap_angle(q[3] - reference.pan)
        tilt_error = q[4] - reference.tilt
        pan_cmd = (
            reference.pan_acc
            - kv_pan * (v[3] - reference.pan_rate)
            - kp_pan * pan_error
        )
        tilt_cmd = (
            reference.tilt_acc
            - kv_tilt * (v[4] - reference.tilt_rate)
            - kp_tilt * tilt_error
        )
        mass, bias = self.dynamics(q, v, platform_acceleration)
        tau = mass @ np.array([pan_cmd, tilt_cmd]) + bias
        return tau, pan_cmd, tilt_cmd, pan_error, tilt_error
