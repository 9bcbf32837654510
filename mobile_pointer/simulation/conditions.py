"""Real-world conditions from the scenario: sensors, disturbance, models.

Each builder returns what the closed loop needs, or None for the paper's
ideal case, so that the ideal run takes exactly the paper's path.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..control import ArmMeasurement
from ..dynamics import (
    ArmDynamics,
    DynamicsMethod,
    PinocchioArmDynamics,
    PrescribedPlatformPlant,
    arm_dynamics,
    scaled_arm_model,
    with_payload,
)
from ..motion import PlatformState
from ..motion.formulas import yaw_disturbance as yaw_disturbance_at
from ..robot import Robot
from ..scenario.conditions import DisturbanceConfig, ModelErrorConfig, SensorsConfig
from .closed_loop import Disturbance

__all__ = [
    "Sensors",
    "controller_model",
    "payload_direction",
    "plant_model",
    "yaw_disturbance",
]


class Sensors:
    """What the controller sees: quantised, noisy angles, rates, odometry.

    The plant's state is never changed; only the returned copies are. Draws
    come from one generator seeded once, eight normals per tick in a fixed
    order (pan, tilt, pan rate, tilt rate, speed, yaw rate, acceleration,
    yaw acceleration), so the same seed gives the same run bit for bit.

    With ``rates = "differentiated"`` (no rate sensor) the rates are the
    measured (quantised, noisy) angles' difference over the tick, through a
    first-order low-pass: ``r_k = r_(k-1) + a (d_k - r_(k-1))``, ``a = 1 -
    exp(-2 pi f_c dt)`` (``rate_cutoff`` f_c, ``dt`` the tick); the first
    tick's rates are 0 (no difference yet). The draws are the same.

    Args:
        config: ``[sensors]``.
        rate: The controller's rate [Hz] (for the differentiated rates).
    """

    def __init__(self, config: SensorsConfig, rate: float = 0.0) -> None:
        self.config = config
        self.step = math.tau / config.encoder_counts if config.encoder_counts else 0.0
        self.noisy = any((config.angle_noise, config.rate_noise, config.platform_noise))
        self.rng = np.random.default_rng(config.seed)
        self._draw = np.zeros(8)
        self.differentiated = config.rates == "differentiated" and rate > 0.0
        self._period = 1.0 / rate if rate > 0.0 else 0.0
        self._alpha = -math.expm1(-math.tau * config.rate_cutoff * self._period)
        self._last: tuple[float, float, float, float] | None = None

    @property
    def ideal(self) -> bool:
        """Whether the controller sees the exact state."""
        return self.step == 0.0 and not self.noisy and not self.differentiated

    def measure(
        self, pan: float, tilt: float, pan_rate: float, tilt_rate: float
    ) -> ArmMeasurement:
        """The arm's measurement at one tick (draws this tick's noise)."""
        measured = self._measure(pan, tilt, pan_rate, tilt_rate)
        if not self.differentiated:
            return measured
        return self._differentiated(measured)

    def _differentiated(self, measured: ArmMeasurement) -> ArmMeasurement:
        """The rates from the angles' difference, low-pass filtered."""
        pan, tilt = measured.pan, measured.tilt
        last, alpha, period = self._last, self._alpha, self._period
        if last is None:
            pan_rate = tilt_rate = 0.0
        else:
            pan_rate = last[2] + alpha * ((pan - last[0]) / period - last[2])
            tilt_rate = last[3] + alpha * ((tilt - last[1]) / period - last[3])
        self._last = (pan, tilt, pan_rate, tilt_rate)
        return ArmMeasurement(pan, tilt, pan_rate, tilt_rate)

    def _measure(
        self, pan: float, tilt: float, pan_rate: float, tilt_rate: float
    ) -> ArmMeasurement:
        if self.noisy:
            self._draw = self.rng.standard_normal(8)
        if self.step:
            pan = round(pan / self.step) * self.step
            tilt = round(tilt / self.step) * self.step
        if not self.noisy:
            return ArmMeasurement(pan, tilt, pan_rate, tilt_rate)
        n = self._draw
        angle, rate = self.config.angle_noise, self.config.rate_noise
        return ArmMeasurement(
            pan + angle * n[0],
            tilt + angle * n[1],
            pan_rate + rate * n[2],
            tilt_rate + rate * n[3],
        )

    def platform(self, state: PlatformState) -> PlatformState:
        """The odometry the feedforward uses (relative noise, this tick's)."""
        sigma = self.config.platform_noise
        if sigma == 0.0:
            return state
        n = self._draw
        return state._replace(
            speed=state.speed * (1.0 + sigma * n[4]),
            yaw_rate=state.yaw_rate * (1.0 + sigma * n[5]),
            acceleration=state.acceleration * (1.0 + sigma * n[6]),
            yaw_acceleration=state.yaw_acceleration * (1.0 + sigma * n[7]),
        )


def yaw_disturbance(config: DisturbanceConfig) -> Disturbance | None:
    """Heading offset ``A / w^2 (1 - cos w t)``, its rate and acceleration.

    The yaw acceleration is ``A cos(w t)`` with ``w = 2 pi f``: it starts
    from rest and the heading offset stays within ``[0, 2 A / w^2]``.
    """
    amplitude = config.yaw_acceleration
    if amplitude == 0.0:
        return None
    omega = math.tau * config.yaw_frequency
    return functools.partial(yaw_disturbance_at, amplitude, omega)


def controller_model(
    robot: Robot, method: DynamicsMethod, error: ModelErrorConfig
) -> ArmDynamics:
    """The controller's M_M, h_M: the URDF's, or a scaled copy (Pinocchio)."""
    if all(s == 1.0 for s in (*error.mass_scale, *error.inertia_scale)):
        return arm_dynamics(robot, method)
    scaled = scaled_arm_model(
        robot.model, error.mass_scale, error.inertia_scale, robot.arm_joints
    )
    return PinocchioArmDynamics(scaled, robot.to_pinocchio)


def payload_direction(robot: Robot) -> np.ndarray:
    """The pointing axis in the tilt joint's frame: where a payload sits.

    The paper's arm is the tilt frame's x; a real head's camera looks along
    its pointing axis, fixed to the tilt joint's body.
    """
    model = robot.model
    frame = model.frames[model.getFrameId(robot.pointing_frame)]
    joint = frame.parentJoint
    placement = frame.placement
    tilt = model.getJointId(robot.arm_joints.tilt)
    while joint != tilt and joint > 0:  # a frame on a body below the tilt's
        placement = model.jointPlacements[joint] * placement
        joint = model.parents[joint]
    return np.asarray(placement.rotation @ robot.pointing_axis, dtype=float)


def plant_model(robot: Robot, error: ModelErrorConfig) -> PrescribedPlatformPlant:
    """The plant: the URDF truth, plus the payload if there is one."""
    if error.payload_mass == 0.0:
        return PrescribedPlatformPlant(robot.model, robot.to_pinocchio)
    loaded = with_payload(
        robot.model,
        error.payload_mass,
        error.payload_distance,
        robot.arm_joints.tilt,
        payload_direction(robot),
    )
    return PrescribedPlatformPlant(loaded, robot.to_pinocchio)
