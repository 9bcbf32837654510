"""Computed-torque control of the arm joints (Eqs. 18-22).

``u = M_M(q) v + h_M(q, q', q''_plat)`` (Eq. 18) cancels the arm dynamics of
Eq. 14, leaving ``q''_M = v`` (Eq. 19). With

    v = q''_des + K_v (q'_des - q') + K_p (q_des - q)            (Eq. 20)

the tracking error ``e = q_M - q_M^des`` (Eq. 21) obeys ``e'' + K_v e' + K_p e
= 0`` (Eq. 22). The pan error is wrapped to (-pi, pi]: the arm turns the
shortest way to the target.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from .gains import PDGains
from .pointing import wrap_angle
from .riccati import FiniteHorizonGains

__all__ = ["ComputedTorqueController", "GainSchedule"]


class ArmDynamics(Protocol):
    """A model of Eq. 14: ``PinocchioArmDynamics`` or ``AnalyticArmDynamics``."""

    def entries(
        self, q: np.ndarray, v: np.ndarray, platform_acceleration
    ) -> tuple[float, float, float, float, float]:
        """``(M11, M12, M22, h1, h2)``."""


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
        dynamics: The controller's model of the arm, e.g.
            ``robot.arm_dynamics_function("pinocchio")``.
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
        platform_acceleration,
        reference: Sequence[float],
    ) -> tuple[float, float, float, float]:
        """Torques for the current state.

        Args:
            t: Time [s] (for time-varying gains).
            q: ``(x, y, heading, pan, tilt)``.
            v: Its time derivative.
            platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)``.
            reference: Desired ``(pan, tilt, pan_rate, tilt_rate, pan_acc,
                tilt_acc)``: a :class:`~mobile_pointer.pointing.PointingReference`
                or the tuple of :func:`~mobile_pointer.pointing.reference_angles`.

        Returns:
            ``(tau_pan, tau_tilt, pan_error, tilt_error)``: torques [N m] and
            the errors e of Eq. 21 [rad], the pan error wrapped.
        """
        pan_des, tilt_des, pan_rate_des, tilt_rate_des, pan_acc_des, tilt_acc_des = (
            reference
        )
        kp_pan, kv_pan, kp_tilt, kv_tilt = self.schedule.at(t)
        pan_error = wrap_angle(q[3] - pan_des)
        tilt_error = q[4] - tilt_des
        pan_cmd = pan_acc_des - kv_pan * (v[3] - pan_rate_des) - kp_pan * pan_error
        tilt_cmd = (
            tilt_acc_des - kv_tilt * (v[4] - tilt_rate_des) - kp_tilt * tilt_error
        )
        m11, m12, m22, h1, h2 = self.dynamics.entries(q, v, platform_acceleration)
        return (
            m11 * pan_cmd + m12 * tilt_cmd + h1,
            m12 * pan_cmd + m22 * tilt_cmd + h2,
            pan_error,
            tilt_error,
        )
