"""The rolling base in the views: path.png's attitude panel, the scene's base.

The panel's curves are read back from its Line2D data and compared with the
run's columns; the scene's base is compared with a pose built here from
scipy's Euler angles and the rotation centre (``docs/motion.md``), not
through the package's own ``spatial_motion``.
"""

from __future__ import annotations

import io
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mobile_pointer as mp
from mobile_pointer.views import draw_figures
from mobile_pointer.views.offline import offline_visualizer
from mobile_pointer.views.recording import draw_run
from mobile_pointer.views.scene import LINK_JOINTS, ROOT, TO_TARGET, PointingScene

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TIMES = (0.0, 0.37, 1.0, 1.9)


@pytest.fixture(scope="module")
def ship():
    tables = tomllib.loads((EXAMPLES / "ship_antenna.toml").read_text())
    tables["simulation"]["duration"] = 2.0
    scenario = mp.load_scenario(tables)
    robot = mp.load_robot(scenario.robot.config)
    return robot, scenario, mp.simulate(robot, scenario)


@pytest.fixture(scope="module")
def paper(robot):
    scenario = mp.load_scenario({"simulation": {"duration": 2.0}})
    return mp.simulate(robot, scenario)


def _expected_base(scenario, run, t):
    """World-from-base at t: R = Rz Ry Rx, turned about C = (x, y, h + heave)."""
    attitude = scenario.platform_attitude()
    state = attitude.at(t)
    x, y, heading = run.configuration(t)[:3]
    rotation = Rotation.from_euler(
        "ZYX", [heading, state.pitch, state.roll]
    ).as_matrix()
    h = scenario.platform.attitude.centre_height
    centre = np.array([x, y, h + state.heave])
    pose = np.eye(4)
    pose[:3, :3] = rotation
    pose[:3, 3] = centre - rotation @ np.array([0.0, 0.0, h])
    return pose


def _panel(figure):
    axes = {ax.get_label(): ax for ax in figure.axes}
    return axes["attitude"], axes["heave"]


def _line(ax, label):
    (line,) = [ln for ln in ax.get_lines() if ln.get_label() == label]
    return np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)


def test_the_ship_run_has_the_attitude_columns(ship):
    _, _, run = ship
    assert {"roll", "pitch", "heave"} <= set(run.columns)
    assert run.base_pose is not None
    assert np.ptp(run.columns["roll"]) > 0.01  # the deck does roll in 2 s


def test_path_figure_has_an_attitude_panel_with_the_run_columns(ship):
    _, _, run = ship
    figure = draw_figures(run)["path.png"]
    figure.savefig(io.BytesIO(), format="png", dpi=40)
    attitude, heave = _panel(figure)
    c = run.columns
    for name in ("roll", "pitch"):
        t, value = _line(attitude, name)
        np.testing.assert_array_equal(t, c["t"])
        np.testing.assert_allclose(value, c[name] * 180.0 / np.pi, rtol=1e-12)
    t, value = _line(heave, "heave")
    np.testing.assert_array_equal(t, c["t"])
    np.testing.assert_array_equal(value, c["heave"])
    assert "[deg]" in attitude.get_ylabel()
    assert "[m]" in heave.get_ylabel()
    assert attitude.get_xlabel() == "t [s]"
    # One legend for the panel, naming all three.
    assert heave.get_legend() is None
    texts = [t.get_text() for t in attitude.get_legend().get_texts()]
    assert texts == ["roll", "pitch", "heave"]


def test_level_path_figure_is_unchanged(paper):
    """A level base: one path axes (and any inset), no attitude panel."""
    assert "roll" not in paper.columns
    assert paper.base_pose is None
    figure = draw_figures(paper)["path.png"]
    labels = [ax.get_label() for ax in figure.axes]
    assert "attitude" not in labels and "heave" not in labels
    assert tuple(figure.get_size_inches()) == (6.0, 5.0)
    main = [ax for ax in figure.axes if ax.get_label() != "platform path, magnified"]
    assert len(main) == 1


