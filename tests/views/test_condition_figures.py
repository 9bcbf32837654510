"""torques.png and errors.png under real-world conditions (docs/robustness.md)."""

from __future__ import annotations

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.views import draw_figures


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


def _axes(figure, label):
    (ax,) = [ax for ax in figure.axes if ax.get_label() == label]
    return ax


def _lines(ax, start):
    return [line for line in ax.lines if line.get_label().startswith(start)]


def test_torques_figure_draws_applied_torque_and_the_limits(noisy_limited, robot):
    figure = draw_figures({"riccati": noisy_limited}, (100.0, 100.0, 10.0))
    ax = _axes(figure["torques.png"], "pan")
    (applied,) = _lines(ax, "Riccati, infinite t_f: applied")
    np.testing.assert_array_equal(
        applied.get_ydata(), noisy_limited.columns["tau_pan_applied"]
    )
    effort = robot.arm_limits.pan.effort
    levels = [
        line.get_ydata()[0]
        for line in ax.lines
        if len(line.get_ydata()) == 2 and line.get_ydata()[0] == line.get_ydata()[1]
    ]
    assert sorted(y for y in levels if abs(y) == effort) == [-effort, effort]


def test_errors_figure_draws_the_noise_floor_at_the_sensor_std(noisy_limited):
    """The line sits at the measured noise std, which is near the 1e-3 set."""
    figure = draw_figures({"riccati": noisy_limited}, (100.0, 100.0, 10.0))
    (line,) = _lines(
        _axes(figure["errors.png"], "tilt"), "Riccati, infinite t_f: sensor"
    )
    assert line.get_ydata()[0] == pytest.approx(1e-3, rel=0.2)


def test_ideal_run_adds_nothing(robot):
    run = mp.simulate(robot, mp.load_scenario({"simulation": {"duration": 1.0}}))
    figure = draw_figures({"optimal": run}, (100.0, 100.0, 10.0))
    for name, label in (("torques.png", ": applied"), ("errors.png", "noise floor")):
        for ax in figure[name].axes:
            assert not [x for x in ax.lines if label in str(x.get_label())]
