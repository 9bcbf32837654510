"""The meshcat scene's geometry against the URDF (no browser needed)."""

from __future__ import annotations

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.robot import default_urdf_path
from mobile_pointer.views.scene import LINK_JOINTS, ROOT, PointingScene

NAMES = ("platform_x", "platform_y", "platform_heading", "pan", "tilt")


def _world_poses_of_visuals(robot, scene, q):
    """Scene: link pose (Pinocchio FK) x visual placement; cylinders corrected
    back to their URDF axis so both sides describe the same frame."""
    poses = scene.poses(q)
    out = {}
    for node, shape, placement, _ in scene.visuals():
        link_node = node.rsplit("/", 1)[0]
        world = poses[link_node] @ placement
        if type(shape).__name__ == "Cylinder":  # undo meshcat's y-axis correction
            world = world @ np.array(
                [[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1.0]]
            )
        out[node] = world
    return out


def _urdf_visual_poses(robot, q):
    """The same, from yourdfpy: link frame x visual origin, by visual name."""
    robot.urdf.update_cfg(dict(zip(NAMES, q, strict=True)))
    out = {}
    for link_name, link in robot.urdf.link_map.items():
        for visual in link.visuals:
            origin = np.eye(4) if visual.origin is None else visual.origin
            out[(link_name, visual.name)] = (
                robot.urdf.get_transform(link_name, "world") @ origin
            )
    return out


def _key(node):
    """(URDF link, visual name) of a scene node."""
    link, name = node.split("/")[-2:]
    if name.startswith("arm_tip_"):  # drawn with its parent link
        return "arm_tip", name[len("arm_tip_") :]
    return link, name


@pytest.mark.parametrize("q", [np.zeros(5), np.array([3.0, -2.0, 0.7, -2.5, 0.9])])
def test_every_visual_sits_where_the_urdf_puts_it(robot, q):
    scene = PointingScene(robot, (100.0, 100.0, 10.0), np.zeros((2, 2)))
    ours = _world_poses_of_visuals(robot, scene, q)
    theirs = _urdf_visual_poses(robot, q)
    assert len(ours) == len(theirs) == 9
    for node, pose in ours.items():
        np.testing.assert_allclose(pose, theirs[_key(node)], atol=1e-12, err_msg=node)


def test_visual_on_a_fixed_child_link_is_drawn_with_its_parent(tmp_path):
    text = (
        default_urdf_path()
        .read_text()
        .replace(
            '<link name="arm_tip"/>',
            '<link name="arm_tip"><visual name="cap"><origin xyz="0.01 0 0"/>'
            '<geometry><sphere radius="0.02"/></geometry></visual></link>',
        )
    )
    path = tmp_path / "tip.urdf"
    path.write_text(text)
    robot = mp.load_robot(path)
    scene = PointingScene(robot, (100.0, 100.0, 10.0), np.zeros((2, 2)))
    q = np.array([1.0, 2.0, 0.3, 0.4, 0.5])
    ours = _world_poses_of_visuals(robot, scene, q)
    node = f"{ROOT}/robot/arm/arm_tip_cap"
    assert node in ours
    np.testing.assert_allclose(
        ours[node], _urdf_visual_poses(robot, q)[("arm_tip", "cap")], atol=1e-12
    )


def test_animated_nodes_are_the_link_frames(robot):
    scene = PointingScene(robot, (100.0, 100.0, 10.0), np.zeros((2, 2)))
    q = np.array([1.0, 2.0, 0.3, 0.4, 0.5])
    poses = scene.poses(q)
    robot.urdf.update_cfg(dict(zip(NAMES, q, strict=True)))
    for link in LINK_JOINTS:
        np.testing.assert_allclose(
            poses[f"{ROOT}/robot/{link}"],
            robot.urdf.get_transform(link, "world"),
            atol=1e-12,
        )
    # The line to the target starts at the pivot and points at the target.
    to_target = poses[f"{ROOT}/to_target"]
    direction = np.array([100.0, 100.0, 10.0]) - to_target[:3, 3]
    np.testing.assert_allclose(
        to_target[:3, 0], direction / np.linalg.norm(direction), atol=1e-12
    )


def test_the_scene_of_a_long_run_takes_memory_linear_in_its_samples(robot):
    """An hour at 100 Hz (360 001 samples): the sphere's size from the farthest
    distance without the N x N array (8.9 GiB for 200 s before)."""
    import tracemalloc

    from mobile_pointer.views.scene import PointingScene, _farthest

    rng = np.random.default_rng(3)
    count = 360_001
    path = np.cumsum(rng.normal(0.0, 0.01, (count, 2)), axis=0)
    target = np.column_stack([path + 30.0, np.full(count, 5.0)])
    tracemalloc.start()
    scene = PointingScene(robot, target[0], path, target)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 100 * 2**20, peak  # a few copies of the samples, not N^2
    # Against the exact pairwise maximum on a subsample: never under it, at
    # most the path's bounding-box diagonal over it.
    small_path, small_target = path[::3000], target[::3000]
    gaps = small_target[:, None, :2] - small_path[None, :, :]
    exact = np.sqrt(np.max(np.sum(gaps**2, axis=2) + small_target[:, None, 2] ** 2))
    diagonal = np.linalg.norm(np.ptp(small_path, axis=0))
    estimate = _farthest(small_target, small_path)
    assert exact <= estimate <= exact + diagonal + 1e-9
    assert 0.1 <= scene.target_radius <= 1.0