def test_the_scene_base_is_the_rolling_deck(ship):
    robot, scenario, run = ship
    scene = PointingScene.for_run(robot, scenario.target.position, run)
    node = f"{ROOT}/robot/platform"
    assert LINK_JOINTS["platform"] == "platform_heading"
    for t in TIMES:
        expected = _expected_base(scenario, run, t)
        # the platform link's frame is the base frame (heading joint, at
        # the base origin on the paper robot)
        level = robot.frame_in_world(np.zeros(5), "platform_heading")
        poses = scene.poses(run.configuration(t), t)
        np.testing.assert_allclose(poses[node], expected @ level, atol=1e-12)
        assert not np.allclose(expected[:3, :3], np.eye(3), atol=1e-3)  # tilted


def test_the_arm_moves_relative_to_the_rolling_base(ship):
    """Each link's pose in the base frame is the level FK at (0, 0, 0, pan, tilt)."""
    robot, scenario, run = ship
    scene = PointingScene.for_run(robot, scenario.target.position, run)
    for t in TIMES:
        q = run.configuration(t)
        base = _expected_base(scenario, run, t)
        poses = scene.poses(q, t)
        local = np.array([0.0, 0.0, 0.0, q[3], q[4]])
        for link, joint in LINK_JOINTS.items():
            in_base = robot.frame_in_world(local, joint)
            np.testing.assert_allclose(
                poses[f"{ROOT}/robot/{link}"], base @ in_base, atol=1e-12
            )
        pivot = (base @ robot.frame_in_world(local, "pan"))[:3, 3]
        np.testing.assert_allclose(poses[TO_TARGET][:3, 3], pivot, atol=1e-12)


def _keyframe(animation, node, frame):
    """The transform keyframed for ``node`` at ``frame`` (position, quaternion)."""
    (clip,) = [c for p, c in animation.clips.items() if p.lower() == f"/meshcat/{node}"]
    position, quaternion = clip.tracks["position"], clip.tracks["quaternion"]
    k = position.frames.index(frame)
    pose = np.eye(4)
    pose[:3, :3] = Rotation.from_quat(quaternion.values[k]).as_matrix()
    pose[:3, 3] = position.values[k]
    return pose


def test_the_recording_carries_the_rolling_base(ship):
    robot, scenario, run = ship
    vis = offline_visualizer()
    frame_rate = 10.0
    animation = draw_run(vis, robot, scenario.target.position, run, frame_rate)
    level = robot.frame_in_world(np.zeros(5), "platform_heading")
    for frame in (0, 4, 10, 19):
        t = frame / frame_rate
        pose = _keyframe(animation, f"{ROOT}/robot/platform", frame)
        expected = _expected_base(scenario, run, t) @ level
        np.testing.assert_allclose(pose, expected, atol=1e-6)


def test_a_level_scene_is_as_before(robot, paper):
    """No base pose: the scene's poses are the FK at q itself, as before."""
    scene = PointingScene.for_run(robot, (0.0, 0.0, 0.0), paper)
    assert scene.base_pose is None
    for t in TIMES:
        q = paper.configuration(t)
        poses = scene.poses(q, t)
        for link, joint in LINK_JOINTS.items():
            np.testing.assert_array_equal(
                poses[f"{ROOT}/robot/{link}"], robot.frame_in_world(q, joint)
            )


@pytest.mark.browser
def test_the_browser_draws_the_deck_rolled_and_heaved(ship, tmp_path):
    """Scrub the ship's recording in headless chromium: the base link drawn
    in the browser is the independent rolling pose (three.js: float32)."""
    from support.browser import chromium, require_chromium

    from mobile_pointer.views import write_recording

    require_chromium()
    robot, scenario, run = ship
    path = write_recording(
        tmp_path / "animation.html", robot, scenario.target.position, run, 25.0
    )
    mc = f"/meshcat/{ROOT}"
    level = robot.frame_in_world(np.zeros(5), "platform_heading")
    with chromium() as browser, browser.open_page(path.as_uri()) as page:
        page.wait_for([f"{mc}/robot/arm/barrel/<object>", f"{mc}/path/<object>"])
        for frame in (50, 10, 0, 25):
            t = frame / 25.0
            assert page.scrub(t) == pytest.approx(t, abs=1e-9)
            poses = page.poses([mc, f"{mc}/robot/platform"])
            got = np.linalg.inv(poses[mc]) @ poses[f"{mc}/robot/platform"]
            expected = _expected_base(scenario, run, t) @ level
            np.testing.assert_allclose(got, expected, atol=1e-5, err_msg=str(t))
