"""Scenario files: the paper's defaults, every key documented, bad input named."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import pytest

import mobile_pointer as mp
from mobile_pointer.keys import Real, Reals
from mobile_pointer.scenario import Scenario, load_scenario, resolve_scenario

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"


def _keys(section, prefix=""):
    """(dotted name, field, section instance) of every scenario key."""
    for f in dataclasses.fields(section):
        if f.name == "source":
            continue
        if "spec" in f.metadata:
            yield f"{prefix}{f.name}", f, section
        else:
            yield from _keys(getattr(section, f.name), f"{prefix}{f.name}.")


def test_defaults_are_the_papers_scenario():
    s = resolve_scenario({})
    assert s == Scenario()
    assert s.target.position == (100.0, 100.0, 10.0)  # Table 2
    assert s.gains.horizon == 1.0  # t_f
    assert s.gains.pan.e_max == s.gains.tilt.e_max == 0.005  # E_max
    assert (s.gains.pan.position_weight, s.gains.tilt.position_weight) == (3, 2)
    assert s.arm.initial_position == (0.0, 0.0)
    assert s.gain_sets() == ("optimal", "riccati")
    profile = mp.default_wheel_speed_profile()
    assert s.platform.knot_times == tuple(profile.times)


def test_example_file_shows_every_key_and_equals_the_defaults():
    text = EXAMPLE.read_text()
    for dotted, _, _ in _keys(Scenario()):
        section, key = dotted.rsplit(".", 1)
        assert f"[{section}]" in text, section
        assert re.search(rf"^{key}\s*=", text, re.MULTILINE), dotted
    assert load_scenario(EXAMPLE) == Scenario()


def test_partial_file_keeps_other_defaults(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text("[target]\nposition = [10, -5, 2.5]\n[simulation]\nduration = 3\n")
    s = load_scenario(path)
    assert s.target.position == (10.0, -5.0, 2.5)
    assert s.simulation.duration == 3.0
    assert s.gains.tilt.e_max == 0.005
    assert s.source == str(path)


def test_a_mapping_is_a_scenario_too():
    s = load_scenario({"target": {"position": [1, 2, 3]}})
    assert s.target.position == (1.0, 2.0, 3.0)
    assert load_scenario(None) == Scenario()


def _beyond(bound):
    """A number just past the bound's upper end, and one below its lower end."""
    high = bound.high * 1.5 + 1.0
    low = -high if bound.magnitude else bound.low - (abs(bound.low) * 0.5 + 1e-3)
    return [high] + ([low] if not bound.zero or bound.low > 0 else [])


def test_every_bound_is_enforced_and_its_message_is_made_from_it():
    """Each key refuses values just past its bound, and the message prints
    the bound's own numbers (one source for the check and the text)."""
    checked = 0
    for dotted, f, section in _keys(Scenario()):
        spec = f.metadata["spec"]
        if isinstance(spec, Real):
            bad = [[v] for v in _beyond(spec.bound)]
            bounds = [spec.bound]
        elif isinstance(spec, Reals):
            default = list(getattr(section, f.name))
            bounds = (
                list(spec.bounds) if isinstance(spec.bounds, tuple) else [spec.bounds]
            )
            bad = []
            for v in _beyond(bounds[0]):
                changed = list(default)
                changed[0] = v
                bad.append(changed)
        else:
            continue
        for value in bad:
            data: dict = {}
            node = data
            *parents, leaf = dotted.split(".")
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = value[0] if isinstance(spec, Real) else value
            with pytest.raises(mp.ScenarioError) as info:
                resolve_scenario(data)
            assert info.value.name == dotted
            message = str(info.value)
            assert f"{bounds[0].high:g}" in message, message
            checked += 1
    assert checked >= 20


