"""A key the chosen kind does not read is refused, naming the kind that does;
the initial pan is bounded so that degrees by mistake are caught."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import pytest

import mobile_pointer as mp
from mobile_pointer.scenario.motion import PlatformConfig, TargetConfig

ROOT = Path(__file__).resolve().parents[2]
# A non-default value for every kind-specific key (independent of the code).
OTHER = {
    "target": {
        "position": [1.0, 2.0, 3.0],
        "velocity": [1.0, 0.0, 0.0],
        "orbit_centre": [1.0, 1.0],
        "orbit_radius": 2.0,
        "orbit_height": 3.0,
        "orbit_angular_speed": 0.5,
        "orbit_phase": 0.5,
        "waypoints": [[0.0, 1.0, 1.0, 1.0], [1.0, 2.0, 2.0, 2.0]],
        "csv": "track.csv",
    },
    "platform": {
        "initial_pose": [1.0, 0.0, 0.0],
        "knot_times": [0.0, 1.0],
        "right_wheel_speeds": [0.0, 1.0],
        "left_wheel_speeds": [0.0, 1.0],
        "waypoints": [[0.0, 0.0], [1.0, 0.0]],
        "top_speed": 0.7,
        "acceleration_limit": 0.3,
        "lateral_acceleration_limit": 0.3,
        "csv": "route.csv",
        "max_side_slip": 0.5,
    },
}
READERS = {
    "target": {
        "position": {"fixed", "velocity"},
        "velocity": {"velocity"},
        **{k: {"orbit"} for k in OTHER["target"] if k.startswith("orbit")},
        "waypoints": {"waypoints"},
        "csv": {"csv"},
    },
    "platform": {
        **{
            k: {"wheel_speeds"}
            for k in (
                "initial_pose",
                "knot_times",
                "right_wheel_speeds",
                "left_wheel_speeds",
            )
        },
        **{
            k: {"waypoints"}
            for k in (
                "waypoints",
                "top_speed",
                "acceleration_limit",
                "lateral_acceleration_limit",
            )
        },
        "csv": {"csv"},
        "max_side_slip": {"csv"},
    },
}
KINDS = {
    "target": ("fixed", "velocity", "orbit", "waypoints", "csv"),
    "platform": ("wheel_speeds", "waypoints", "csv"),
}


def test_every_kind_key_is_listed():
    assert set(OTHER["target"]) == {
        k for keys in TargetConfig.KIND_KEYS.values() for k in keys
    }
    assert set(OTHER["platform"]) == {
        k for keys in PlatformConfig.KIND_KEYS.values() for k in keys
    }


@pytest.mark.parametrize("section", ["target", "platform"])
def test_a_key_of_another_kind_is_refused_naming_its_kind(section):
    for kind in KINDS[section]:
        for name, value in OTHER[section].items():
            if kind in READERS[section][name]:
                continue
            with pytest.raises(mp.ScenarioError) as caught:
                mp.load_scenario({section: {"kind": kind, name: value}})
            text = str(caught.value)
            assert text.startswith(f"{section}.{name} ="), text
            assert f"{section}.kind = {kind!r}" in text, text
            for reader in READERS[section][name]:
                assert repr(reader) in text, text


def test_every_example_and_the_full_default_file_stay_valid():
    paper = tomllib.loads((ROOT / "examples" / "paper.toml").read_text())
    assert "velocity" in paper["target"] and "waypoints" in paper["platform"]
    for path in sorted((ROOT / "examples").glob("*.toml")):
        if not path.name.startswith("sweep_"):
            mp.load_scenario(path)


def test_the_initial_pan_is_bounded_to_two_turns():
    ok = mp.load_scenario({"arm": {"initial_position": [4 * math.pi - 1e-9, 0.0]}})
    assert ok.arm.initial_position[0] == pytest.approx(4 * math.pi)
    with pytest.raises(mp.ScenarioError, match=r"arm\.initial_position.*12\.566"):
        mp.load_scenario({"arm": {"initial_position": [90.0, 0.5]}})
