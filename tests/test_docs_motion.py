"""docs/motion.md quotes what the routes do, recomputed from their samples."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.errors import InvalidInputError
from mobile_pointer.motion import RecordedDrive
from mobile_pointer.scenario.motion import PLATFORM_KINDS, TARGET_KINDS

ROOT = Path(__file__).resolve().parents[1]
RAW = (ROOT / "docs" / "motion.md").read_text()
MOTION = " ".join(RAW.split())
NUMBER = r"[\u2212-]?\d+(?:\.\d+)?"


def _quoted(phrase: str) -> tuple[float, float]:
    """The number after ``phrase`` and half a unit of its last digit."""
    match = re.search(re.escape(phrase) + f" ({NUMBER})", MOTION)
    assert match, phrase
    text = match.group(1).replace("\u2212", "-")
    decimals = len(text.split(".")[1]) if "." in text else 0
    return float(text), 0.5 * 10.0**-decimals * (1 + 1e-9)


def _samples(scenario: mp.Scenario, duration: float, step: float = 1e-3):
    route = scenario.platform_trajectory(mp.load_robot())
    times = np.arange(0.0, duration + step / 2, step)
    return times, [route.state(float(t)) for t in times]


def test_every_kind_and_key_is_documented():
    defaults = tomllib.loads((ROOT / "examples" / "paper.toml").read_text())
    for kind in TARGET_KINDS + PLATFORM_KINDS:
        assert f"| `{kind}`" in MOTION, kind
    for section in ("target", "platform"):
        for key in defaults[section]:
            assert re.search(rf"`[^`]*\b{key}\b[^`]*`", MOTION), (section, key)


def test_waypoint_example_as_quoted():
    block = re.search(r"```toml\n(.*?)```", RAW, re.S).group(1)
    scenario = mp.load_scenario(tomllib.loads(block))
    limits = scenario.platform
    times, states = _samples(scenario, 15.0)
    speed = np.array([s.speed for s in states])
    lateral = np.abs(speed * np.array([s.yaw_rate for s in states]))
    moving = times[speed > 1e-12]
    checks = {
        "The path is": states[-1].distance,
        "at a heading of": states[0].heading,
        "cruise speed to": speed.max(),
        "the ramps take": times[np.argmax(speed >= speed.max() * (1 - 1e-9))],
        "stops at the last point at t =": moving.max(),
    }
    for phrase, value in checks.items():
        quoted, half = _quoted(phrase)
        assert abs(quoted - value) <= half + 1e-3, (phrase, value)  # 1 ms samples
    # The lateral limit binds: the bends, not the top speed, set the cruise.
    assert lateral.max() == pytest.approx(limits.lateral_acceleration_limit, rel=1e-6)
    assert speed.max() < limits.top_speed
    last = np.array(scenario.platform.waypoints[-1])
    np.testing.assert_allclose([states[-1].x, states[-1].y], last, atol=1e-9)


def test_recorded_route_side_slip_as_quoted():
    """Refused just under the quoted slip, accepted just over it."""
    quoted, half = _quoted("Its largest side slip after smoothing is")
    path = ROOT / "examples" / "recorded_route.csv"
    RecordedDrive(path, max_side_slip=quoted + half)
    with pytest.raises(InvalidInputError) as refused:
        RecordedDrive(path, max_side_slip=quoted - half)
    when, when_half = _quoted("near the end of the record (t =")
    stated = float(re.search(r"t = ([\d.]+) s\)", str(refused.value)).group(1))
    assert abs(stated - when) <= when_half


def test_wheel_peaks_on_the_default_and_recorded_paths(robot):
    radius, track = robot.parameters.wheel_radius, robot.parameters.track
    for scenario, phrase, yaw in (
        (mp.load_scenario(), "the wheels peak at", "instead of"),
        (
            mp.load_scenario(ROOT / "examples" / "recorded_route.toml"),
            "on the recorded copy of it at",
            "peaks a little higher, at",
        ),
    ):
        _, states = _samples(scenario, scenario.simulation.duration, 0.01)
        v = np.array([s.speed for s in states])
        w = np.array([s.yaw_rate for s in states])
        wheel = np.maximum(np.abs(v + w * track / 2), np.abs(v - w * track / 2))
        for quoted_phrase, value in ((phrase, wheel.max() / radius), (yaw, w.max())):
            quoted, half = _quoted(quoted_phrase)
            assert abs(quoted - value) <= half, (quoted_phrase, value)
