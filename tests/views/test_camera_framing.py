"""The recording's camera frames the robot and the target, in every example.

Each example scenario is simulated; at sample times the camera the scene
animates (the point looked at and the camera's position) is turned into a
pinhole projection here (meshcat's 75-degree vertical field of view, a
960 x 640 page) and the robot's base, its head and the target must be in
front of it and inside the image, the robot at least 3 % of its height.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.simulation import uniform_times
from mobile_pointer.views.scene import ROOT, PointingScene
from mobile_pointer.views.visuals import animated_links

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FOV = np.radians(75.0)
ASPECT = 960 / 640
FRAME_RATE = 10.0


def _project(eye, centre, point):
    """Normalised image coordinates (-1..1) and depth of ``point``."""
    forward = (centre - eye) / np.linalg.norm(centre - eye)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    d = point - eye
    depth = d @ forward
    half = np.tan(FOV / 2) * depth
    return (d @ right) / (half * ASPECT), (d @ up) / half, depth


@pytest.fixture(
    scope="module", params=["drone_overhead", "walker_circle", "tiago", "paper"]
)
def example(request):
    scenario = mp.load_scenario(EXAMPLES / f"{request.param}.toml")
    robot = mp.load_robot(scenario.robot.config)
    run = mp.simulate(robot, scenario, "optimal")
    return request.param, robot, scenario, run


def test_the_robot_and_the_target_are_in_every_frame(example):
    name, robot, scenario, run = example
    scene = PointingScene.for_run(robot, scenario.target.position, run)
    times = uniform_times(float(run.columns["t"][-1]), FRAME_RATE)
    qs = [run.configuration(float(t)) for t in times]
    centres, eyes = scene.camera(qs, times, smooth=round(FRAME_RATE / 2))
    links = {jid: link for link, jid in animated_links(robot).items()}
    smallest = 1.0
    for k in range(0, len(times), max(1, len(times) // 12)):
        poses = scene.poses(qs[k], float(times[k]))
        base = poses[f"{ROOT}/robot/{links[3]}"][:3, 3]
        head = poses[f"{ROOT}/robot/{links[5]}"][:3, 3]
        target = np.asarray(scene.target_at(float(times[k])))
        ends = []
        for what, point in (("base", base), ("head", head), ("target", target)):
            x, y, depth = _project(eyes[k], centres[k], point)
            assert depth > 0.1, (name, times[k], what)
            assert abs(x) < 0.95 and abs(y) < 0.95, (name, times[k], what, x, y)
            ends.append(y)
        smallest = min(smallest, abs(ends[1] - ends[0]) / 2)
    assert smallest > 0.03, (name, smallest)  # the drone at 20 m, overhead: 3.4 %
