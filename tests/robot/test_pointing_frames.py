"""The batched pointing frames against Pinocchio's forward kinematics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from support.heads import mast_urdf

import mobile_pointer as mp


def _configurations(seed: int, n: int = 200) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = rng.uniform(-4.0, 4.0, size=(n, 5))
    q[:, :2] *= 50.0  # positions far from the origin
    return q


def _assert_frames_are_pinocchio_fk(robot: mp.Robot, q: np.ndarray) -> None:
    frames = robot.pointing_frames(q)
    assert frames.origin.shape == (len(q), 3)
    assert frames.rotation.shape == (len(q), 3, 3)
    model, data = robot.model, robot.model.createData()
    frame_id = model.getFrameId(robot.pointing_frame)
    for k, row in enumerate(q):
        pin.framesForwardKinematics(model, data, robot.to_pinocchio(row))
        placement = data.oMf[frame_id]
        np.testing.assert_allclose(
            frames.origin[k], placement.translation, rtol=0, atol=1e-12
        )
        np.testing.assert_allclose(
            frames.rotation[k], placement.rotation, rtol=0, atol=1e-12
        )


@pytest.mark.parametrize("name", ["paper", "tiago", "pr2"])
def test_frames_are_pinocchio_forward_kinematics(name):
    _assert_frames_are_pinocchio_fk(mp.load_robot(name), _configurations(3))


def test_frames_of_a_mast_of_unaligned_axes(tmp_path):
    config = mast_urdf(tmp_path, pan_axis=(0.01, 0.0, 1.0), tilt_axis=(0.3, 1.0, 0.1))
    _assert_frames_are_pinocchio_fk(mp.load_robot(config), _configurations(4))


@pytest.mark.parametrize("name", ["paper", "tiago"])
def test_frames_carry_the_rays(name):
    robot = mp.load_robot(name)
    q = _configurations(5)
    frames, rays = robot.pointing_frames(q), robot.pointing_rays(q)
    np.testing.assert_array_equal(frames.origin, rays.origin)
    np.testing.assert_allclose(
        frames.rotation @ robot.pointing_axis, rays.axis, rtol=0, atol=1e-15
    )
    # proper rotations
    gram = np.einsum("nji,njk->nik", frames.rotation, frames.rotation)
    np.testing.assert_allclose(gram, np.broadcast_to(np.eye(3), gram.shape), atol=1e-13)
    np.testing.assert_allclose(np.linalg.det(frames.rotation), 1.0, atol=1e-13)
