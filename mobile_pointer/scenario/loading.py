"""Reading a scenario: TOML or a mapping, checked key by key, defaults filled.

Unknown keys, wrong types and out-of-range values raise
:class:`~mobile_pointer.errors.ScenarioError` naming the dotted key and the
valid range (made from the key's bound), before anything runs.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError, ScenarioError, ScenarioFileError
from ..files import read_toml
from ..keys import resolve_section
from ..values import ARM_JOINTS
from .conditions import IMU_KEYS, check_conditions
from .perception import check_perception
from .schema import MAX_FRAMES, MAX_SAMPLES, Scenario

__all__ = ["load_scenario", "require_output_limits", "resolve_scenario"]


@dataclass(frozen=True)
class _Wheels:
    wheel_radius: float = 1.0
    track: float = 1.0


#: Wheels for a route, which does not depend on them.
_ANY_WHEELS = _Wheels()


def resolve_scenario(data: Mapping[str, Any], source: str | None = None) -> Scenario:
    """Check a parsed scenario and fill in every default.

    Args:
        data: Nested tables, as parsed from TOML.
        source: Where it came from, for messages.

    Returns:
        The resolved scenario.

    Raises:
        ScenarioError: For an unknown key, a wrong type or a bad value.
    """
    scenario = resolve_section(Scenario(source=source), data, "", ScenarioError)
    _cross_checks(scenario)
    return scenario


def _motion_checks(scenario: Scenario) -> None:
    """Build the target's and the platform's motion once, naming bad keys.

    A CSV file's problem names the key, the file, the row and the column.
    """
    checks: list[tuple[str, str, Callable[[], object]]] = [
        ("target", scenario.target.kind, scenario.target_trajectory),
        ("platform", scenario.platform.kind, scenario.platform.wheel_speed_profile),
    ]
    if scenario.platform.kind != "wheel_speeds":  # built once, the run's own
        checks.append(
            (
                "platform",
                scenario.platform.kind,
                lambda: scenario.platform_trajectory(_ANY_WHEELS),
            )
        )
    attitude = scenario.platform.attitude
    if attitude.kind != "none":
        checks.append(("platform.attitude", attitude.kind, scenario.platform_attitude))
    for section, kind, build in checks:
        if kind == "csv" and not _section(scenario, section).csv:
            raise ScenarioError(
                f"{section}.csv", "", f"a CSV file when {section}.kind = 'csv'"
            )
        try:
            build()
        except InvalidInputError as exc:
            if kind == "csv":
                raise ScenarioError(
                    f"{section}.csv", exc.name, exc.valid, exc.detail
                ) from None
            name = exc.name  # an attitude's names its full key already
            if not name.startswith(f"{section}."):
                name = f"{section}.{name}"
            raise ScenarioError(name, exc.value, exc.valid, exc.detail) from None


def _section(scenario: Scenario, dotted: str) -> Any:
    """The section at a dotted name (``"platform.attitude"``)."""
    config: Any = scenario
    for part in dotted.split("."):
        config = getattr(config, part)
    return config


def _kind_checks(scenario: Scenario) -> None:
    """Refuse a key set for a kind other than the section's own.

    ``[target] velocity = [...]`` without ``kind = "velocity"`` would be
    read by no one: the message names the kind that reads it. A key at its
    default is never refused (``examples/paper.toml`` lists them all).
    """
    for section in ("target", "platform", "platform.attitude"):
        config = _section(scenario, section)
        default = type(config)()
        read = config.KIND_KEYS[config.kind]
        for names in config.KIND_KEYS.values():
            for name in names:
                value = getattr(config, name)
                if name in read or value == getattr(default, name):
                    continue
                readers = [k for k, keys in config.KIND_KEYS.items() if name in keys]
                raise ScenarioError(
                    f"{section}.{name}",
                    value,
                    f"its default {getattr(default, name)!r} with {section}.kind "
                    f"= {config.kind!r}, which does not read it",
                    f"only {section}.kind = "
                    + " or ".join(repr(k) for k in readers)
                    + " does: set the kind, or remove the key",
                )


#: What the loop does not take yet with a base attitude: ``(key, the value
#: it must keep, why)``.
_LEVEL_ONLY = (
    ("disturbance.yaw_acceleration", 0.0, "a platform yaw disturbance"),
    ("camera.rate", 0.0, "a camera (its pose is the planar one)"),
    ("arm.controller_model", "pinocchio", "the analytic model (planar Eqs. 16-17)"),
)


def _attitude_checks(scenario: Scenario) -> None:
    """Refuse what a base attitude does not combine with (naming both keys).

    ``controller.base_rotation_feedforward`` and the IMU's ``[sensors]`` keys
    are read only with an attitude.
    """
    kind = scenario.platform.attitude.kind
    feedforward = scenario.controller.base_rotation_feedforward
    if kind == "none":
        if feedforward != "full":
            raise ScenarioError(
                "controller.base_rotation_feedforward",
                feedforward,
                "its default 'full' with platform.attitude.kind = 'none', "
                "which does not read it",
                "only a base attitude ('waves' or 'csv') does: set "
                "platform.attitude.kind, or remove the key",
            )
        for name in IMU_KEYS:
            value = getattr(scenario.sensors, name)
            if value != 0.0:
                raise ScenarioError(
                    f"sensors.{name}",
                    value,
                    "0 with platform.attitude.kind = 'none', which has no "
                    "attitude to sense",
                    "only a base attitude ('waves' or 'csv') is measured by "
                    "the IMU: set platform.attitude.kind, or remove the key",
                )
        return
    for name, level, what in _LEVEL_ONLY:
        value = _section(scenario, name)
        if value != level:
            raise ScenarioError(
                name,
                value,
                f"{level!r} with platform.attitude.kind = {kind!r}",
                f"{what} is not simulated on a rolling base yet: set {name} "
                f"= {level!r}, or platform.attitude.kind = 'none'",
            )


def _cross_checks(scenario: Scenario) -> None:
    """Checks that involve several keys."""
    _kind_checks(scenario)
    _attitude_checks(scenario)
    check_conditions(
        scenario.controller,
        scenario.sensors,
        scenario.model_error,
        scenario.disturbance,
        scenario.arm.controller_model,
    )
    check_perception(
        scenario.camera, scenario.estimator, scenario.controller, scenario.sensors
    )
    _motion_checks(scenario)
    duration = scenario.simulation.duration
    if scenario.gains.horizon > duration:
        raise ScenarioError(
            "gains.horizon",
            scenario.gains.horizon,
            f"t_f <= simulation.duration = {duration:g} s (the errors "
            "at t_f must be simulated)",
        )
    for k, joint in enumerate(ARM_JOINTS):
        e0 = scenario.gains.design_initial_error[k]
        de0 = scenario.gains.design_initial_error_rate[k]
        if e0 == 0.0 and de0 == 0.0:
            raise ScenarioError(
                f"gains.design_initial_error[{k}]",
                e0,
                f"a non-zero {joint} error when its rate is 0 "
                "(J would vanish for every gain)",
            )


def require_output_limits(scenario: Scenario, animation: bool = True) -> None:
    """Refuse runs whose outputs would be unreasonably large.

    Args:
        scenario: The resolved scenario.
        animation: Also check the recording's frame count.

    Raises:
        ScenarioError: If the CSV would exceed ``MAX_SAMPLES`` rows, or the
            recording ``MAX_FRAMES`` frames.
    """
    duration = scenario.simulation.duration
    limits = [
        (
            "simulation.output_rate",
            scenario.simulation.output_rate,
            MAX_SAMPLES,
            "Hz",
            "samples",
        ),
    ]
    if animation:
        limits.append(
            (
                "animation.frame_rate",
                scenario.animation.frame_rate,
                MAX_FRAMES,
                "frames/s",
                "frames, about 10 MB",
            )
        )
    for name, rate, most, unit, what in limits:
        if duration * rate > most:
            raise ScenarioError(
                name,
                rate,
                f"<= {most / duration:g} {unit} for a {duration:g} s "
                f"run (at most {most} {what})",
            )


def load_scenario(source: str | Path | Mapping[str, Any] | None = None) -> Scenario:
    """A scenario from a TOML file, a mapping, or the paper's (None).

    Args:
        source: Path of a TOML file, nested tables, or None for the defaults.

    Returns:
        The resolved scenario.

    Raises:
        ScenarioFileError: If the file is missing, unreadable or not TOML.
        ScenarioError: For a bad key or value.
    """
    if source is None:
        return Scenario()
    if isinstance(source, Mapping):
        return resolve_scenario(source)
    path = Path(source)
    return resolve_scenario(
        read_toml(path, "scenario file", error=ScenarioFileError), str(path)
    )
