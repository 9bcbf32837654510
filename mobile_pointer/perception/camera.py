"""A pinhole camera on the robot's pointing frame, and what it detects.

Image convention: the camera frame sits on the pointing frame, ``z`` along
the optical axis (= the pointing axis; the depth), ``x`` to the image's
right (u grows), ``y`` down it (v grows), as a ROS optical frame. Its axes
in the pointing frame are :attr:`CameraModel.mounting`;
:func:`~mobile_pointer.perception.mounting` makes ``y`` the world's down at
the home configuration (all five coordinates 0), so the image is upright
there: on the paper robot (axis +x of ``arm_tip``) ``x = -y_tip``,
``y = -z_tip``; on TIAGo and PR2 (optical frames) it is the identity. The
image spans [0, width] × [0, height] px, the principal point at its centre:
``u = width/2 + f x/z``, ``v = height/2 + f y/z``; the depth is z [m], not
the range. The noise and the order of the random draws:
:class:`CameraModel`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from .checks import fraction, nonnegative, pixel_pair, positive, rotation
from .detection import Detection, WorldDetection

__all__ = ["OPTICAL", "CameraModel"]

#: The mounting of a pointing frame that is an optical frame (the identity).
OPTICAL: tuple[float, ...] = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


@dataclass(frozen=True)
class CameraModel:
    """A pinhole camera: its frame rate, delay, image, optics and noise.

    Noise, all independent: u and v each get N(0, ``pixel_noise``²) [px];
    the depth N(0, σ_z²), the structured-light law σ_z = ``depth_noise`` ·
    z² (z the true depth [m]); ``depth_noise = inf`` is a bearing-only
    camera (the depth is nan). A frame has no detection with probability
    ``dropout``. Each :meth:`detect` draws, always and in this order, one
    uniform (the dropout) and three standard normals (u, v, depth), whether
    or not it detects: a seeded generator gives the same stream whatever
    the geometry.

    Attributes:
        rate: Frames per second [Hz], > 0.
        latency: From capture to the controller [s], >= 0.
        image_size: ``(width, height)`` [px], integers > 0.
        focal_length: f [px], finite > 0 (the primary key; see
            :attr:`field_of_view`).
        pixel_noise: σ of u and of v [px], >= 0.
        depth_noise: k of σ_z = k z² [1/m], >= 0, or inf (bearing-only).
        dropout: Probability that a frame has no detection, in [0, 1].
        mounting: The camera frame's axes in the pointing frame, a rotation
            as 9 numbers row by row (default :data:`OPTICAL`, right for
            TIAGo and PR2; :func:`~mobile_pointer.perception.mounting` gives
            any robot's, the paper robot's among them).

    Raises:
        InvalidInputError: Naming the first setting out of its range.
    """

    rate: float = 30.0
    latency: float = 0.0
    image_size: tuple[int, int] = (640, 480)
    focal_length: float = 525.0
    pixel_noise: float = 0.0
    depth_noise: float = 0.0
    dropout: float = 0.0
    mounting: tuple[float, ...] = OPTICAL

    def __post_init__(self) -> None:
        values: dict[str, Any] = {
            "rate": positive("rate", self.rate, "Hz"),
            "latency": nonnegative("latency", self.latency, "s"),
            "image_size": pixel_pair("image_size", self.image_size),
            "focal_length": positive("focal_length", self.focal_length, "px"),
            "pixel_noise": nonnegative("pixel_noise", self.pixel_noise, "px"),
            "depth_noise": nonnegative(
                "depth_noise", self.depth_noise, "1/m", "bearing-only"
            ),
            "dropout": fraction("dropout", self.dropout),
            "mounting": rotation("mounting", self.mounting),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)

    @property
    def field_of_view(self) -> float:
        """The horizontal field of view 2 atan(width / 2f) [rad]."""
        return 2.0 * math.atan(self.image_size[0] / (2.0 * self.focal_length))

    @property
    def vertical_field_of_view(self) -> float:
        """The vertical field of view 2 atan(height / 2f) [rad]."""
        return 2.0 * math.atan(self.image_size[1] / (2.0 * self.focal_length))

    @property
    def principal_point(self) -> tuple[float, float]:
        """The image centre ``(width/2, height/2)`` [px]."""
        return self.image_size[0] / 2.0, self.image_size[1] / 2.0

    @property
    def period(self) -> float:
        """The time between frames 1 / rate [s]."""
        return 1.0 / self.rate

    @property
    def bearing_only(self) -> bool:
        """Whether the camera measures no depth (``depth_noise = inf``)."""
        return math.isinf(self.depth_noise)

    @cached_property
    def mounting_matrix(self) -> np.ndarray:
        """:attr:`mounting` as a (3, 3) rotation (columns: x, y, z)."""
        return np.array(self.mounting).reshape(3, 3)

    def camera_rotation(self, frame_rotation: np.ndarray) -> np.ndarray:
        """The camera frame's rotation in the world, shape (..., 3, 3).

        Args:
            frame_rotation: The pointing frame's, shape (..., 3, 3).
        """
        return np.asarray(frame_rotation, dtype=float) @ self.mounting_matrix

    def to_camera(
        self, frame_origin: np.ndarray, frame_rotation: np.ndarray, point: np.ndarray
    ) -> np.ndarray:
        """A point of the world in the camera frame [m], shape (..., 3).

        Args:
            frame_origin: The pointing frame's origin [m], shape (..., 3).
            frame_rotation: Its rotation, shape (..., 3, 3).
            point: The point in the world [m], shape (..., 3).
        """
        offset = np.asarray(point, dtype=float) - np.asarray(frame_origin, float)
        return np.einsum(
            "...ji,...j->...i", self.camera_rotation(frame_rotation), offset
        )

    def project(self, point_in_camera: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The pixel ``(u, v)`` [px] of points in the camera frame.

        Args:
            point_in_camera: Shape (..., 3) [m].

        Returns:
            u and v, each of shape (...); nan where the point is not in
            front of the camera (z <= 0).
        """
        p = np.asarray(point_in_camera, dtype=float)
        z = np.where(p[..., 2] > 0.0, p[..., 2], np.nan)
        cx, cy = self.principal_point
        f = self.focal_length
        return cx + f * p[..., 0] / z, cy + f * p[..., 1] / z

    def in_view(self, point_in_camera: np.ndarray) -> np.ndarray:
        """Whether points in the camera frame project inside the image.

        Args:
            point_in_camera: Shape (..., 3) [m].

        Returns:
            Booleans of shape (...): in front (z > 0) and 0 <= u <= width,
            0 <= v <= height.
        """
        u, v = self.project(point_in_camera)
        width, height = self.image_size
        with np.errstate(invalid="ignore"):
            return (0.0 <= u) & (u <= width) & (0.0 <= v) & (v <= height)

    def back_project(
        self, u: np.ndarray | float, v: np.ndarray | float, depth: np.ndarray | float
    ) -> np.ndarray:
        """The point in the camera frame [m] at pixel (u, v) and depth z.

        Args:
            u: Column [px].
            v: Row [px].
            depth: Depth along the optical axis [m].

        Returns:
            Shape (..., 3), the broadcast shape of the arguments.
        """
        cx, cy = self.principal_point
        z = np.asarray(depth, dtype=float)
        x = (np.asarray(u, dtype=float) - cx) * z / self.focal_length
        y = (np.asarray(v, dtype=float) - cy) * z / self.focal_length
        return np.stack(np.broadcast_arrays(x, y, z), axis=-1)

    def detect(
        self,
        frame_origin: np.ndarray,
        frame_rotation: np.ndarray,
        target_in_world: np.ndarray,
        rng: np.random.Generator,
    ) -> Detection | None:
        """One frame: the target's noisy pixel and depth, if it is seen.

        Args:
            frame_origin: The pointing frame's origin [m], shape (3,).
            frame_rotation: Its rotation, shape (3, 3).
            target_in_world: The target [m], shape (3,).
            rng: Draws one uniform, then three normals (class docstring).

        Returns:
            The detection, or None if the target is behind the camera, does
            not project inside the image, or the frame drops out.
        """
        dropped = rng.random() < self.dropout
        du, dv, dz = (float(n) for n in rng.standard_normal(3))
        offset = np.asarray(target_in_world, float) - np.asarray(frame_origin, float)
        x, y, z = (float(c) for c in offset @ self.camera_rotation(frame_rotation))
        if dropped or not z > 0.0:
            return None
        (cx, cy), f = self.principal_point, self.focal_length
        u0, v0 = cx + f * x / z, cy + f * y / z
        if not (0.0 <= u0 <= self.image_size[0] and 0.0 <= v0 <= self.image_size[1]):
            return None
        u, v = u0 + self.pixel_noise * du, v0 + self.pixel_noise * dv
        if self.bearing_only:
            return Detection(u, v, math.nan, self.covariance(u, v, math.nan))
        depth = z + self.depth_noise * z * z * dz
        return Detection(u, v, depth, self.covariance(u, v, depth))

    def covariance(self, u: float, v: float, depth: float) -> np.ndarray:
        """The covariance of a detection's point in the camera frame, (3, 3).

        First order in the noise, at the measured values: the point
        ``back_project(u, v, depth)`` [m²]; for a bearing-only camera
        (``depth`` nan) the point on the ray at unit range [rad²].
        """
        sp2 = self.pixel_noise**2
        f = self.focal_length
        cx, cy = self.principal_point
        if self.bearing_only:
            ray = np.array([(u - cx) / f, (v - cy) / f, 1.0])
            norm = float(np.linalg.norm(ray))
            across = np.eye(3) - np.outer(ray, ray) / norm**2
            jacobian = across[:, :2] / (f * norm)  # d(unit ray)/d(u, v)
            return np.asarray(sp2 * jacobian @ jacobian.T)
        jacobian = np.array(
            [[depth / f, 0.0, (u - cx) / f], [0.0, depth / f, (v - cy) / f], [0, 0, 1]]
        )
        variances = np.diag([sp2, sp2, (self.depth_noise * depth * depth) ** 2])
        return np.asarray(jacobian @ variances @ jacobian.T)

    def to_world(
        self,
        detection: Detection,
        frame_origin: np.ndarray,
        frame_rotation: np.ndarray,
    ) -> WorldDetection:
        """A detection in the world, through a (measured) pointing-frame pose.

        Args:
            detection: From :meth:`detect`.
            frame_origin: The pointing frame's origin [m], shape (3,): the
                pose the robot believes it had at capture.
            frame_rotation: Its rotation, shape (3, 3).

        Returns:
            The point and its covariance rotated to the world (the pose is
            taken as exact: its own error is not added).
        """
        rotation = self.camera_rotation(frame_rotation)
        origin = np.asarray(frame_origin, dtype=float)
        bearing_only = math.isnan(detection.depth)
        if bearing_only:
            cx, cy = self.principal_point
            f = self.focal_length
            ray = np.array([(detection.u - cx) / f, (detection.v - cy) / f, 1.0])
            in_camera = ray / np.linalg.norm(ray)
        else:
            in_camera = self.back_project(detection.u, detection.v, detection.depth)
        covariance = rotation @ detection.covariance @ rotation.T
        return WorldDetection(
            origin + rotation @ in_camera,
            0.5 * (covariance + covariance.T),
            origin,
            bearing_only,
        )
