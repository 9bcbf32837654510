"""Scenes for the perception tests: a camera that keeps a target in view.

The camera is placed by hand (a look-at rotation), independently of any
robot, so the estimator's tests exercise the camera model and the filter
alone.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from mobile_pointer.perception import CameraModel, Estimate, Innovation, TargetEstimator

#: The RGB-D camera of the estimator tests: 30 Hz, 640 x 480 px, f = 525 px,
#: 1 px noise, σ_z = 1.6e-3 z² (about 4 cm at 5 m, as a Kinect-type sensor).
RGBD = CameraModel(
    rate=30.0,
    image_size=(640, 480),
    focal_length=525.0,
    pixel_noise=1.0,
    depth_noise=1.6e-3,
)


class Frame(NamedTuple):
    """One camera frame of a tracking run."""

    t: float
    innovation: Innovation | None  # None: no detection, or it initialised
    estimate: Estimate  # the estimator's, at t, after the frame


def look_at(origin: np.ndarray, target: np.ndarray) -> np.ndarray:
    """An optical frame at ``origin`` looking at ``target``, image upright.

    Columns: x (image right), y (image down), z (the optical axis).
    """
    z = np.asarray(target, float) - np.asarray(origin, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def track(
    estimator: TargetEstimator,
    truth: Callable[[float], np.ndarray],
    duration: float,
    seed: int,
    camera: CameraModel = RGBD,
    origin: Callable[[float], np.ndarray] | None = None,
) -> list[Frame]:
    """Detect ``truth(t)`` at every frame for ``duration`` [s] and fuse it.

    The camera at ``origin(t)`` (default (0, 0, 1) m) looks at the true
    target (a camera head that tracks it perfectly).
    """
    rng = np.random.default_rng(seed)
    where = origin or (lambda t: np.array([0.0, 0.0, 1.0]))
    frames = round(duration * camera.rate)
    out: list[Frame] = []
    for k in range(frames + 1):
        t = k / camera.rate
        o, p = where(t), truth(t)
        rotation = look_at(o, p)
        detection = camera.detect(o, rotation, p, rng)
        innovation = None
        if detection is not None:
            innovation = estimator.fuse(camera.to_world(detection, o, rotation), t)
        out.append(Frame(t, innovation, estimator.estimate(t)))
    return out
