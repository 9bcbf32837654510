"""The scenario: a tree of frozen dataclasses, one per TOML section.

Defaults are the paper's Section 5 with our documented choices;
``examples/paper.toml`` shows and explains every key. Each key's bound is
written once, in its :func:`~mobile_pointer.simulation.fields.key`, and the
error messages are made from it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from ..control import GAIN_SETS
from ..dynamics import DYNAMICS_METHODS
from ..motion import (
    MAX_TIME,
    PlatformTrajectory,
    WheelSpeedProfile,
    default_wheel_speed_profile,
)
from ..robot import RobotParameters
from .conditions_schema import (
    ActuatorsConfig,
    ControllerConfig,
    DisturbanceConfig,
    ModelErrorConfig,
    SensorsConfig,
)
from .fields import Bound, Choice, Real, Reals, key

__all__ = [
    "GAIN_CHOICES",
    "MAX_FRAMES",
    "MAX_SAMPLES",
    "AnimationConfig",
    "ArmConfig",
    "GainsConfig",
    "JointGainsConfig",
    "PlatformConfig",
    "Scenario",
    "SimulationConfig",
    "TargetConfig",
]

#: Values of ``simulation.gains`` (and of ``--gains``).
GAIN_CHOICES = (*GAIN_SETS, "both", "all")
#: Most output samples (CSV rows) and recording frames of a run.
MAX_SAMPLES = 1_000_000
MAX_FRAMES = 15_000  # about 10 MB of animation.html

# Bounds keep every derived quantity finite (Q = weight / tolerance^2, the
# Riccati solution, the integrator's steps): far beyond any real robot.
_DISTANCE = Bound(0.0, 1e6, "m", magnitude=True)
_ANGLE = Bound(0.0, 1000.0, "rad", magnitude=True)
_ARM_RATE = Bound(0.0, 100.0, "rad/s", magnitude=True)
_WHEEL_SPEED = Bound(0.0, 1000.0, "rad/s", magnitude=True)
_WEIGHT = Real(Bound(1e-6, 1e6))
_ARM = ("pan", "tilt")
_DEFAULT_PROFILE = default_wheel_speed_profile()


@dataclass(frozen=True)
class TargetConfig:
    """``[target]``: what the arm points at."""

    position: tuple[float, ...] = key(
        (100.0, 100.0, 10.0),
        Reals(_DISTANCE, ("x", "y", "z")),
        "target in the world frame [m] (Table 2)",
    )


@dataclass(frozen=True)
class PlatformConfig:
    """``[platform]``: the prescribed motion, as wheel-speed knots."""

    initial_pose: tuple[float, ...] = key(
        (0.0, 0.0, 0.0),
        Reals((_DISTANCE, _DISTANCE, _ANGLE), ("x", "y", "heading")),
        "pose at t = 0 [m, m, rad]",
    )
    knot_times: tuple[float, ...] = key(
        tuple(_DEFAULT_PROFILE.times),
        Reals(Bound(0.0, MAX_TIME, "s"), at_least=1),
        "knot times [s], strictly increasing from 0",
    )
    right_wheel_speeds: tuple[float, ...] = key(
        tuple(_DEFAULT_PROFILE.right),
        Reals(_WHEEL_SPEED),
        "right-wheel speed at each knot [rad/s]",
    )
    left_wheel_speeds: tuple[float, ...] = key(
        tuple(_DEFAULT_PROFILE.left),
        Reals(_WHEEL_SPEED),
        "left-wheel speed at each knot [rad/s]",
    )

    def wheel_speed_profile(self) -> WheelSpeedProfile:
        """The platform's wheel-speed profile."""
        return WheelSpeedProfile(
            self.knot_times, self.right_wheel_speeds, self.left_wheel_speeds
        )


@dataclass(frozen=True)
class ArmConfig:
    """``[arm]``: the arm's initial state and the controller's model."""

    initial_position: tuple[float, ...] = key(
        (0.0, 0.0), Reals(_ANGLE, _ARM), "pan and tilt at t = 0 [rad]"
    )
    initial_velocity: tuple[float, ...] = key(
        (0.0, 0.0), Reals(_ARM_RATE, _ARM), "pan and tilt rates at t = 0 [rad/s]"
    )
    controller_model: str = key(
        "pinocchio", Choice(DYNAMICS_METHODS), "the controller's M_M and h_M"
    )


@dataclass(frozen=True)
class JointGainsConfig:
    """``[gains.pan]`` or ``[gains.tilt]``: Q and R of Eq. 28."""

    e_max: float = key(0.005, Real(Bound(1e-6, 10.0, "rad")), "admissible error")
    e_rate_max: float = key(
        0.01, Real(Bound(1e-6, 100.0, "rad/s")), "admissible error rate"
    )
    position_weight: float = key(3.0, _WEIGHT, "numerator of q_1 (3 pan, 2 tilt)")
    rate_weight: float = key(1.0, _WEIGHT, "numerator of q_2")
    input_weight: float = key(1.0, _WEIGHT, "r")


