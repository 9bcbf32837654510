"""The closed loop at one instant: the simulation's right-hand side.

Platform state, pointing IK (Eq. 6, corrected), computed torque (Eqs. 18,
20, on the controller's model) and the plant (ABA on its own model), in that
order. This is the integrator's hot path: preallocated arrays, no look-ups,
no checks (the scenario was checked once). See ``docs/derivations.md``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..control import ComputedTorqueController
from ..dynamics import PrescribedPlatformPlant
from ..motion import PlatformTrajectory, motion_in_world
from ..pointing import PointingIK

__all__ = ["ClosedLoop", "LoopSample"]


class LoopSample(NamedTuple):
    """Everything the loop computes at one instant (SI units, radians).

    Attributes:
        x: Platform reference point, world x [m].
        y: World y [m].
        heading: Platform heading [rad].
        speed: Platform speed along its heading [m/s].
        yaw_rate: Platform yaw rate [rad/s].
        pan_des: Desired pan, in (-pi, pi] [rad].
        tilt_des: Desired tilt [rad].
        pan_rate_des: Desired pan rate [rad/s].
        tilt_rate_des: Desired tilt rate [rad/s].
        pan_acc_des: Desired pan acceleration [rad/s^2].
        tilt_acc_des: Desired tilt acceleration [rad/s^2].
        tau_pan: Pan torque [N m].
        tau_tilt: Tilt torque [N m].
        pan_error: Pan error, wrapped to (-pi, pi] [rad].
        tilt_error: Tilt error [rad].
        pan_acc: Pan acceleration of the plant [rad/s^2].
        tilt_acc: Tilt acceleration of the plant [rad/s^2].
    """

    x: float
    y: float
    heading: float
    speed: float
    yaw_rate: float
    pan_des: float
    tilt_des: float
    pan_rate_des: float
    tilt_rate_des: float
    pan_acc_des: float
    tilt_acc_des: float
    tau_pan: float
    tau_tilt: float
    pan_error: float
    tilt_error: float
    pan_acc: float
    tilt_acc: float


_make_sample = LoopSample._make  # the hot path's constructor


class ClosedLoop:
    """Platform, pointing IK, controller and plant, evaluated together.

    Args:
        platform: The prescribed platform motion.
        pointing: The pointing IK (target and pivot height).
        controller: The computed-torque controller.
        plant: The arm's forward dynamics.
    """

    def __init__(
        self,
        platform: PlatformTrajectory,
        pointing: PointingIK,
        controller: ComputedTorqueController,
        plant: PrescribedPlatformPlant,
    ) -> None:
        self.platform = platform
        self.pointing = pointing
        self.controller = controller
        self.plant = plant
        self._q = np.zeros(5)
        self._v = np.zeros(5)
        self._a = np.zeros(3)
        self.last_time = 0.0

    def sample(
        self, t: float, pan: float, tilt: float, pan_rate: float, tilt_rate: float
    ) -> LoopSample:
        """Everything at time t [s] for the arm state given [rad, rad/s]."""
        self.last_time = t
        p = self.platform.state(t)
        _, x, y, heading, speed, yaw_rate, acc, yaw_acc, _ = p
        reference = self.pointing.reference(p)
        vx, vy, ax, ay = motion_in_world(heading, speed, yaw_rate, acc)
        q, v, a = self._q, self._v, self._a
        q[0], q[1], q[2], q[3], q[4] = x, y, heading, pan, tilt
        v[0], v[1], v[2], v[3], v[4] = vx, vy, yaw_rate, pan_rate, tilt_rate
        a[0], a[1], a[2] = ax, ay, yaw_acc
        command = self.controller.command(t, q, v, a, reference)
        pan_acc, tilt_acc = self.plant.arm_acceleration(q, v, a, command[:2])
        return _make_sample(
            (x, y, heading, speed, yaw_rate, *reference, *command, pan_acc, tilt_acc)
        )

    def rhs(self, t: float, state: np.ndarray) -> tuple[float, float, float, float]:
        """d/dt of ``(pan, tilt, pan_rate, tilt_rate)`` (for ``solve_ivp``)."""
        pan, tilt, pan_rate, tilt_rate = state.tolist()
        sample = self.sample(t, pan, tilt, pan_rate, tilt_rate)
        return pan_rate, tilt_rate, sample.pan_acc, sample.tilt_acc
