"""Detections on a robot's camera: geometry, noise, dropout, seeds."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.perception import CameraModel, mounting

DRAWS = 20_000


@pytest.fixture(scope="module")
def tiago() -> mp.Robot:
    return mp.load_robot("tiago")


def _tiago_frames(robot: mp.Robot, seed: int, n: int = 50):
    rng = np.random.default_rng(seed)
    pan, tilt = robot.arm_limits
    q = np.column_stack(
        [
            rng.uniform(-50, 50, n),
            rng.uniform(-50, 50, n),
            rng.uniform(-math.pi, math.pi, n),
            rng.uniform(pan.lower, pan.upper, n),
            rng.uniform(tilt.lower, tilt.upper, n),
        ]
    )
    return robot.pointing_frames(q)


def test_a_target_on_the_axis_at_3_m_is_at_the_image_centre(tiago):
    camera = CameraModel(mounting=mounting(tiago))
    frames = _tiago_frames(tiago, 0)
    rng = np.random.default_rng(1)
    for origin, rotation in zip(frames.origin, frames.rotation, strict=True):
        axis = rotation @ tiago.pointing_axis
        seen = camera.detect(origin, rotation, origin + 3.0 * axis, rng)
        assert seen is not None
        assert abs(seen.u - 320.0) < 1e-9 and abs(seen.v - 240.0) < 1e-9
        assert seen.depth == pytest.approx(3.0, abs=1e-12)
        assert camera.detect(origin, rotation, origin - 3.0 * axis, rng) is None
        # beyond the image's right edge, along the camera's x in the world
        right = camera.camera_rotation(rotation)[:, 0]
        beyond = 3.0 * 320.0 / 525.0 * 1.01
        assert (
            camera.detect(origin, rotation, origin + 3 * axis + beyond * right, rng)
            is None
        )
        inside = origin + 3 * axis + 0.99 * beyond / 1.01 * right
        assert camera.detect(origin, rotation, inside, rng) is not None


def _draws(camera: CameraModel, point: np.ndarray, seed: int = 7):
    rng = np.random.default_rng(seed)
    origin, rotation = np.zeros(3), np.eye(3)
    return [camera.detect(origin, rotation, point, rng) for _ in range(DRAWS)]


def test_noise_has_the_stated_spread():
    camera = CameraModel(pixel_noise=1.5, depth_noise=2.0e-3)
    point = np.array([0.4, -0.3, 4.0])
    seen = _draws(camera, point)
    u0, _ = camera.project(point)
    u = np.array([d.u for d in seen])
    v = np.array([d.v for d in seen])
    depth = np.array([d.depth for d in seen])
    assert abs(u.std(ddof=1) / 1.5 - 1) < 0.05 and abs(v.std(ddof=1) / 1.5 - 1) < 0.05
    sigma_z = 2.0e-3 * 4.0**2
    assert abs(depth.std(ddof=1) / sigma_z - 1) < 0.05
    # unbiased: the means within 4 standard errors
    assert abs(u.mean() - u0) < 4 * 1.5 / math.sqrt(DRAWS)
    assert abs(depth.mean() - 4.0) < 4 * sigma_z / math.sqrt(DRAWS)
    # u, v, depth independent
    assert abs(np.corrcoef([u, v, depth])[np.triu_indices(3, 1)]).max() < 0.05


def test_the_reported_covariance_is_that_of_the_back_projected_point():
    camera = CameraModel(pixel_noise=2.0, depth_noise=3.0e-3)
    point = np.array([0.9, -0.6, 3.0])
    seen = _draws(camera, point)
    points = np.array([camera.back_project(d.u, d.v, d.depth) for d in seen])
    reported = np.mean([d.covariance for d in seen], axis=0)
    sample = np.cov(points.T)
    # Each entry within 5 % of the largest variance (sampling: ~1 %).
    assert np.abs(sample - reported).max() < 0.05 * np.diag(sample).max()


def test_a_bearing_only_camera_reports_the_ray_and_its_spread():
    camera = CameraModel(pixel_noise=2.0, depth_noise=math.inf)
    point = np.array([0.9, -0.6, 3.0])
    seen = _draws(camera, point)
    assert all(math.isnan(d.depth) for d in seen)
    rays = np.array([camera.to_world(d, np.zeros(3), np.eye(3)).point for d in seen])
    np.testing.assert_allclose(np.linalg.norm(rays, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(
        rays.mean(axis=0), point / np.linalg.norm(point), atol=1e-4
    )
    reported = seen[0].covariance
    assert np.linalg.matrix_rank(reported, tol=1e-14) == 2
    sample = np.cov(rays.T)
    assert np.abs(sample - reported).max() < 0.05 * np.diag(sample).max()


@pytest.mark.parametrize("dropout", [0.0, 0.1, 0.5, 1.0])
def test_dropout_drops_the_stated_fraction(dropout):
    camera = CameraModel(dropout=dropout)
    missing = sum(d is None for d in _draws(camera, np.array([0.0, 0.0, 2.0])))
    sigma = math.sqrt(DRAWS * dropout * (1 - dropout))
    assert abs(missing - DRAWS * dropout) <= 3 * sigma


def test_a_seed_reproduces_the_detections_and_another_differs():
    camera = CameraModel(pixel_noise=1.0, depth_noise=1.6e-3, dropout=0.2)
    point = np.array([0.2, 0.1, 3.0])

    def run(seed):
        rng = np.random.default_rng(seed)
        out = [camera.detect(np.zeros(3), np.eye(3), point, rng) for _ in range(300)]
        return [None if d is None else (d.u, d.v, d.depth) for d in out]

    assert run(5) == run(5)
    assert run(5) != run(6)


def test_every_frame_draws_the_same_numbers_seen_or_not():
    camera = CameraModel(pixel_noise=1.0, depth_noise=1.6e-3, dropout=0.3)
    origin, rotation = np.zeros(3), np.eye(3)
    seen_rng, unseen_rng = np.random.default_rng(3), np.random.default_rng(3)
    for _ in range(50):
        camera.detect(origin, rotation, np.array([0.0, 0.0, 3.0]), seen_rng)
        camera.detect(origin, rotation, np.array([0.0, 0.0, -3.0]), unseen_rng)
    assert seen_rng.random() == unseen_rng.random()


def test_to_world_undoes_the_camera_pose(tiago):
    camera = CameraModel(mounting=mounting(tiago), pixel_noise=1.0, depth_noise=2e-3)
    frames = _tiago_frames(tiago, 2, n=20)
    rng = np.random.default_rng(4)
    for origin, rotation in zip(frames.origin, frames.rotation, strict=True):
        cam = camera.camera_rotation(rotation)
        target = origin + cam @ np.array([0.3, -0.2, 2.5])
        noiseless = CameraModel(mounting=camera.mounting)
        seen = noiseless.detect(origin, rotation, target, rng)
        world = noiseless.to_world(seen, origin, rotation)
        np.testing.assert_allclose(world.point, target, rtol=0, atol=1e-12)
        noisy = camera.detect(origin, rotation, target, rng)
        world = camera.to_world(noisy, origin, rotation)
        np.testing.assert_allclose(
            world.covariance, cam @ noisy.covariance @ cam.T, rtol=0, atol=1e-15
        )
        assert not world.bearing_only
        np.testing.assert_array_equal(world.origin, origin)
