"""Sensors (issue 11): noise and quantisation on what the controller sees."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mobile_pointer as mp

# Ticks and output samples on the same grid: the logged measurement is the
# one taken at that sample's instant, so measured - true is the sensor error.
GRID = {"duration": 2.0, "output_rate": 200.0}
H = {"horizon": 1.0}


def _run(robot, sensors, rate=200.0, gains="optimal"):
    scenario = mp.load_scenario(
        {
            "simulation": GRID,
            "gains": H,
            "controller": {"rate": rate},
            "sensors": sensors,
        }
    )
    return mp.simulate(robot, scenario, gains)


def test_same_seed_same_run_other_seed_other_run(robot):
    noisy = {"seed": 7, "angle_noise": 1e-3, "rate_noise": 1e-2, "platform_noise": 0.05}
    first, again = _run(robot, noisy), _run(robot, noisy)
    for name, values in first.columns.items():
        np.testing.assert_array_equal(again.columns[name], values, err_msg=name)
    other = _run(robot, {**noisy, "seed": 8})
    assert np.max(np.abs(other.columns["pan"] - first.columns["pan"])) > 1e-6


def test_angle_noise_std_is_recovered_from_the_logged_errors(robot):
    """std(measured - true) over 2 x 401 ticks is sigma within 10 % (the
    sampling spread of a std from n = 802 normals is 1 / sqrt(2 n) = 2.5 %)."""
    sigma = 2e-3
    run = _run(robot, {"seed": 3, "angle_noise": sigma})
    c = run.columns
    errors = np.concatenate(
        [c["pan_measured"] - c["pan"], c["tilt_measured"] - c["tilt"]]
    )
    assert np.std(errors) == pytest.approx(sigma, rel=0.10)
    assert abs(np.mean(errors)) < 4 * sigma / math.sqrt(errors.size)
    # The plant's state is the truth, not the measurement: true angles are
    # smooth (no tick-to-tick jumps of the noise's size).
    assert np.max(np.abs(np.diff(c["tilt"], 2))) < sigma / 10


def test_encoder_rounds_to_the_nearest_count(robot):
    """|measured - true| <= half a count, and the measurements are counts."""
    counts = 1024
    step = 2 * math.pi / counts
    run = _run(robot, {"encoder_counts": counts})
    c = run.columns
    for joint in ("pan", "tilt"):
        error = c[f"{joint}_measured"] - c[joint]
        assert np.max(np.abs(error)) <= step / 2 * (1 + 1e-12)
        # Measured angles are whole counts.
        counts_seen = c[f"{joint}_measured"] / step
        np.testing.assert_allclose(counts_seen, np.round(counts_seen), atol=1e-9)
    pan_error = c["pan_measured"] - c["pan"]
    assert np.max(np.abs(pan_error)) > 0.4 * step  # the rounding is seen


def test_finer_encoders_approach_the_exact_discrete_run(robot):
    exact = _run(robot, {})
    gaps = []
    for counts in (1024, 2**14, 2**20):
        run = _run(robot, {"encoder_counts": counts})
        gaps.append(
            np.max(np.abs(run.columns["pan_error"] - exact.columns["pan_error"]))
        )
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[2] < 1e-4
