"""The closed loop at one instant: the simulation's right-hand side.

At time t and arm state ``(pan, tilt, pan_rate, tilt_rate)``: the platform
trajectory gives the platform's pose, velocity and acceleration; the pointing
IK (Eq. 6, corrected) the desired arm trajectory; the computed-torque
controller (Eqs. 18, 20, on its own model) the torques; and the plant
(Pinocchio ABA on a separate model object) the arm accelerations.

This is the integrator's hot path: plain floats, preallocated arrays, no
model look-ups, no input checks (the scenario was checked once).
"""

from __future__ import annotations

import numpy as np

from .control import ComputedTorqueController
from .plant import PrescribedPlatformPlant
from .platform import PlatformTrajectory, motion_in_world
from .pointing import reference_angles

__all__ = ["SAMPLE_FIELDS", "ClosedLoop"]

#: Names of the values returned by :meth:`ClosedLoop.sample`, in order.
SAMPLE_FIELDS = (
    "x",
    "y",
    "heading",
    "speed",
    "yaw_rate",
    "pan_des",
    "tilt_des",
    "pan_rate_des",
    "tilt_rate_des",
    "pan_acc_des",
    "tilt_acc_des",
    "tau_pan",
    "tau_tilt",
    "pan_error",
    "tilt_error",
    "pan_acc",
    "tilt_acc",
)


class ClosedLoop:
    """Platform, pointing IK, controller and plant, evaluated together.

    Args:
        platform: The prescribed platform motion.
        target: Target position in the world [m].
        pivot_height: Pivot height above the platform reference point [m].
        controller: The computed-torque controller.
        plant: The arm's forward dynamics.
    """

    def __init__(
        self,
        platform: PlatformTrajectory,
        target,
        pivot_height: float,
        controller: ComputedTorqueController,
        plant: PrescribedPlatformPlant,
    ) -> None:
        self.platform = platform
        self.target = tuple(float(v) for v in target)
        self.pivot_height = float(pivot_height)
        self.controller = controller
        self.plant = plant
        self._q = np.zeros(5)
        self._v = np.zeros(5)
        self._a = np.zeros(3)
        self.last_time = 0.0

    def sample(
        self, t: float, pan: float, tilt: float, pan_rate: float, tilt_rate: float
    ) -> tuple[float, ...]:
        """Everything at one instant, in ``SAMPLE_FIELDS`` order."""
        self.last_time = t
        x, y, heading, speed, yaw_rate, acc, yaw_acc = self.platform.kinematics(t)
        tx, ty, tz = self.target
        reference = reference_angles(
            tx, ty, tz, self.pivot_height, x, y, heading, speed, yaw_rate, acc, yaw_acc
        )
        vx, vy, ax, ay = motion_in_world(heading, speed, yaw_rate, acc)
        q, v, a = self._q, self._v, self._a
        q[0], q[1], q[2], q[3], q[4] = x, y, heading, pan, tilt
        v[0], v[1], v[2], v[3], v[4] = vx, vy, yaw_rate, pan_rate, tilt_rate
        a[0], a[1], a[2] = ax, ay, yaw_acc
        tau_pan, tau_tilt, pan_error, tilt_error = self.controller.command(
            t, q, v, a, reference
        )
        pan_acc, tilt_acc = self.plant.arm_acceleration(q, v, a, (tau_pan, tau_tilt))
        return (
            x,
            y,
            heading,
            speed,
            yaw_rate,
            *reference,
            tau_pan,
            tau_tilt,
            pan_error,
            tilt_error,
            pan_acc,
            tilt_acc,
        )

    def rhs(self, t: float, state: np.ndarray) -> tuple[float, float, float, float]:
        """d/dt of ``(pan, tilt, pan_rate, tilt_rate)`` (for ``solve_ivp``)."""
        pan, tilt, pan_rate, tilt_rate = state.tolist()
        values = self.sample(t, pan, tilt, pan_rate, tilt_rate)
        return pan_rate, tilt_rate, values[-2], values[-1]