@pytest.mark.parametrize(
    ("toml", "key", "valid"),
    [
        ("[target]\npositon = [1, 2, 3]", "target.positon", "unknown key"),
        ("[targets]\nposition = [1, 2, 3]", "targets", "unknown key"),
        ("[gains.pan]\nemax = 1", "gains.pan.emax", "e_rate_max"),
        ("[target]\nposition = [1, 2]", "target.position", "3 numbers (x, y, z)"),
        ("[target]\nposition = 'far'", "target.position", "3 numbers (x, y, z)"),
        ("[target]\nposition = [1, nan, 3]", "target.position", "3 numbers (x, y, z)"),
        ("[simulation]\nduration = inf", "simulation.duration", "in [0.01, 3600] s"),
        ("[simulation]\nduration = -1", "simulation.duration", "in [0.01, 3600] s"),
        ("[simulation]\nrtol = 0.5", "simulation.rtol", "in [1e-13, 0.001]"),
        ("[simulation]\ngains = 'lqr'", "simulation.gains", "'riccati_finite'"),
        ("[simulation]\noutput_rate = true", "simulation.output_rate", "not a number"),
        ("[gains.tilt]\ne_max = 0", "gains.tilt.e_max", "in [1e-06, 10] rad"),
        ("[gains]\nhorizon = 0", "gains.horizon", "in [0.01, 3600] s"),
        ("[arm]\ncontroller_model = 'sympy'", "arm.controller_model", "analytic"),
        (
            "[gains]\ndesign_initial_error = [0, 1]",
            "gains.design_initial_error[0]",
            "non-zero pan error",
        ),
        (
            "[platform]\nknot_times = [0, 1, 1]\nright_wheel_speeds = [0, 1, 2]\n"
            "left_wheel_speeds = [0, 1, 2]",
            "platform.knot_times[2]",
            "knot_times[1] = 1",
        ),
        ("[platform]\nknot_times = [0, 1]", "platform.right_wheel_speeds", "2 speeds"),
        ("[platform]\nknot_times = []", "platform.knot_times", "at least 1"),
        (
            "[platform]\nknot_times = [1, 2]\nright_wheel_speeds = [0, 1]\n"
            "left_wheel_speeds = [0, 1]",
            "platform.knot_times[0]",
            "0",
        ),
        ("target = 3", "target", "a table"),
        ("[gains]\nhorizon = 20", "gains.horizon", "simulation.duration = 10"),
        (
            "[platform]\nknot_times = [0, 1e7]\nright_wheel_speeds = [0, 1]\n"
            "left_wheel_speeds = [0, 1]",
            "platform.knot_times",
            "in [0, 3600] s",
        ),
        (
            "[platform]\nknot_times = [0, 1]\nright_wheel_speeds = [0, 1e5]\n"
            "left_wheel_speeds = [0, 1]",
            "platform.right_wheel_speeds",
            "1000 rad/s",
        ),
    ],
)
def test_bad_values_name_the_key_and_the_valid_range(tmp_path, toml, key, valid):
    path = tmp_path / "bad.toml"
    path.write_text(toml)
    with pytest.raises(mp.ScenarioError) as info:
        load_scenario(path)
    assert info.value.name == key
    assert valid in str(info.value)


def test_unreadable_files_are_named(tmp_path):
    with pytest.raises(mp.ScenarioFileError, match="missing.toml"):
        load_scenario(tmp_path / "missing.toml")
    path = tmp_path / "broken.toml"
    path.write_text("[target\nposition = 1")
    with pytest.raises(mp.ScenarioFileError, match="valid TOML"):
        load_scenario(path)


def test_library_messages_name_no_command_line_option(tmp_path):
    with pytest.raises(mp.ScenarioFileError) as info:
        load_scenario(tmp_path / "missing.toml")
    assert "--" not in str(info.value)


def test_resolved_scenario_round_trips_through_its_dictionary():
    s = resolve_scenario({"gains": {"pan": {"e_max": 0.01}}})
    again = resolve_scenario(s.as_dict())
    assert again == s
    assert math.isclose(again.gains.pan.e_max, 0.01)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.gains.pan.e_max = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("data", "key", "valid"),
    [
        (
            {
                "simulation": {"duration": 3600, "output_rate": 10000},
                "animation": {"frame_rate": 1},
            },
            "simulation.output_rate",
            "1000000 samples",
        ),
        ({"simulation": {"duration": 3600}}, "animation.frame_rate", "15000 frames"),
    ],
)
def test_output_limits_name_the_key(data, key, valid):
    from mobile_pointer.scenario import require_output_limits

    scenario = resolve_scenario(data)  # a valid scenario: `gains` may use it
    with pytest.raises(mp.ScenarioError) as info:
        require_output_limits(scenario)
    assert info.value.name == key
    assert valid in str(info.value)
