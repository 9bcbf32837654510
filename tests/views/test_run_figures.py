"""The figures added for what a user meets: limits, rates, the line of sight,
one legend clear of the data, held torques drawn as steps, a small path
magnified. Each is checked against the CSV's columns and the URDF read
directly (not through the package's model)."""

from __future__ import annotations

import io
import math
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

import mobile_pointer as mp
from mobile_pointer.robot import default_urdf_path
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.views import draw_figures

ROOT = Path(__file__).resolve().parents[2]


def _urdf_limits(path, joint):
    root = ET.parse(path).getroot()
    (element,) = [j for j in root.findall("joint") if j.get("name") == joint]
    limit = element.find("limit")
    kind = element.get("type")
    lower = -math.inf if kind == "continuous" else float(limit.get("lower"))
    upper = math.inf if kind == "continuous" else float(limit.get("upper"))
    return lower, upper, float(limit.get("velocity"))


def _laid_out(figures):
    for figure in figures.values():
        figure.savefig(io.BytesIO(), format="png", dpi=40)
    return figures


def _axes(figure):
    return {ax.get_label(): ax for ax in figure.axes}


def _lines(ax, label):
    return [line for line in ax.get_lines() if line.get_label() == label]


def _levels(ax):
    out = []
    for line in ax.get_lines():
        x, y = (np.asarray(d, float) for d in line.get_data())
        if len(x) == 2 and tuple(x) == (0.0, 1.0) and y[0] == y[1]:
            out.append(float(y[0]))
    return out


@pytest.fixture(scope="module")
def paper(robot):
    scenario = mp.load_scenario({"simulation": {"duration": 4.0}})
    simulation = PointingSimulation(robot, scenario)
    runs = {g: simulation.run(g) for g in ("optimal", "riccati")}
    return runs, _laid_out(draw_figures(runs))


@pytest.fixture(scope="module")
def drone():
    scenario = mp.load_scenario(ROOT / "examples" / "drone_overhead.toml")
    robot = mp.load_robot(scenario.robot.config)
    runs = {"optimal": mp.simulate(robot, scenario, gains="optimal")}
    return robot, runs, _laid_out(draw_figures(runs))


def _check_limits(ax, lower, upper):
    """Every finite limit is drawn as a level or named above the axes."""
    shown = _levels(ax)
    title = ax.get_title(loc="right")
    for value in (lower, upper):
        if math.isfinite(value):
            assert value in shown or f"{value:.4g}" in title, (value, shown, title)
    if not math.isfinite(lower) and not math.isfinite(upper):
        assert not title


def test_states_draw_the_urdf_position_and_velocity_limits(paper, drone):
    figures = paper[1]
    robot, _, drone_figures = drone
    cases = [
        (figures, default_urdf_path(), {"pan": "pan", "tilt": "tilt"}),
        (
            drone_figures,
            robot.urdf_path,
            {"pan": robot.spec.pan_joint, "tilt": robot.spec.tilt_joint},
        ),
    ]
    for drawn, urdf, names in cases:
        axes = _axes(drawn["states.png"])
        for joint, urdf_joint in names.items():
            lower, upper, velocity = _urdf_limits(urdf, urdf_joint)
            _check_limits(axes[joint], lower, upper)
            _check_limits(axes[f"{joint} rate"], -velocity, velocity)
    # The drone's pan limit is in view (the head reaches it): a drawn line.
    lower, upper, _ = _urdf_limits(robot.urdf_path, robot.spec.pan_joint)
    assert upper in _levels(_axes(drone_figures["states.png"])["pan"])


def test_rate_panels_plot_the_csv_rates(paper):
    runs, figures = paper
    axes = _axes(figures["states.png"])
    for joint in ("pan", "tilt"):
        (line,) = _lines(axes[f"{joint} rate"], "optimal (critically damped)")
        np.testing.assert_array_equal(
            line.get_ydata(), runs["optimal"].columns[f"{joint}_rate"]
        )
        (desired,) = _lines(axes[f"{joint} rate"], "desired")
        np.testing.assert_array_equal(
            desired.get_ydata(), runs["optimal"].columns[f"{joint}_rate_des"]
        )


def test_errors_show_the_line_of_sight_error(drone):
    """The drone's camera looks away for seconds: the panel shows radians."""
    _, runs, figures = drone
    ax = _axes(figures["errors.png"])["line of sight"]
    (line,) = _lines(ax, "optimal (critically damped)")
    c = runs["optimal"].columns
    # Independent: the angle between the pointing axis and the target from
    # Pinocchio's FK of the logged state is in tests/robot/test_chain.py;
    # here the panel draws that column, floored for the log axis.
    np.testing.assert_array_equal(
        line.get_ydata(), np.maximum(c["line_of_sight_error"], 1e-16)
    )
    assert ax.get_yscale() == "log"
    assert ax.get_ylim()[1] > 1.0  # [rad] the miss is in view


