"""The scenario: a tree of frozen dataclasses, one per TOML section.

Defaults are the paper's Section 5 with our documented choices;
``examples/paper.toml`` shows and explains every key. Each key's bound is
written once, in its :func:`~mobile_pointer.keys.key`, and the error
messages are made from it.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Protocol, get_args

from ..choices import GAIN_CHOICES, GainChoice
from ..control import GAIN_SETS, GainSet
from ..dynamics import DYNAMICS_METHODS, DynamicsMethod
from ..keys import Bound, Choice, Flag, Real, Reals, key
from ..motion import MAX_TIME, Attitude, PlatformTrajectory, TargetTrajectory
from ..motion.tables import MAX_TABLE_BYTES
from ..values import ARM_JOINTS
from .conditions import (
    ActuatorsConfig,
    ControllerConfig,
    DisturbanceConfig,
    ModelErrorConfig,
    SensorsConfig,
)
from .motion import AttitudeConfig, PlatformConfig, RobotConfig, TargetConfig
from .perception import CameraConfig, EstimatorConfig

__all__ = [
    "GAIN_CHOICES",
    "MAX_FRAMES",
    "MAX_RHS_EVALUATIONS",
    "MAX_SAMPLES",
    "METHODS",
    "AnimationConfig",
    "ArmConfig",
    "GainChoice",
    "GainsConfig",
    "Integrator",
    "JointGainsConfig",
    "Method",
    "PlatformConfig",
    "RobotConfig",
    "Scenario",
    "SimulationConfig",
    "TargetConfig",
]

#: Most output samples (CSV rows) and recording frames of a run.
MAX_SAMPLES = 1_000_000
MAX_FRAMES = 15_000  # about 10 MB of animation.html
#: Integrators: Dormand-Prince (the paper's), compiled, or implicit (stiff
#: loops); ``simulation.method`` is one, or ``"auto"`` (the runner picks).
Integrator = Literal["RK45", "RK45-fast", "Radau", "LSODA"]
Method = Literal["auto", Integrator]
METHODS: tuple[Method, ...] = get_args(Method)
#: Most right-hand sides an RK45 run may be estimated to need (about 10 s);
#: past it the run is refused before it starts, pointing at Radau or LSODA.
MAX_RHS_EVALUATIONS = 200_000

# Bounds keep every derived quantity finite (Q = weight / tolerance^2, the
# Riccati solution, the integrator's steps): far beyond any real robot.
_DISTANCE = Bound(0.0, 1e6, "m", magnitude=True)
_ANGLE = Bound(0.0, 1000.0, "rad", magnitude=True)
_ARM_RATE = Bound(0.0, 100.0, "rad/s", magnitude=True)
# Two turns either way of a continuous pan: more is a value in degrees by
# mistake (90 would be 14 turns), never a start a user means.
_INITIAL_ANGLE = Bound(0.0, 4.0 * math.pi, "rad", magnitude=True)
_WEIGHT = Real(Bound(1e-6, 1e6))


class Wheels(Protocol):
    """Anything with drive wheels: a robot, or its parameters."""

    @property
    def wheel_radius(self) -> float:
        """Wheel radius R_w [m]."""
        ...

    @property
    def track(self) -> float:
        """Track b [m]."""
        ...


@dataclass(frozen=True)
class ArmConfig:
    """``[arm]``: the arm's initial state, the controller's model, the stops."""

    initial_position: tuple[float, ...] = key(
        (0.0, 0.0),
        Reals(_INITIAL_ANGLE, ARM_JOINTS),
        "pan and tilt at t = 0 [rad]",
    )
    initial_velocity: tuple[float, ...] = key(
        (0.0, 0.0), Reals(_ARM_RATE, ARM_JOINTS), "pan and tilt rates at t = 0 [rad/s]"
    )
    controller_model: DynamicsMethod = key(
        "pinocchio", Choice(DYNAMICS_METHODS), "the controller's M_M and h_M"
    )
    joint_stops: bool = key(
        True,
        Flag(),
        "the URDF's position limits are inelastic stops of the plant (false: none)",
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
        Reals(Bound(1e-6, 10.0, "rad", magnitude=True, zero=True), ARM_JOINTS),
        "e0 the optimal gains are designed for [rad]",
    )
    design_initial_error_rate: tuple[float, ...] = key(
        (0.0, 0.0),
        Reals(Bound(1e-6, 100.0, "rad/s", magnitude=True, zero=True), ARM_JOINTS),
        "de0 the optimal gains are designed for [rad/s]",
    )
    pan: JointGainsConfig = field(default_factory=JointGainsConfig)
    tilt: JointGainsConfig = field(
        default_factory=lambda: JointGainsConfig(position_weight=2.0)
    )


@dataclass(frozen=True)
class SimulationConfig:
    """``[simulation]``: what to run, for how long, how accurately."""

    gains: GainChoice = key("both", Choice(GAIN_CHOICES), "gain sets to simulate")
    duration: float = key(10.0, Real(Bound(0.01, MAX_TIME, "s")), "simulated time [s]")
    method: Method = key(
        "auto",
        Choice(METHODS),
        "integrator: auto (chosen per run, summary.json's method_run), RK45 "
        "(Dormand-Prince, the paper), RK45-fast (compiled), Radau/LSODA (stiff)",
    )
    rtol: float = key(1e-7, Real(Bound(1e-13, 1e-3)), "integrator rtol")
    atol: float = key(1e-9, Real(Bound(1e-15, 1e-3)), "integrator atol")
    output_rate: float = key(
        100.0, Real(Bound(1.0, 10000.0, "Hz")), "CSV sample rate [Hz]"
    )


@dataclass(frozen=True)
class AnimationConfig:
    """``[animation]``: the recording."""

    gains: GainSet = key("optimal", Choice(GAIN_SETS), "gain set shown")
    frame_rate: float = key(
        25.0, Real(Bound(1.0, 60.0, "frames/s")), "recording frame rate"
    )


@dataclass(frozen=True)
class Scenario:
    """A resolved scenario: every key present and checked.

    Attributes:
        robot: ``[robot]``.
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
        camera: ``[camera]`` (default: none).
        estimator: ``[estimator]`` (default: the oracle).
        source: The file it was read from, or None (not a key).
    """

    robot: RobotConfig = field(default_factory=RobotConfig)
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
    camera: CameraConfig = field(default_factory=CameraConfig)
    estimator: EstimatorConfig = field(default_factory=EstimatorConfig)
    source: str | None = field(default=None, compare=False)

    def gain_sets(self) -> tuple[GainSet, ...]:
        """The gain sets to simulate, from ``simulation.gains``."""
        choice = self.simulation.gains
        if choice == "both":
            return ("optimal", "riccati")
        if choice == "all":
            return GAIN_SETS
        return (choice,)

    @property
    def base_dir(self) -> Path:
        """Where relative file paths start: the scenario file's folder."""
        return Path(self.source).parent if self.source else Path.cwd()

    def platform_trajectory(self, wheels: Wheels) -> PlatformTrajectory:
        """The platform's motion on a robot with these wheels (R_w, b).

        Built once per platform section and wheel geometry (the position
        tables take milliseconds, smoothing a record seconds; a sweep asks
        for the same one often); a route (waypoints, a record) once for any
        wheels, a record once per content of its file (its SHA-256).
        """
        radius, track = wheels.wheel_radius, wheels.track
        if self.platform.kind != "wheel_speeds":  # a route ignores the wheels:
            radius = track = 1.0  # one trajectory for every robot, built once
        stamp: str | None = None
        if self.platform.kind == "csv":
            stamp = _file_stamp(self.platform.csv, self.base_dir)
            if stamp is None:  # the drive names the file and the problem
                return _trajectory.__wrapped__(
                    self.platform, radius, track, self.base_dir
                )
        return _trajectory(self.platform, radius, track, self.base_dir, stamp)

    def platform_attitude(self) -> Attitude | None:
        """The base's attitude (``[platform.attitude]``); None if level.

        None for ``kind = "none"``: the loop is then the planar one, bit for
        bit. A log is smoothed once per content of its file (its SHA-256).
        """
        config = self.platform.attitude
        if config.kind == "none":
            return None
        stamp: str | None = None
        if config.kind == "csv":
            stamp = _file_stamp(config.csv, self.base_dir)
            if stamp is None:  # the attitude names the file and the problem
                return config.attitude(self.base_dir)
        return _attitude(config, self.base_dir, stamp)

    def target_trajectory(self) -> TargetTrajectory:
        """The target's motion (from a file: once per content of the file)."""
        if self.target.kind != "csv":
            return _target(self.target, self.base_dir)
        stamp = _file_stamp(self.target.csv, self.base_dir)
        if stamp is None:  # the target names the file and the problem
            return self.target.trajectory(self.base_dir)
        return _target(self.target, self.base_dir, stamp)

    def joint_gains(self, joint: str) -> JointGainsConfig:
        """``gains.pan`` or ``gains.tilt``."""
        return self.gains.pan if joint == "pan" else self.gains.tilt

    def as_dict(self) -> dict[str, Any]:
        """Nested plain dictionary (JSON- and TOML-ready), lists for tuples."""
        return _plain(dataclasses.asdict(self, dict_factory=_without_source))


