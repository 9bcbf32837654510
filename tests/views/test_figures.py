"""The figures, checked by what they plot: the CSV's columns, the URDF's
effort limits, the scenario's admissible errors, units on every axis."""

from __future__ import annotations

import io
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from mobile_pointer.results import write_csv
from mobile_pointer.robot import default_urdf_path
from mobile_pointer.scenario import resolve_scenario
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.views import FIGURES, draw_figures
from mobile_pointer.views.plots import EARLY

E_MAX = {"pan": 0.005, "tilt": 0.008}  # tilt off its default: bands per joint
UNIT = r"\[(m|s|rad|rad/s|N m)\]"
LABELS = {"optimal": "optimal (critically damped)", "riccati": "Riccati, infinite t_f"}


@pytest.fixture(scope="module")
def results(robot, tmp_path_factory):
    """Both gain sets on the paper's path, and their CSV files read back."""
    scenario = resolve_scenario(
        {"gains": {joint: {"e_max": e} for joint, e in E_MAX.items()}}
    )
    simulation = PointingSimulation(robot, scenario)
    runs = {name: simulation.run(name) for name in ("optimal", "riccati")}
    folder = tmp_path_factory.mktemp("csv")
    csv = {}
    for name, run in runs.items():
        write_csv(run, folder / f"{name}.csv")
        csv[name] = np.genfromtxt(folder / f"{name}.csv", delimiter=",", names=True)
    return runs, csv, scenario.target.position


@pytest.fixture(scope="module")
def figures(results):
    runs, _, target = results
    drawn = draw_figures(runs, target)
    for figure in drawn.values():  # lay out (aspect, tight_layout) as saved
        figure.savefig(io.BytesIO(), format="png", dpi=40)
    return drawn


def _axes(figure):
    return {ax.get_label(): ax for ax in figure.axes}


def _line(ax, label):
    (line,) = [line for line in ax.get_lines() if line.get_label() == label]
    return np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)


def _levels(ax):
    """y of the horizontal lines spanning the axes (axhline)."""
    out = []
    for line in ax.get_lines():
        x, y = (np.asarray(d, float) for d in line.get_data())
        if len(x) == 2 and tuple(x) == (0.0, 1.0) and y[0] == y[1]:
            out.append(float(y[0]))
    return out


def _urdf_effort(joint):
    root = ET.parse(default_urdf_path()).getroot()
    (element,) = [j for j in root.iter("joint") if j.get("name") == joint]
    return float(element.find("limit").get("effort"))


def test_every_axis_is_labelled_with_its_unit(figures):
    assert set(figures) == set(FIGURES)
    for name, figure in figures.items():
        for ax in figure.axes:
            assert re.search(UNIT, ax.get_ylabel()), (name, ax.get_ylabel())
            # An unlabelled x axis is shared with a labelled one below it.
            below = [
                other
                for other in figure.axes
                if other.get_shared_x_axes().joined(ax, other) and other.get_xlabel()
            ]
            xlabel = ax.get_xlabel() or below[0].get_xlabel()
            assert re.search(UNIT, xlabel), (name, xlabel)


def test_path_plots_the_csv_path(figures, results):
    _, csv, _ = results
    (ax,) = figures["path.png"].axes
    x, y = _line(ax, "platform reference point")
    np.testing.assert_array_equal(x, csv["optimal"]["x"])
    np.testing.assert_array_equal(y, csv["optimal"]["y"])


