"""torques.png and errors.png under real-world conditions (issue 11)."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

import mobile_pointer as mp
from mobile_pointer.views.plots import _applied_torque, _noise_floor


@pytest.fixture(scope="module")
def noisy_limited(robot):
    scenario = mp.load_scenario(
        {
            "simulation": {"duration": 1.0, "output_rate": 200.0},
            "actuators": {"limits": "urdf"},
            "controller": {"rate": 200.0},
            "sensors": {"angle_noise": 1e-3, "seed": 5},
        }
    )
    return mp.simulate(robot, scenario, "riccati")


def test_torques_figure_draws_applied_torque_and_the_limits(noisy_limited, robot):
    ax = Figure().subplots()
    _applied_torque(ax, noisy_limited, "pan", "tab:red")
    applied, *limits = ax.lines[:3]
    np.testing.assert_array_equal(
        applied.get_ydata(), noisy_limited.columns["tau_pan_applied"]
    )
    effort = robot.arm_limits.pan.effort
    assert sorted(line.get_ydata()[0] for line in limits) == [-effort, effort]


def test_errors_figure_draws_the_noise_floor_at_the_sensor_std(noisy_limited):
    """The line sits at the measured noise std, which is near the 1e-3 set."""
    ax = Figure().subplots()
    _noise_floor(ax, noisy_limited, "tilt", "tab:red")
    (line,) = ax.lines
    assert line.get_ydata()[0] == pytest.approx(1e-3, rel=0.2)


def test_ideal_run_adds_nothing(robot):
    run = mp.simulate(robot, mp.load_scenario({"simulation": {"duration": 1.0}}))
    ax = Figure().subplots()
    _applied_torque(ax, run, "pan", "k")
    _noise_floor(ax, run, "pan", "k")
    assert len(ax.lines) == 0
