"""Scenario sections for real-world conditions (issue 11).

``[actuators]``, ``[controller]``, ``[sensors]``, ``[model_error]`` and
``[disturbance]``. Every default is the paper's ideal case (unlimited torque,
continuous exact control, exact sensors, exact model, no disturbance), so a
scenario without these sections runs exactly the paper's closed loop.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..control import CONTROL_LAWS
from ..errors import ScenarioError
from .fields import Bound, Choice, Real, Reals, Spec, _number, key

__all__ = [
    "ACTUATOR_LIMITS",
    "ActuatorsConfig",
    "ControllerConfig",
    "DisturbanceConfig",
    "Integer",
    "ModelErrorConfig",
    "SensorsConfig",
    "check_conditions",
]

#: Values of ``actuators.limits``.
ACTUATOR_LIMITS = ("none", "urdf")
_ARM = ("pan", "tilt")


@dataclass(frozen=True)
class Integer(Spec):
    """One whole number within a :class:`Bound` (a TOML integer)."""

    bound: Bound

    def describe(self) -> str:  # noqa: D102
        return f"an integer {self.bound.describe()}"

    def convert(self, value: Any) -> tuple[Any, str]:  # noqa: D102
        if isinstance(value, bool) or not isinstance(value, int):
            return None, "not an integer" if _number(value) is not None else (
                "not a number"
            )
        if not self.bound.holds(float(value)):
            return None, "out of range"
        return value, ""


_SCALE = Bound(0.1, 10.0)


@dataclass(frozen=True)
class ActuatorsConfig:
    """``[actuators]``: torque limits."""

    limits: str = key(
        "none",
        Choice(ACTUATOR_LIMITS),
        "'none' (the paper) or 'urdf' (saturate at the URDF effort limits)",
    )


@dataclass(frozen=True)
class ControllerConfig:
    """``[controller]``: control law, rate and latency."""

    law: str = key("computed_torque", Choice(CONTROL_LAWS), "control law")
    rate: float = key(
        0.0,
        Real(Bound(1.0, 100_000.0, "Hz", zero=True)),
        "controller rate [Hz]; 0 = continuous",
    )
    latency: float = key(
        0.0, Real(Bound(0.0, 1.0, "s")), "measurement to applied torque [s]"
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


@dataclass(frozen=True)
class ModelErrorConfig:
    """``[model_error]``: the controller's model against the plant."""

    mass_scale: tuple[float, ...] = key(
        (1.0, 1.0), Reals(_SCALE, _ARM), "controller's link masses / URDF"
    )
    inertia_scale: tuple[float, ...] = key(
        (1.0, 1.0), Reals(_SCALE, _ARM), "controller's link inertias / URDF"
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
