"""The batched pointing rays against Pinocchio's forward kinematics."""

from __future__ import annotations

import numpy as np
import pytest
from support.heads import mast_urdf

import mobile_pointer as mp


def _configurations(seed: int, n: int = 200) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = rng.uniform(-4.0, 4.0, size=(n, 5))
    q[:, :2] *= 50.0  # positions far from the origin
    return q


def _assert_rays_are_pinocchio_fk(robot: mp.Robot, q: np.ndarray) -> None:
    rays = robot.pointing_rays(q)
    for k, row in enumerate(q):
        pose = robot.frame_in_world(row)
        np.testing.assert_allclose(rays.origin[k], pose[:3, 3], rtol=0, atol=1e-12)
        axis = pose[:3, :3] @ robot.pointing_axis
        np.testing.assert_allclose(rays.axis[k], axis, rtol=0, atol=1e-14)


@pytest.mark.parametrize("name", ["paper", "tiago", "pr2"])
def test_rays_are_pinocchio_forward_kinematics(name):
    _assert_rays_are_pinocchio_fk(mp.load_robot(name), _configurations(1))


@pytest.mark.parametrize(
    ("pan_axis", "tilt_axis"),
    [((0.0, 0.0, 1.0), (0.0, -1.0, 0.0)), ((0.01, 0.0, 1.0), (0.3, 1.0, 0.1))],
)
def test_rays_of_a_mast_of_unaligned_axes(tmp_path, pan_axis, tilt_axis):
    config = mast_urdf(tmp_path, pan_axis=pan_axis, tilt_axis=tilt_axis)
    _assert_rays_are_pinocchio_fk(mp.load_robot(config), _configurations(2))
