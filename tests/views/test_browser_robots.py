"""TIAGo's and PR2's recordings, and a moving target, in headless Chromium.

What the page must show is derived here from the URDF text (ElementTree),
the mesh files' own headers and yourdfpy's forward kinematics, never from
the scene code: the head's meshes, where they sit, the camera ray that ends
at the target, and the target that moves as the run's target does.
"""

from __future__ import annotations

import math
import struct
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import yourdfpy
from support.browser import chromium, require_chromium

import mobile_pointer as mp
from mobile_pointer.robot.spec import example_robot_data_share
from mobile_pointer.views import write_recording

pytestmark = pytest.mark.browser
require_chromium()

MC = "/meshcat/mobile_pointer"
FRAME_RATE = 25.0
PLATFORM = """
[platform]
knot_times = [0.0, 2.0, 4.0, 6.0, 8.0]
right_wheel_speeds = [0.0, 3.0, 3.5, 2.5, 3.0]
left_wheel_speeds = [0.0, 3.0, 2.5, 3.5, 3.0]
[simulation]
gains = "optimal"
"""
FIXED = "[target]\nposition = [6.0, 3.0, 1.5]\n"
#: An orbit of 4 m round (1, 0.5) at 1.6 m, 0.25 rad/s, from angle 0.
ORBIT = (1.0, 0.5, 4.0, 1.6, 0.25)
MOVING = (
    '[target]\nkind = "orbit"\norbit_centre = [{}, {}]\norbit_radius = {}\n'
    "orbit_height = {}\norbit_angular_speed = {}\n".format(*ORBIT)
)
#: URDF joints of each robot's head: (pan, tilt) and the frame that points.
HEADS = {
    "tiago": ("head_1_joint", "head_2_joint", "xtion_optical_frame"),
    "pr2": ("head_pan_joint", "head_tilt_joint", "wide_stereo_optical_frame"),
}
MAX_PAGE = 15 * 1024 * 1024


def _record(tmp_path_factory, name: str, target: str):
    folder = tmp_path_factory.mktemp(name)
    config = folder / "scenario.toml"
    config.write_text(f'[robot]\nconfig = "{name}"\n{target}{PLATFORM}')
    scenario = mp.load_scenario(config)
    robot = mp.load_robot(scenario.robot.config)
    run = mp.simulate(robot, scenario, "optimal")
    page = folder / "animation.html"
    write_recording(page, robot, scenario.target.position, run, FRAME_RATE)
    return page, robot, run


@pytest.fixture(scope="module")
def browser():
    with chromium() as running:
        yield running


@pytest.fixture(scope="module", params=sorted(HEADS))
def fixed(request, tmp_path_factory, browser):
    """Each robot pointing at a fixed target, its recording loaded."""
    path, robot, run = _record(tmp_path_factory, request.param, FIXED)
    with browser.open_page(path.as_uri()) as page:
        page.wait_for([f"{MC}/path/<object>", f"{MC}/camera_ray/line/<object>"])
        yield request.param, path, robot, run, page


@pytest.fixture(scope="module")
def orbiting(tmp_path_factory, browser):
    """TIAGo following a target on a circle."""
    path, robot, run = _record(tmp_path_factory, "tiago", MOVING)
    with browser.open_page(path.as_uri()) as page:
        page.wait_for([f"{MC}/target/<object>", f"{MC}/target_path/<object>"])
        yield path, robot, run, page


def _stl_triangles(path: Path) -> int:
    """Triangle count of a binary STL file, from its header."""
    data = path.read_bytes()
    (count,) = struct.unpack("<I", data[80:84])
    assert len(data) == 84 + 50 * count, f"{path} is not a binary STL"
    return count


def _urdf_meshes(robot, pan: str, tilt: str) -> dict[str, tuple[Path, str]]:
    """Scene node -> (mesh file, holding link) of every URDF mesh visual.

    A link's visuals hang under the nearest link above it (itself included)
    that the pan or tilt joint moves, else under the root link; named
    ``<link>_<visual name or visual_k>`` unless the link is that one.
    """
    root = ET.parse(robot.urdf_path).getroot()
    joint_to = {j.find("child").get("link"): j for j in root.findall("joint")}
    base = next(
        link.get("name")
        for link in root.findall("link")
        if link.get("name") not in joint_to
    )
    share = example_robot_data_share()
    out = {}
    for link in root.findall("link"):
        name = holder = link.get("name")
        while holder in joint_to and joint_to[holder].get("name") not in (pan, tilt):
            holder = joint_to[holder].find("parent").get("link")
        holder = holder if holder in joint_to else base
        for k, visual in enumerate(link.findall("visual")):
            mesh = visual.find("geometry/mesh")
            if mesh is None:
                continue
            label = visual.get("name") or f"visual_{k}"
            node = f"{MC}/robot/{holder}/" + (
                label if holder == name else f"{name}_{label}"
            )
            file = share / mesh.get("filename").removeprefix("package://")
            out[node] = (file, holder)
    return out