def test_one_legend_below_the_axes_never_over_them(paper, drone):
    for drawn in (paper[1], drone[2]):
        for name in ("states.png", "torques.png", "errors.png"):
            figure = drawn[name]
            canvas = FigureCanvasAgg(figure)
            canvas.draw()
            renderer = canvas.get_renderer()
            (legend,) = figure.legends
            box = legend.get_window_extent(renderer)
            for ax in figure.axes:
                assert ax.get_legend() is None or ax.get_label() == "target", name
                assert not box.overlaps(ax.get_window_extent(renderer)), (name, ax)
            inside = figure.bbox
            assert inside.x0 <= box.x0 and box.x1 <= inside.x1, name
            assert inside.y0 <= box.y0 and box.y1 <= inside.y1, name


def test_held_torques_are_drawn_as_steps(robot):
    scenario = mp.load_scenario(
        {"controller": {"rate": 200.0}, "simulation": {"duration": 1.0}}
    )
    held = mp.simulate(robot, scenario, gains="optimal")
    smooth = mp.simulate(
        robot, mp.load_scenario({"simulation": {"duration": 1.0}}), gains="optimal"
    )
    for run, style in ((held, "steps-post"), (smooth, "default")):
        axes = _axes(draw_figures({"optimal": run})["torques.png"])
        for label in ("pan", "tilt", "pan, first 0.3 s"):
            (line,) = _lines(axes[label], "optimal (critically damped)")
            assert line.get_drawstyle() == style, (label, style)
            np.testing.assert_array_equal(
                line.get_xdata(), run.columns["t"][: len(line.get_xdata())]
            )


def test_a_small_path_beside_a_far_target_is_magnified(paper, drone):
    _, runs, figures = drone
    (main,) = figures["path.png"].axes
    (inset,) = main.child_axes
    c = runs["optimal"].columns
    (x_low, x_high), (y_low, y_high) = main.get_xlim(), main.get_ylim()
    extent = max(np.ptp(c["x"]), np.ptp(c["y"]))
    assert extent < 0.08 * max(x_high - x_low, y_high - y_low)  # a dot unmagnified
    x, y = inset.get_lines()[0].get_data()
    np.testing.assert_array_equal(x, c["x"])
    np.testing.assert_array_equal(y, c["y"])
    (ix_low, ix_high) = inset.get_xlim()
    assert np.ptp(c["x"]) > 0.5 * (ix_high - ix_low)  # the path fills the inset
    assert not paper[1]["path.png"].axes[0].child_axes  # the paper's needs none


def _titles(figures):
    """Each figure's title: the suptitle, or the single axes' title (path)."""
    return {
        name: figure.get_suptitle() or figure.axes[0].get_title()
        for name, figure in figures.items()
    }


def test_labels_speak_the_robots_language(paper, drone):
    """θ2, θ3 and the paper's figure numbers on its robot; TIAGo's joints on it."""
    config = tomllib.loads(
        (ROOT / "mobile_pointer" / "robot" / "configs" / "tiago.toml").read_text()
    )
    pan, tilt = config["pan_joint"], config["tilt_joint"]
    robot = drone[0]
    joints = {j.get("name") for j in ET.parse(robot.urdf_path).getroot().iter("joint")}
    assert {pan, tilt} <= joints  # the config's joints are the URDF's
    words = {
        "paper": ({"pan": "pan θ2", "tilt": "tilt θ3"}, paper[1]),
        "tiago": ({"pan": f"pan ({pan})", "tilt": f"tilt ({tilt})"}, drone[2]),
    }
    expected_axes = {
        "states.png": ("pan", "tilt", "pan rate", "tilt rate"),
        "torques.png": ("pan", "tilt"),
        "errors.png": ("pan", "tilt"),
    }
    for robot_name, (names, figures) in words.items():
        for figure, labels in expected_axes.items():
            axes = _axes(figures[figure])
            for label in labels:
                joint = label.split()[0]
                ylabel = axes[label].get_ylabel()
                assert ylabel.startswith(names[joint] + " "), (robot_name, ylabel)
        titles = _titles(figures)
        numbers = {"path.png": 4, "states.png": 5, "torques.png": 6}
        for figure, number in numbers.items():
            on_paper = f"(cf. Fig. {number})" in titles[figure]
            assert on_paper == (robot_name == "paper"), (robot_name, titles[figure])
            if robot_name != "paper":
                assert titles[figure].endswith(f"({robot_name})"), titles[figure]
        assert "Fig." not in titles["errors.png"]
        every = " ".join(ax.get_ylabel() for f in figures.values() for ax in f.axes)
        assert ("θ" in every) == (robot_name == "paper"), every


def test_the_time_held_at_a_stop_is_shaded(drone):
    """The shading spans the CSV's rows at a stop; the tilt row shows its times."""
    _, runs, figures = drone
    run = runs["optimal"]
    axes = _axes(figures["states.png"])
    t = run.columns["t"]
    for joint in ("pan", "tilt"):
        held = t[run.columns[f"{joint}_at_stop"] == 1.0]
        (shade,) = [
            c for c in axes[joint].collections if c.get_label() == "held at a URDF stop"
        ]
        xs = np.concatenate([p.vertices[:, 0] for p in shade.get_paths()])
        assert xs.min() == pytest.approx(held.min()) and xs.max() == pytest.approx(
            held.max()
        )
    labels = [x.get_text() for x in axes["tilt"].get_xticklabels() if x.get_text()]
    assert labels  # above the target panel, the tilt row keeps its time labels