@pytest.mark.parametrize(
    "target", [None, (-100.0, -60.0, 10.0), (3.0, -400.0, 0.0), (2.6, 1.8, 5.0)]
)
def test_path_always_shows_the_direction_to_the_target(results, target):
    """The orange arrow starts at the path's start, points at the target and
    lies inside the axes, wherever the target is."""
    runs, csv, default = results
    target = default if target is None else target
    figure = draw_figures(runs, target)["path.png"]
    figure.savefig(io.BytesIO(), format="png", dpi=40)
    (ax,) = figure.axes
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    (label,) = [text for text in texts if "target" in text]
    x, y = _line(ax, label)
    start = np.array([csv["optimal"]["x"][0], csv["optimal"]["y"][0]])
    np.testing.assert_array_equal([x[0], y[0]], start)
    shaft = np.array([x[1], y[1]]) - start
    towards = np.array(target[:2]) - start
    assert np.linalg.norm(shaft) > 0.2  # [m] visible on a ~5 m path
    cosine = shaft @ towards / np.linalg.norm(shaft) / np.linalg.norm(towards)
    assert cosine == pytest.approx(1.0, abs=1e-12)
    (x_low, x_high), (y_low, y_high) = ax.get_xlim(), ax.get_ylim()
    assert np.all((x_low <= x) & (x <= x_high)), (x, ax.get_xlim())
    assert np.all((y_low <= y) & (y <= y_high)), (y, ax.get_ylim())


def test_states_plot_the_csv_angles_and_the_desired_ones(figures, results):
    _, csv, _ = results
    axes = _axes(figures["states.png"])
    for joint in ("pan", "tilt"):
        for name, label in LABELS.items():
            t, angle = _line(axes[joint], label)
            np.testing.assert_array_equal(t, csv[name]["t"])
            np.testing.assert_array_equal(angle, csv[name][joint])
        _, desired = _line(axes[joint], "desired")
        np.testing.assert_array_equal(desired, csv["optimal"][f"{joint}_des"])


def test_torques_plot_the_csv_with_the_urdf_limits_and_the_first_0_3_s(
    figures, results
):
    _, csv, _ = results
    axes = _axes(figures["torques.png"])
    assert EARLY == 0.3
    for joint in ("pan", "tilt"):
        whole, early = axes[joint], axes[f"{joint}, first 0.3 s"]
        effort = _urdf_effort(joint)
        for ax in (whole, early):
            assert {effort, -effort} <= set(_levels(ax)), (joint, _levels(ax))
        assert early.get_xlim() == (0.0, 0.3)
        shown = []
        for name, label in LABELS.items():
            t, tau = _line(whole, label)
            np.testing.assert_array_equal(t, csv[name]["t"])
            np.testing.assert_array_equal(tau, csv[name][f"tau_{joint}"])
            t, tau = _line(early, label)
            first = csv[name]["t"] <= 0.3
            np.testing.assert_array_equal(t, csv[name]["t"][first])
            np.testing.assert_array_equal(tau, csv[name][f"tau_{joint}"][first])
            shown.append(tau)
        tau = np.concatenate(shown)
        low, high = early.get_ylim()  # the start-up peaks in view, magnified
        assert low <= tau.min() and tau.max() <= high
        assert high - low < 1.3 * (tau.max() - tau.min())
    # The Riccati pan peak (t = 0) exceeds the URDF limit: the line shows it.
    assert np.abs(csv["riccati"]["tau_pan"]).max() > _urdf_effort("pan")


def test_errors_plot_the_csv_errors_and_the_admissible_band(figures, results):
    _, csv, _ = results
    axes = _axes(figures["errors.png"])
    for joint in ("pan", "tilt"):
        assert axes[joint].get_yscale() == "log"
        assert E_MAX[joint] in _levels(axes[joint])
        for name, label in LABELS.items():
            t, error = _line(axes[joint], label)
            np.testing.assert_array_equal(t, csv[name]["t"])
            expected = np.maximum(np.abs(csv[name][f"{joint}_error"]), 1e-16)
            np.testing.assert_array_equal(error, expected)
        # The integrator's floor: atol + rtol max|angle| (defaults 1e-9, 1e-7).
        floor = max(1e-9 + 1e-7 * np.max(np.abs(csv[n][joint])) for n in LABELS)
        assert floor == pytest.approx(
            max(v for v in _levels(axes[joint]) if v != E_MAX[joint]), rel=1e-12
        )