def _file_stamp(name: str, base: Path) -> str | None:
    """SHA-256 of a regular file within the table size limit, else None."""
    path = Path(name)
    path = path if path.is_absolute() else base / path
    try:
        if not path.is_file() or path.stat().st_size > MAX_TABLE_BYTES:
            return None
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


@functools.lru_cache(maxsize=64)
def _target(
    target: TargetConfig, base: Path, stamp: str | None = None
) -> TargetTrajectory:
    """The target's motion (``stamp``: its file's hash, a cache key)."""
    return target.trajectory(base)


@functools.lru_cache(maxsize=64)
def _attitude(
    config: AttitudeConfig, base: Path, stamp: str | None = None
) -> Attitude | None:
    """The attitude (``stamp``: its log's hash, a cache key)."""
    return config.attitude(base)


@functools.lru_cache(maxsize=64)
def _trajectory(
    platform: PlatformConfig,
    wheel_radius: float,
    track: float,
    base: Path,
    stamp: str | None = None,
) -> PlatformTrajectory:
    """The trajectory (``stamp``: the route file's hash, a cache key)."""
    drive = platform.drive(wheel_radius, track, base)
    return PlatformTrajectory(
        drive, getattr(drive, "start_pose", platform.initial_pose)
    )


def _without_source(items: list[tuple[str, Any]]) -> dict[str, Any]:
    return {k: v for k, v in items if k != "source"}


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return list(value)
    return value
