"""Reading a scenario: TOML or a mapping, checked key by key, defaults filled.

Unknown keys, wrong types and out-of-range values raise
:class:`~mobile_pointer.errors.ScenarioError` naming the dotted key and the
valid range (made from the key's bound), before anything runs.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import stat
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError, ScenarioError, ScenarioFileError
from .conditions_schema import check_conditions
from .fields import Spec
from .schema import MAX_FRAMES, MAX_SAMPLES, MAX_SCENARIO_BYTES, Scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["load_scenario", "require_output_limits"]


_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _key_text(name: str) -> str:
    """A key as TOML writes it: quoted unless bare (``"gains.pan"`` is one key)."""
    if _BARE_KEY.fullmatch(name):
        return name
    text = json.dumps(name)
    return text if len(text) <= 60 else f'{text[:40]}..." ({len(name)} characters)'


def _section_fields(section: Any) -> dict[str, dataclasses.Field]:
    return {f.name: f for f in dataclasses.fields(section) if f.name != "source"}


def _resolve_section(default: Any, table: Mapping[str, Any], prefix: str) -> Any:
    """``default`` with the keys of ``table`` checked and put in."""
    known = _section_fields(default)
    changes: dict[str, Any] = {}
    for name, value in table.items():
        dotted = f"{prefix}{_key_text(name)}"
        spec_field = known.get(name)
        if spec_field is None:
            raise ScenarioError(
                dotted,
                value,
                f"a known key; valid here: {sorted(known)}",
                "unknown key",
            )
        spec: Spec | None = spec_field.metadata.get("spec")
        if spec is None:  # a sub-section
            if not isinstance(value, Mapping):
                keys = sorted(_section_fields(getattr(default, name)))
                raise ScenarioError(dotted, value, f"a table of keys {keys}")
            changes[name] = _resolve_section(
                getattr(default, name), value, f"{dotted}."
            )
            continue
        converted, reason = spec.convert(value)
        if reason:
            raise ScenarioError(dotted, value, spec.describe(), reason)
        changes[name] = converted
    return dataclasses.replace(default, **changes)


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
    scenario = _resolve_section(Scenario(source=source), data, "")
    _cross_checks(scenario)
    return scenario


def _motion_checks(scenario: Scenario) -> None:
    """Build the target's and the platform's motion once, naming bad keys.

    A CSV file's problem names the key, the file, the row and the column.
    """
    checks = [
        ("target", scenario.target.kind, scenario.target_trajectory),
        ("platform", scenario.platform.kind, scenario.platform.wheel_speed_profile),
    ]
    if scenario.platform.kind != "wheel_speeds":  # no wheels needed: R_w = b = 1
        checks.append(
            (
                "platform",
                scenario.platform.kind,
                lambda: scenario.platform.drive(1.0, 1.0, scenario.base_dir),
            )
        )
    for section, kind, build in checks:
        if kind == "csv" and not getattr(scenario, section).csv:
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
            raise ScenarioError(
                f"{section}.{exc.name}", exc.value, exc.valid, exc.detail
            ) from None


def _cross_checks(scenario: Scenario) -> None:
    """Checks that involve several keys."""
    check_conditions(
        scenario.controller,
        scenario.sensors,
        scenario.model_error,
        scenario.disturbance,
        scenario.arm.controller_model,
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
    for k, joint in enumerate(("pan", "tilt")):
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


def _read_scenario_file(path: Path) -> str:
    """The text of a scenario file: a regular file of at most MAX_SCENARIO_BYTES.

    The type and size are checked before anything is read, so a device
    (``/dev/zero``) or a FIFO is refused instead of read without end.

    Raises:
        ScenarioFileError: For a special file or one that is too large.
        OSError: If it cannot be opened or read.
    """
    valid = f"a regular TOML file of at most {MAX_SCENARIO_BYTES} bytes"
    info = os.stat(path)  # follows symlinks; never blocks, unlike open()
    if not stat.S_ISREG(info.st_mode):
        kind = "a directory" if stat.S_ISDIR(info.st_mode) else "not a regular file"
        raise ScenarioFileError("scenario file", str(path), valid, kind)
    if info.st_size > MAX_SCENARIO_BYTES:
        raise ScenarioFileError(
            "scenario file", str(path), valid, f"{info.st_size} bytes"
        )
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    with os.fdopen(fd, "rb") as handle:
        if not stat.S_ISREG(os.fstat(handle.fileno()).st_mode):  # replaced since
            raise ScenarioFileError("scenario file", str(path), valid, "not a file")
        raw = handle.read(MAX_SCENARIO_BYTES + 1)
    if len(raw) > MAX_SCENARIO_BYTES:  # grew since the check
        raise ScenarioFileError("scenario file", str(path), valid, "too large")
    return raw.decode("utf-8")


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
    try:
        data = tomllib.loads(_read_scenario_file(path))
    except FileNotFoundError:
        raise ScenarioFileError(
            "scenario file", str(path), "an existing TOML file"
        ) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioFileError(
            "scenario file", str(path), "a readable UTF-8 file", str(exc)
        ) from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioFileError(
            "scenario file", str(path), "valid TOML", str(exc)
        ) from None
    except RecursionError:  # arrays or inline tables nested thousands deep
        raise ScenarioFileError(
            "scenario file",
            str(path),
            "valid TOML of reasonable depth",
            "arrays or tables nested too deeply to parse",
        ) from None
    return resolve_scenario(data, str(path))