def _fk(robot, run, t: float, links):
    """World poses of URDF links by yourdfpy: the planar base pose times the
    URDF's transform from its root, posture and head angles set."""
    urdf = yourdfpy.URDF.load(str(robot.urdf_path), load_meshes=False)
    x, y, heading, pan, tilt = run.configuration(t)
    urdf.update_cfg(
        {**robot.spec.posture, robot.spec.pan_joint: pan, robot.spec.tilt_joint: tilt}
    )
    base = np.eye(4)
    base[:2, :2] = [
        [math.cos(heading), -math.sin(heading)],
        [math.sin(heading), math.cos(heading)],
    ]
    base[:2, 3] = x, y
    return {link: base @ urdf.get_transform(link, urdf.base_link) for link in links}


def _ends(page, node: str) -> list[np.ndarray]:
    """Both ends of a line's axis, in the world of the run (the scene's root
    node is shifted to frame the path)."""
    shift = np.linalg.inv(page.poses([MC])[MC])
    return [(shift @ [*p, 1.0])[:3] for p in page.axis_ends(f"{MC}/{node}/<object>")]


def test_page_is_self_contained_small_and_loads_offline(fixed):
    _, path, _, _, page = fixed
    assert path.stat().st_size < MAX_PAGE
    assert page.errors == []
    assert page.requests[0].startswith("file://")
    assert all(u.startswith(("file://", "data:")) for u in page.requests), page.requests


def test_the_heads_meshes_are_in_the_scene_as_shipped(fixed):
    """Every URDF mesh is a node; the head's (under the pan and tilt links)
    have the STL file's triangles, and the head links sit where yourdfpy puts
    them at a seeked time."""
    name, _, robot, run, page = fixed
    pan, tilt, _ = HEADS[name]
    expected = _urdf_meshes(robot, pan, tilt)
    root = ET.parse(robot.urdf_path).getroot()
    head_links = {
        j.find("child").get("link")
        for j in root.findall("joint")
        if j.get("name") in (pan, tilt)
    }
    head = {
        node: file for node, (file, holder) in expected.items() if holder in head_links
    }
    assert len(head) >= 2, head  # at least the pan and the tilt link's meshes
    paths = set(page.scene_paths())
    for node in expected:
        assert f"{node}/<object>" in paths, node
    for node, file in head.items():
        drawn = page.geometry(f"{node}/<object>")
        assert drawn["vertices"] == 3 * _stl_triangles(file), node
    t = 120 / FRAME_RATE
    page.scrub(t)
    nodes = [f"{MC}/robot/{link}" for link in head_links]
    poses = page.poses([MC, *nodes])
    shift = np.linalg.inv(poses[MC])
    for link, pose in _fk(robot, run, t, head_links).items():
        got = shift @ poses[f"{MC}/robot/{link}"]
        np.testing.assert_allclose(got, pose, atol=1e-5, err_msg=link)  # float32


def test_camera_ray_runs_along_the_pointing_axis_and_ends_at_the_target(fixed):
    """At converged times (error < 1e-7 rad): one end of the red ray at the
    pointing frame (yourdfpy), the other at the run's target, 1e-5 m."""
    name, _, robot, run, page = fixed
    frame = HEADS[name][2]
    for t in (100 / FRAME_RATE, 200 / FRAME_RATE):
        page.scrub(t)
        start, end = _ends(page, "camera_ray/line")
        camera = _fk(robot, run, t, [frame])[frame]
        ends = sorted((start, end), key=lambda p: np.linalg.norm(p - camera[:3, 3]))
        np.testing.assert_allclose(ends[0], camera[:3, 3], atol=1e-5)
        np.testing.assert_allclose(ends[1], run.target(t), atol=1e-5)
        np.testing.assert_allclose(
            camera[:3, 2],
            (ends[1] - ends[0]) / np.linalg.norm(ends[1] - ends[0]),
            atol=1e-6,
        )


def test_moving_target_and_its_line_follow_the_run(orbiting):
    _, _, run, page = orbiting
    cx, cy, radius, height, omega = ORBIT
    for frame in (50, 175):
        t = frame / FRAME_RATE
        page.scrub(t)
        poses = page.poses([MC, f"{MC}/target"])
        got = (np.linalg.inv(poses[MC]) @ poses[f"{MC}/target"])[:3, 3]
        np.testing.assert_allclose(got, run.target(t), atol=1e-5)
        orbit = [
            cx + radius * math.cos(omega * t),
            cy + radius * math.sin(omega * t),
            height,
        ]
        np.testing.assert_allclose(got, orbit, atol=1e-5)
        gaps = [
            np.linalg.norm(p - run.target(t)) for p in _ends(page, "to_target/line")
        ]
        assert min(gaps) < 1e-5, gaps  # the green line ends at the target
