"""Scenario files (TOML): every parameter of a run, the paper's by default.

``examples/paper.toml`` shows and explains every key. A scenario file may
give any subset; missing keys take the defaults below (the paper's Section 5
with our documented choices). Unknown keys, wrong types and out-of-range
values raise :class:`~mobile_pointer.errors.ScenarioError` naming the key and
the valid range, before anything runs.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .configuration import ARM_JOINTS
from .errors import InvalidInputError, ScenarioError
from .scenario_schema import (
    GAIN_CHOICES,
    GAIN_SETS,
    MAX_FRAMES,
    MAX_SAMPLES,
    SCHEMA,
    Key,
)
from .wheel_speeds import WheelSpeedProfile

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = [
    "GAIN_CHOICES",
    "GAIN_SETS",
    "Scenario",
    "load_scenario",
    "require_output_limits",
    "resolve_scenario",
    "wheel_speed_profile",
]


@dataclass(frozen=True)
class Scenario:
    """A resolved scenario: every key present, every value checked.

    Attributes:
        values: ``{section: {key: value}}``, sections and keys as in ``SCHEMA``.
        source: The file it was read from, or None for the defaults.
    """

    values: Mapping[str, Mapping[str, Any]]
    source: str | None = None

    def __getitem__(self, dotted: str) -> Any:
        """Value of ``"section.key"`` (e.g. ``"gains.pan.e_max"``)."""
        section, key = dotted.rsplit(".", 1)
        return self.values[section][key]

    def gain_sets(self) -> tuple[str, ...]:
        """The gain sets to simulate, from ``simulation.gains``."""
        choice = self["simulation.gains"]
        return {"both": ("optimal", "riccati"), "all": GAIN_SETS}.get(choice, (choice,))

    def as_dict(self) -> dict[str, Any]:
        """Nested plain dictionary (JSON-ready), sub-sections nested."""
        out: dict[str, Any] = {}
        for section, keys in self.values.items():
            node = out
            for part in section.split("."):
                node = node.setdefault(part, {})
            node.update(
                {k: (list(v) if isinstance(v, tuple) else v) for k, v in keys.items()}
            )
        return out


def _convert(dotted: str, spec: Key, value: Any) -> Any:
    given = value

    def fail(detail: str = "") -> ScenarioError:
        return ScenarioError(dotted, given, spec.valid, detail)

    if spec.kind == "text":
        if not isinstance(value, str):
            raise fail("not a string")
    elif spec.kind == "numbers":
        if not isinstance(value, list) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
        ):
            raise fail("not a list of numbers")
        value = tuple(float(v) for v in value)
    else:
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise fail("not a number")
        value = float(value)
    if not spec.check(value):
        raise fail()
    return value


def resolve_scenario(data: Mapping[str, Any], source: str | None = None) -> Scenario:
    """Check a parsed scenario and fill in every default.

    Args:
        data: Parsed TOML (nested tables).
        source: Where it came from, for messages.

    Returns:
        The resolved scenario.

    Raises:
        ScenarioError: For an unknown key, a wrong type or a bad value.
    """
    values: dict[str, dict[str, Any]] = {s: {} for s in SCHEMA}

    def walk(table: Mapping[str, Any], prefix: str) -> None:
        for key, value in table.items():
            dotted = f"{prefix}{key}"
            if dotted in SCHEMA:
                if not isinstance(value, Mapping):
                    raise ScenarioError(
                        dotted, value, f"a table of keys {sorted(SCHEMA[dotted])}"
                    )
                walk(value, dotted + ".")
                continue
            section = prefix[:-1]
            if section not in SCHEMA or key not in SCHEMA[section]:
                valid = (
                    sorted(SCHEMA[section])
                    if section in SCHEMA
                    else sorted(s for s in SCHEMA if "." not in s)
                )
                raise ScenarioError(
                    dotted, value, f"a known key; valid here: {valid}", "unknown key"
                )
            values[section][key] = _convert(dotted, SCHEMA[section][key], value)

    walk(data, "")
    for section, keys in SCHEMA.items():
        for key, spec in keys.items():
            if key not in values[section]:
                default = spec.default
                values[section][key] = (
                    tuple(default) if isinstance(default, list) else default
                )
    scenario = Scenario(values, source)
    _cross_checks(scenario)
    return scenario


def _cross_checks(scenario: Scenario) -> None:
    """Checks that involve several keys."""
    times = scenario["platform.knot_times"]
    for key in ("right_wheel_speeds", "left_wheel_speeds"):
        speeds = scenario[f"platform.{key}"]
        if len(speeds) != len(times):
            raise ScenarioError(
                f"platform.{key}",
                list(speeds),
                f"{len(times)} speeds, one per entry of knot_times",
            )
    try:
        wheel_speed_profile(scenario)
    except InvalidInputError as exc:  # name the scenario key, not the argument
        if exc.name == "wheel speed knots":  # the counts: blame the times
            raise ScenarioError(
                "platform.knot_times",
                list(times),
                "at least one knot time, starting at 0",
            ) from None
        names = {
            "times": "platform.knot_times",
            "right": "platform.right_wheel_speeds",
            "left": "platform.left_wheel_speeds",
        }
        key, valid = exc.name, exc.valid
        for old, new in names.items():
            key, valid = key.replace(old, new), valid.replace(f"{old}[", f"{new}[")
        raise ScenarioError(key, exc.value, valid) from None
    duration = scenario["simulation.duration"]
    if scenario["gains.horizon"] > duration:
        raise ScenarioError(
            "gains.horizon",
            scenario["gains.horizon"],
            f"t_f <= simulation.duration = {duration:g} s (the errors "
            "at t_f must be simulated)",
        )
    for k, joint in enumerate(ARM_JOINTS):
        e0 = scenario["gains.design_initial_error"][k]
        de0 = scenario["gains.design_initial_error_rate"][k]
        if e0 == 0.0 and de0 == 0.0:
            raise ScenarioError(
                f"gains.design_initial_error[{k}]",
                e0,
                f"a non-zero {joint} error when its rate is 0 "
                "(J would vanish for every gain)",
            )


def require_output_limits(scenario: Scenario, animation: bool = True) -> None:
    """Refuse runs whose outputs would be unreasonably large.

    Called by the commands that write a trajectory and a recording
    (``simulate``, ``view``), before they simulate.

    Args:
        scenario: The resolved scenario.
        animation: Also check the recording's frame count.

    Raises:
        ScenarioError: If the CSV would exceed ``MAX_SAMPLES`` rows, or the
            recording ``MAX_FRAMES`` frames.
    """
    duration = scenario["simulation.duration"]
    limits = [("simulation.output_rate", MAX_SAMPLES, "Hz", "samples")]
    if animation:
        limits.append(
            ("animation.frame_rate", MAX_FRAMES, "frames/s", "frames, about 10 MB")
        )
    for key, most, unit, what in limits:
        if duration * scenario[key] > most:
            raise ScenarioError(
                key,
                scenario[key],
                f"<= {most / duration:g} {unit} for a {duration:g} s "
                f"run (at most {most} {what})",
            )


def wheel_speed_profile(scenario: Scenario) -> WheelSpeedProfile:
    """The platform's wheel-speed profile of a scenario."""
    return WheelSpeedProfile(
        scenario["platform.knot_times"],
        scenario["platform.right_wheel_speeds"],
        scenario["platform.left_wheel_speeds"],
    )


def load_scenario(path: str | Path | None = None) -> Scenario:
    """Read and resolve a scenario file; the paper's scenario if None.

    Raises:
        ScenarioError: If the file is missing, is not valid TOML, or holds a
            bad key or value.
    """
    if path is None:
        return resolve_scenario({})
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ScenarioError("--config", str(path), "an existing TOML file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(
            "--config", str(path), "a readable UTF-8 file", str(exc)
        ) from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError("--config", str(path), "valid TOML", str(exc)) from None
    return resolve_scenario(data, str(path))
