"""A bearing-only camera: the estimator learns across the ray, and triangulates."""

from __future__ import annotations

import math

import numpy as np
import pytest
from perception_scenes import look_at, track
from scipy.stats import chi2

from mobile_pointer.perception import CameraModel, EstimatorModel, TargetEstimator

BEARING = CameraModel(
    rate=30.0, focal_length=525.0, pixel_noise=1.0, depth_noise=math.inf
)


def _tracking(position: np.ndarray, variance: float) -> TargetEstimator:
    estimator = TargetEstimator(EstimatorModel(acceleration_noise=1e-4))
    estimator.reset(position, variance * np.eye(3))
    return estimator


def test_a_bearing_informs_across_the_ray_only():
    origin, target = np.array([0.0, 0.0, 1.0]), np.array([5.0, 0.3, 1.4])
    rotation = look_at(origin, target)
    seen = BEARING.detect(origin, rotation, target, np.random.default_rng(0))
    assert seen is not None and math.isnan(seen.depth)
    world = BEARING.to_world(seen, origin, rotation)
    assert world.bearing_only
    ray = (world.point - origin) / np.linalg.norm(world.point - origin)
    estimator = _tracking(target + np.array([0.0, 0.5, -0.4]), 1.0)
    before = estimator.covariance[:3, :3].copy()
    innovation = estimator.fuse(world, 0.0)
    assert innovation is not None and innovation.residual.shape == (2,)
    after = estimator.covariance[:3, :3]
    assert ray @ after @ ray == pytest.approx(ray @ before @ ray, rel=1e-12)
    across = np.linalg.svd(ray[None, :])[2][1:]  # two unit vectors across
    assert np.all(np.diag(across @ after @ across.T) < 1e-3)  # was 1 m²
    # the estimate is pulled onto the ray (to the noise's 1 px at 5 m)
    offset = estimator.state[:3] - origin
    assert np.linalg.norm(offset - (offset @ ray) * ray) < 0.05


def test_a_bearing_cannot_start_the_filter_nor_see_behind():
    origin, target = np.zeros(3), np.array([3.0, 0.0, 0.0])
    rotation = look_at(origin, target)
    seen = BEARING.detect(origin, rotation, target, np.random.default_rng(1))
    world = BEARING.to_world(seen, origin, rotation)
    estimator = TargetEstimator(EstimatorModel())
    assert estimator.fuse(world, 0.0) is None and estimator.estimate(0.0).lost
    behind = _tracking(-target, 0.1)
    assert behind.fuse(world, 0.0) is None
    np.testing.assert_array_equal(behind.state[:3], -target)


def test_a_moving_bearing_only_camera_triangulates_a_still_target():
    """From (0, y, 1) sweeping y over 3 m in 6 s, a target 5 m away.

    Started 1 m too far along the first ray: the parallax brings it in; the
    error at the end within the filter's covariance (chi²₃ at 0.999) and
    under 5 cm. The target is known to be still (velocity σ 0): a target
    free to move at constant velocity, seen from a camera itself moving at
    constant velocity, has no observable range (bearings-only target motion
    analysis needs the observer to manoeuvre).
    """
    target = np.array([5.0, 0.5, 1.2])

    def origin(t):
        return np.array([0.0, -1.5 + 0.5 * t, 1.0])

    first = origin(0.0)
    ray = (target - first) / np.linalg.norm(target - first)
    estimator = TargetEstimator(EstimatorModel(acceleration_noise=1e-6, velocity_std=0))
    estimator.reset(target + 1.0 * ray, np.eye(3))
    frames = track(estimator, lambda t: target, 6.0, 2, BEARING, origin)
    assert all(frame.innovation is not None for frame in frames)
    final = frames[-1].estimate
    error = final.position - target
    assert error @ np.linalg.solve(final.covariance[:3, :3], error) < chi2.ppf(0.999, 3)
    assert np.linalg.norm(error) < 0.05
    assert np.linalg.norm(final.velocity) < 0.05
