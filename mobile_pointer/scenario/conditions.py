"""Scenario sections for real-world conditions (``docs/robustness.md``).

``[actuators]``, ``[controller]``, ``[sensors]``, ``[model_error]`` and
``[disturbance]``. Every default is the paper's ideal case (unlimited torque,
continuous exact control, exact sensors, exact model, no disturbance), so a
scenario without these sections runs exactly the paper's closed loop.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

from ..control import CONTROL_LAWS, ControlLaw
from ..errors import ScenarioError
from ..keys import Bound, Choice, Integer, Real, Reals, key
from ..values import ARM_JOINTS

__all__ = [
    "ACTUATOR_LIMITS",
    "BASE_ROTATION_FEEDFORWARDS",
    "IMU_KEYS",
    "RATE_SOURCES",
    "ActuatorLimits",
    "ActuatorsConfig",
    "BaseRotationFeedforward",
    "ControllerConfig",
    "DisturbanceConfig",
    "ModelErrorConfig",
    "RateSource",
    "SensorsConfig",
    "check_conditions",
]

#: Values of ``actuators.limits``.
ActuatorLimits = Literal["none", "urdf"]
ACTUATOR_LIMITS: tuple[ActuatorLimits, ...] = get_args(ActuatorLimits)


_SCALE = Bound(0.1, 10.0)

#: Values of ``controller.base_rotation_feedforward``: what the controller's
#: feedforward knows of the base's attitude (``[platform.attitude]``).
BaseRotationFeedforward = Literal["full", "none"]
BASE_ROTATION_FEEDFORWARDS: tuple[BaseRotationFeedforward, ...] = get_args(
    BaseRotationFeedforward
)

#: Values of ``sensors.rates``: a rate sensor, or the encoders' difference.
RateSource = Literal["measured", "differentiated"]
RATE_SOURCES: tuple[RateSource, ...] = get_args(RateSource)

#: The ``[sensors]`` keys of the base's IMU: read only with a
#: ``[platform.attitude]``, at the controller's ticks.
IMU_KEYS: tuple[str, ...] = ("attitude_noise", "heave_noise", "gyro_noise", "imu_rate")


@dataclass(frozen=True)
class ActuatorsConfig:
    """``[actuators]``: torque limits."""

    limits: ActuatorLimits = key(
        "none",
        Choice(ACTUATOR_LIMITS),
        "'none' (the paper) or 'urdf' (saturate at the URDF effort limits)",
    )


@dataclass(frozen=True)
class ControllerConfig:
    """``[controller]``: control law, rate and latency."""

    law: ControlLaw = key("computed_torque", Choice(CONTROL_LAWS), "control law")
    rate: float = key(
        0.0,
        Real(Bound(1.0, 100_000.0, "Hz", zero=True)),
        "controller rate [Hz]; 0 = continuous",
    )
    latency: float = key(
        0.0, Real(Bound(0.0, 1.0, "s")), "measurement to applied torque [s]"
    )
    base_rotation_feedforward: BaseRotationFeedforward = key(
        "full",
        Choice(BASE_ROTATION_FEEDFORWARDS),
        "with a platform.attitude: 'full' (the attitude's rates and "
        "accelerations in the IK's rates and in h_M) or 'none' (its pose only)",
    )


@dataclass(frozen=True)
class SensorsConfig:
    """``[sensors]``: what the controller sees (never the plant's state)."""

    seed: int = key(0, Integer(Bound(0.0, 1e9)), "noise generator seed")
    encoder_counts: int = key(
        0,
        Integer(Bound(16.0, 2.0**30, "counts/rev", zero=True)),
        "encoder counts per revolution",
    )
    angle_noise: float = key(0.0, Real(Bound(0.0, 1.0, "rad")), "std [rad]")
    rate_noise: float = key(0.0, Real(Bound(0.0, 10.0, "rad/s")), "std [rad/s]")
    platform_noise: float = key(
        0.0, Real(Bound(0.0, 1.0)), "relative std of the odometry feedforward"
    )
    rates: RateSource = key(
        "measured",
        Choice(RATE_SOURCES),
        "'measured' (a rate sensor) or 'differentiated' (from the encoder angles)",
    )
    rate_cutoff: float = key(
        20.0,
        Real(Bound(0.01, 100_000.0, "Hz")),
        "cutoff of the differentiated rates' first-order low-pass [Hz]",
    )
    attitude_noise: float = key(
        0.0,
        Real(Bound(0.0, 1.0, "rad")),
        "IMU: std of the measured base roll and pitch [rad] (platform.attitude)",
    )
    heave_noise: float = key(
        0.0, Real(Bound(0.0, 10.0, "m")), "IMU: std of the measured heave [m]"
    )
    gyro_noise: float = key(
        0.0,
        Real(Bound(0.0, 10.0, "rad/s")),
        "IMU: std of the measured roll and pitch rates [rad/s]",
    )
    imu_rate: float = key(
        0.0,
        Real(Bound(1.0, 100_000.0, "Hz", zero=True)),
        "IMU sample rate [Hz], held between samples; 0 = read at every tick",
    )


@dataclass(frozen=True)
class ModelErrorConfig:
    """``[model_error]``: the controller's model against the plant."""

    mass_scale: tuple[float, ...] = key(
        (1.0, 1.0), Reals(_SCALE, ARM_JOINTS), "controller's link masses / URDF"
    )
    inertia_scale: tuple[float, ...] = key(
        (1.0, 1.0), Reals(_SCALE, ARM_JOINTS), "controller's link inertias / URDF"
    )
    payload_mass: float = key(
        0.0, Real(Bound(0.0, 20.0, "kg")), "point mass on the plant's arm [kg]"
    )
    payload_distance: float = key(
        0.30, Real(Bound(0.0, 2.0, "m")), "payload from the tilt axis [m]"
    )


@dataclass(frozen=True)
class DisturbanceConfig:
    """``[disturbance]``: a platform yaw oscillation the controller ignores."""

    yaw_acceleration: float = key(
        0.0, Real(Bound(0.0, 100.0, "rad/s^2")), "amplitude [rad/s^2]"
    )
    yaw_frequency: float = key(0.0, Real(Bound(0.0, 100.0, "Hz")), "frequency [Hz]")


def check_conditions(
    controller: ControllerConfig,
    sensors: SensorsConfig,
    model_error: ModelErrorConfig,
    disturbance: DisturbanceConfig,
    controller_model: str,
) -> None:
    """Checks across the condition keys (each names the key to change).

    Raises:
        ScenarioError: A latency or a sensor imperfection without a
            controller rate (both act at the controller's ticks), a yaw
            amplitude without a frequency, or a scaled model with the
            analytic controller model (only the Pinocchio model is scaled).
    """
    if controller.rate == 0.0:
        for name, value in (
            ("controller.latency", controller.latency),
            ("sensors.encoder_counts", sensors.encoder_counts),
            ("sensors.angle_noise", sensors.angle_noise),
            ("sensors.rate_noise", sensors.rate_noise),
            ("sensors.platform_noise", sensors.platform_noise),
            *((f"sensors.{name}", getattr(sensors, name)) for name in IMU_KEYS),
        ):
            if value != 0:
                raise ScenarioError(
                    name,
                    value,
                    "0 while controller.rate = 0 (continuous control); set "
                    "controller.rate > 0 (it acts at the controller's ticks)",
                )
    if disturbance.yaw_acceleration > 0.0 and disturbance.yaw_frequency == 0.0:
        raise ScenarioError(
            "disturbance.yaw_frequency",
            0.0,
            "a frequency in (0, 100] Hz when disturbance.yaw_acceleration > 0",
        )
    scales = (*model_error.mass_scale, *model_error.inertia_scale)
    scaled = any(s != 1.0 for s in scales)
    if scaled and controller_model != "pinocchio":
        raise ScenarioError(
            "arm.controller_model",
            controller_model,
            "'pinocchio' when model_error scales the controller's model",
        )
