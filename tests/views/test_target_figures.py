"""path.png and states.png with a moving target: its path and its position,
checked against the CSV read back and against the target's own formula."""

from __future__ import annotations

import io

import numpy as np
import pytest

from mobile_pointer.results import write_csv
from mobile_pointer.scenario import resolve_scenario
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.views import draw_figures

START, VELOCITY = (40.0, 30.0, 10.0), (-3.0, 2.0, 0.5)  # [m], [m/s]


@pytest.fixture(scope="module")
def moving(robot, tmp_path_factory):
    """The paper's robot and path; the target flies at constant velocity."""
    scenario = resolve_scenario(
        {"target": {"kind": "velocity", "position": START, "velocity": VELOCITY}}
    )
    run = PointingSimulation(robot, scenario).run("optimal")
    path = tmp_path_factory.mktemp("csv") / "optimal.csv"
    write_csv(run, path)
    csv = np.genfromtxt(path, delimiter=",", names=True)
    figures = draw_figures({"optimal": run}, scenario.target.position)
    for figure in figures.values():
        figure.savefig(io.BytesIO(), format="png", dpi=40)
    return figures, csv


def _line(ax, label):
    (line,) = [line for line in ax.get_lines() if line.get_label() == label]
    return np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)


def test_path_draws_the_targets_path_with_its_start_and_end(moving):
    figures, csv = moving
    (ax,) = figures["path.png"].axes
    x, y = _line(ax, "target path")
    np.testing.assert_array_equal(x, csv["target_x"])
    np.testing.assert_array_equal(y, csv["target_y"])
    flown = np.array(START[:2]) + np.outer(csv["t"], VELOCITY[:2])
    np.testing.assert_allclose(np.column_stack([x, y]), flown, atol=1e-9)
    for label, row in (("target start", 0), ("target end", -1)):
        mx, my = _line(ax, label)
        np.testing.assert_array_equal([mx[0], my[0]], flown[row])
    (x_low, x_high), (y_low, y_high) = ax.get_xlim(), ax.get_ylim()
    assert x_low <= x.min() and x.max() <= x_high
    assert y_low <= y.min() and y.max() <= y_high


def test_states_carry_the_targets_position(moving):
    figures, csv = moving
    axes = {ax.get_label(): ax for ax in figures["states.png"].axes}
    assert set(axes) == {"pan", "tilt", "pan rate", "tilt rate", "target"}
    assert axes["target"].get_ylabel() == "target position [m]"
    assert axes["target"].get_xlabel() == "t [s]"
    for k, axis in enumerate("xyz"):
        t, value = _line(axes["target"], axis)
        np.testing.assert_array_equal(t, csv["t"])
        np.testing.assert_array_equal(value, csv[f"target_{axis}"])
        np.testing.assert_allclose(value, START[k] + VELOCITY[k] * t, atol=1e-9)


def test_a_fixed_target_has_no_target_panel_and_no_target_path(robot):
    run = PointingSimulation(robot, resolve_scenario({})).run("optimal")
    figures = draw_figures({"optimal": run}, (100.0, 100.0, 10.0))
    labels = {ax.get_label() for ax in figures["states.png"].axes}
    assert labels == {"pan", "tilt", "pan rate", "tilt rate"}
    (ax,) = figures["path.png"].axes
    assert not [line for line in ax.get_lines() if "target path" in line.get_label()]