@dataclass(frozen=True)
class GainsConfig:
    """``[gains]``: the criterion's horizon and design initial condition."""

    horizon: float = key(1.0, Real(Bound(0.01, MAX_TIME, "s")), "t_f [s]")
    design_initial_error: tuple[float, ...] = key(
        (math.pi, math.pi),
        Reals(Bound(1e-6, 10.0, "rad", magnitude=True, zero=True), _ARM),
        "e0 the optimal gains are designed for [rad]",
    )
    design_initial_error_rate: tuple[float, ...] = key(
        (0.0, 0.0),
        Reals(Bound(1e-6, 100.0, "rad/s", magnitude=True, zero=True), _ARM),
        "de0 the optimal gains are designed for [rad/s]",
    )
    pan: JointGainsConfig = field(default_factory=JointGainsConfig)
    tilt: JointGainsConfig = field(
        default_factory=lambda: JointGainsConfig(position_weight=2.0)
    )


@dataclass(frozen=True)
class SimulationConfig:
    """``[simulation]``: what to run, for how long, how accurately."""

    gains: str = key("both", Choice(GAIN_CHOICES), "gain sets to simulate")
    duration: float = key(10.0, Real(Bound(0.01, MAX_TIME, "s")), "simulated time [s]")
    rtol: float = key(1e-7, Real(Bound(1e-13, 1e-3)), "Dormand-Prince rtol")
    atol: float = key(1e-9, Real(Bound(1e-15, 1e-3)), "Dormand-Prince atol")
    output_rate: float = key(
        100.0, Real(Bound(1.0, 10000.0, "Hz")), "CSV sample rate [Hz]"
    )


@dataclass(frozen=True)
class AnimationConfig:
    """``[animation]``: the recording."""

    gains: str = key("optimal", Choice(GAIN_SETS), "gain set shown")
    frame_rate: float = key(
        25.0, Real(Bound(1.0, 60.0, "frames/s")), "recording frame rate"
    )


@dataclass(frozen=True)
class Scenario:
    """A resolved scenario: every key present and checked.

    Attributes:
        target: ``[target]``.
        platform: ``[platform]``.
        arm: ``[arm]``.
        gains: ``[gains]`` with ``[gains.pan]`` and ``[gains.tilt]``.
        simulation: ``[simulation]``.
        animation: ``[animation]``.
        actuators: ``[actuators]`` (real-world conditions; defaults: ideal).
        controller: ``[controller]``.
        sensors: ``[sensors]``.
        model_error: ``[model_error]``.
        disturbance: ``[disturbance]``.
        source: The file it was read from, or None (not a key).
    """

    target: TargetConfig = field(default_factory=TargetConfig)
    platform: PlatformConfig = field(default_factory=PlatformConfig)
    arm: ArmConfig = field(default_factory=ArmConfig)
    gains: GainsConfig = field(default_factory=GainsConfig)
    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    animation: AnimationConfig = field(default_factory=AnimationConfig)
    actuators: ActuatorsConfig = field(default_factory=ActuatorsConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    sensors: SensorsConfig = field(default_factory=SensorsConfig)
    model_error: ModelErrorConfig = field(default_factory=ModelErrorConfig)
    disturbance: DisturbanceConfig = field(default_factory=DisturbanceConfig)
    source: str | None = field(default=None, compare=False)

    def gain_sets(self) -> tuple[str, ...]:
        """The gain sets to simulate, from ``simulation.gains``."""
        choice = self.simulation.gains
        return {"both": ("optimal", "riccati"), "all": GAIN_SETS}.get(choice, (choice,))

    def platform_trajectory(self, params: RobotParameters) -> PlatformTrajectory:
        """The platform's motion on a robot with these wheels (R_w, b)."""
        return PlatformTrajectory(
            self.platform.wheel_speed_profile(),
            params.wheel_radius,
            params.track,
            tuple(self.platform.initial_pose),  # type: ignore[arg-type]
        )

    def joint_gains(self, joint: str) -> JointGainsConfig:
        """``gains.pan`` or ``gains.tilt``."""
        return self.gains.pan if joint == "pan" else self.gains.tilt

    def as_dict(self) -> dict[str, Any]:
        """Nested plain dictionary (JSON- and TOML-ready), lists for tuples."""
        return _plain(dataclasses.asdict(self, dict_factory=_without_source))


def _without_source(items: list[tuple[str, Any]]) -> dict[str, Any]:
    return {k: v for k, v in items if k != "source"}


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return list(value)
    return value
