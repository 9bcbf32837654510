"""``[camera]``, ``[estimator]``, ``sensors.rates``: bad values exit 2 naming the key.

Each refusal comes before any run (``no_run``), names the dotted key and
the valid range, as every other key's does.
"""

from __future__ import annotations

import pytest
from support.cli import refusal

import mobile_pointer as mp

RATE = "[controller]\nrate = 300.0\n"

#: (TOML text, the key named, a piece of the valid range in the message).
BAD = [
    ("[camera]\nrate = -30.0\n" + RATE, "camera.rate", "0 or in [1, 1000] Hz"),
    (
        "[camera]\nrate = 30.0\nimage_size = [0, 480]\n" + RATE,
        "camera.image_size",
        "each in [1, 100000] px",
    ),
    (
        "[camera]\nrate = 30.0\nimage_size = [640.5, 480]\n" + RATE,
        "camera.image_size[0]",
        "a whole number of pixels",
    ),
    (
        "[camera]\nrate = 30.0\nfocal_length = nan\n" + RATE,
        "camera.focal_length",
        "in [1, 1e+06] px",
    ),
    (
        "[camera]\nrate = 30.0\ndepth_noise = inf\n" + RATE,
        "camera.depth_noise",
        "in [0, 10] 1/m",
    ),
    ("[camera]\nrate = 30.0\ndropout = 1.5\n" + RATE, "camera.dropout", "in [0, 1]"),
    ("[camera]\nrate = 30.0\n", "camera.rate", "set controller.rate > 0"),
    ("[camera]\nrate = 70.0\n" + RATE, "camera.rate", "divided by a whole number"),
    (
        "[estimator]\nkind = 'constant_velocity'\n" + RATE,
        "estimator.kind",
        "'oracle' while camera.rate = 0",
    ),
    (
        "[estimator]\nkind = 'constant_velocity'\n[camera]\nrate = 30.0\n",
        "estimator.kind",
        "'oracle' while controller.rate = 0",
    ),
    ("[estimator]\nkind = 'kalman'\n", "estimator.kind", "'constant_acceleration'"),
    ("[estimator]\nmax_coast = 0.0\n", "estimator.max_coast", "in [0.001, 3600] s"),
    (
        "[estimator]\nacceleration_noise = -1.0\n",
        "estimator.acceleration_noise",
        "in [0, 1e+06]",
    ),
    (
        "[sensors]\nrates = 'differentiated'\n",
        "sensors.rates",
        "set controller.rate > 0",
    ),
    (
        "[sensors]\nrates = 'differentiated'\nrate_noise = 0.01\n" + RATE,
        "sensors.rate_noise",
        "'differentiated'",
    ),
    ("[sensors]\nrate_cutoff = 0.0\n", "sensors.rate_cutoff", "in [0.01, 100000] Hz"),
]


@pytest.mark.parametrize(("text", "name", "valid"), BAD, ids=[b[1] for b in BAD])
def test_a_bad_perception_key_exits_2_naming_it(
    tmp_path, capsys, no_run, text, name, valid
):
    config = tmp_path / "s.toml"
    config.write_text(text)
    out = tmp_path / "o"
    err = refusal(capsys, "simulate", "--config", str(config), "--out", str(out))
    assert f"{name} = " in err, err
    assert valid in err, err
    assert not out.exists()


def test_the_defaults_are_no_camera_and_the_oracle():
    scenario = mp.Scenario()
    assert scenario.camera.rate == 0.0
    assert scenario.estimator.kind == "oracle"
    assert scenario.sensors.rates == "measured"


def test_a_camera_dividing_the_controller_rate_is_accepted():
    scenario = mp.load_scenario(
        {
            "controller": {"rate": 300.0},
            "camera": {"rate": 60.0},
            "estimator": {"kind": "constant_acceleration"},
        }
    )
    assert scenario.camera.rate == 60.0
