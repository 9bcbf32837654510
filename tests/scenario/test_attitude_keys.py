"""``[platform.attitude]`` and ``controller.base_rotation_feedforward``: the keys.

Each bad value is refused naming the key, the value and the valid range
(written once, in the key); keys of another kind are refused as
``[platform]``'s are; what the loop does not take on a rolling base yet is
refused naming both keys. ``kind = "none"`` resolves to today's scenario.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import mobile_pointer as mp
from mobile_pointer.motion import MAX_TILT, RecordedAttitude, WaveAttitude
from mobile_pointer.scenario import Scenario, load_scenario

LOG = Path(__file__).resolve().parents[1] / "support" / "attitude.csv"


def _attitude(**keys: object) -> dict[str, object]:
    return {"platform": {"attitude": keys}}


def _refusal(data: dict[str, object]) -> mp.ScenarioError:
    with pytest.raises(mp.ScenarioError) as info:
        load_scenario(data)
    return info.value


def test_none_is_the_default_and_changes_nothing():
    explicit = load_scenario(_attitude(kind="none"))
    assert explicit == Scenario() == load_scenario({})
    assert explicit.platform_attitude() is None
    assert explicit.controller.base_rotation_feedforward == "full"


def test_waves_build_the_motion_layers_attitude():
    scenario = load_scenario(
        _attitude(
            kind="waves",
            roll_amplitude=0.2,
            roll_period=8.0,
            roll_phase=0.1,
            pitch_amplitude=0.05,
            pitch_period=6.0,
            heave_amplitude=0.5,
            heave_period=7.0,
            centre_height=-1.0,
        )
    )
    attitude = scenario.platform_attitude()
    assert isinstance(attitude, WaveAttitude)
    assert attitude.roll == (0.2, 8.0, 0.1)
    assert attitude.centre_height == -1.0
    state = attitude.at(2.0)
    assert state.roll == pytest.approx(0.2 * math.sin(2 * math.pi * 2 / 8 + 0.1))
    assert state.heave == pytest.approx(0.5 * math.sin(2 * math.pi * 2 / 7))


def test_a_log_is_read_relative_to_the_scenario_file(tmp_path):
    (tmp_path / "imu.csv").write_text(LOG.read_text())
    path = tmp_path / "s.toml"
    path.write_text('[platform.attitude]\nkind = "csv"\ncsv = "imu.csv"\n')
    attitude = load_scenario(path).platform_attitude()
    assert isinstance(attitude, RecordedAttitude)
    assert attitude.records == 41


@pytest.mark.parametrize(
    ("keys", "name", "value", "words"),
    [
        ({"kind": "boat"}, "kind", "boat", "one of 'none', 'waves', 'csv'"),
        (
            {"kind": "waves", "roll_amplitude": 2.0},
            "roll_amplitude",
            2.0,
            f"in [0, {MAX_TILT:.6g}] rad",
        ),
        (
            {"kind": "waves", "pitch_amplitude": -0.1},
            "pitch_amplitude",
            -0.1,
            "in [0, 1.5708] rad",
        ),
        (
            {"kind": "waves", "roll_period": -8.0},
            "roll_period",
            -8.0,
            "in [0.001, 3600] s",
        ),
        (
            {"kind": "waves", "heave_amplitude": 500.0},
            "heave_amplitude",
            500.0,
            "in [0, 100] m",
        ),
    ],
)
def test_a_bad_value_names_key_value_and_range(keys, name, value, words):
    error = _refusal(_attitude(**keys))
    assert error.name == f"platform.attitude.{name}"
    assert error.value == value
    assert words in str(error)


def test_a_csv_kind_needs_its_file():
    error = _refusal(_attitude(kind="csv"))
    assert error.name == "platform.attitude.csv"
    assert "a CSV file when platform.attitude.kind = 'csv'" in str(error)
    error = _refusal(_attitude(kind="csv", csv="no/such/imu.csv"))
    assert error.name == "platform.attitude.csv"
    assert "imu.csv" in str(error)


def test_a_bad_log_row_names_the_key_the_file_and_the_row(tmp_path):
    rows = LOG.read_text().splitlines()
    rows[3] = "0.2,0.01,oops,0.0"
    (tmp_path / "imu.csv").write_text("\n".join(rows) + "\n")
    path = tmp_path / "s.toml"
    path.write_text('[platform.attitude]\nkind = "csv"\ncsv = "imu.csv"\n')
    with pytest.raises(mp.ScenarioError) as info:
        load_scenario(path)
    assert info.value.name == "platform.attitude.csv"
    assert "imu.csv" in str(info.value)
    assert "pitch" in str(info.value)


@pytest.mark.parametrize(
    ("keys", "name", "readers"),
    [
        ({"roll_amplitude": 0.1}, "roll_amplitude", "'waves'"),
        ({"centre_height": 2.0}, "centre_height", "'waves' or 'csv'"),
        ({"kind": "csv", "csv": str(LOG), "pitch_period": 3.0}, "pitch_period", None),
        ({"kind": "waves", "csv": str(LOG)}, "csv", "'csv'"),
    ],
)
def test_a_key_of_another_kind_is_refused(keys, name, readers):
    error = _refusal(_attitude(**keys))
    assert error.name == f"platform.attitude.{name}"
    assert "which does not read it" in str(error)
    if readers:
        assert f"only platform.attitude.kind = {readers} does" in str(error)


def test_the_feedforward_key_needs_an_attitude():
    error = _refusal({"controller": {"base_rotation_feedforward": "none"}})
    assert error.name == "controller.base_rotation_feedforward"
    assert "platform.attitude.kind" in str(error)
    error = _refusal({"controller": {"base_rotation_feedforward": "some"}})
    assert "one of 'full', 'none'" in str(error)


@pytest.mark.parametrize(
    ("other", "name"),
    [
        (
            {"disturbance": {"yaw_acceleration": 1.0, "yaw_frequency": 0.5}},
            "disturbance.yaw_acceleration",
        ),
        ({"arm": {"controller_model": "analytic"}}, "arm.controller_model"),
        (
            {"controller": {"rate": 100.0}, "camera": {"rate": 50.0}},
            "camera.rate",
        ),
    ],
)
def test_what_a_rolling_base_does_not_take_yet_names_both_keys(other, name):
    error = _refusal({**_attitude(kind="waves", roll_amplitude=0.1), **other})
    assert error.name == name
    assert "platform.attitude.kind = 'waves'" in str(error)
