"""The camera in the meshcat scene: its view frustum and the estimated target.

Only for a run with the camera on (``run.perception``; ``docs/perception.md``).
:class:`PerceptionOverlay` draws two nodes into
:class:`~mobile_pointer.views.scene.PointingScene` (their names and looks are
in the scene's table): ``camera_frustum``, a wireframe pyramid from the
pointing frame's origin whose half-angles are the image's, turned by the
camera's mounting; ``target_estimate``, the IK's target at the last
controller tick, shrunk to nothing while the target is lost.
"""

from __future__ import annotations

import math

import numpy as np

from ..perception import CameraModel
from ..robot import Robot
from ..simulation import Run
from ._meshcat import meshcat, mg
from .visuals import material, translation

__all__ = ["ESTIMATE_NODE", "FRUSTUM_NODE", "PerceptionOverlay"]

FRUSTUM_NODE = "mobile_pointer/camera_frustum"
ESTIMATE_NODE = "mobile_pointer/target_estimate"
#: Colours: the frustum yellow, the estimate cyan (no other object has them).
FRUSTUM_COLOR = 0xE6C619
#: The frustum's depth, as a share of the distance to the true target [-].
REACH = 0.3
#: The estimate's scale while the target is lost (meshcat animates no
#: visibility; zero would not invert) [-].
HIDDEN = 1e-6
ESTIMATE_RGBA = (0.1, 0.8, 0.9, 0.4)


def frustum_corners(camera: CameraModel) -> np.ndarray:
    """The pyramid's base corners at depth 1 in the camera frame, shape (4, 3).

    Half-angles: half of ``field_of_view`` across, of
    ``vertical_field_of_view`` down [rad].
    """
    across = math.tan(0.5 * camera.field_of_view)
    down = math.tan(0.5 * camera.vertical_field_of_view)
    return np.array(
        [
            [across, down, 1.0],
            [-across, down, 1.0],
            [-across, -down, 1.0],
            [across, -down, 1.0],
        ]
    )


def frustum_segments(camera: CameraModel) -> np.ndarray:
    """The pyramid's 8 edges as segment end points, shape (16, 3) [-]."""
    corners = frustum_corners(camera)
    apex = np.zeros(3)
    ends = []
    for k in range(4):
        ends += [apex, corners[k], corners[k], corners[(k + 1) % 4]]
    return np.array(ends)


class PerceptionOverlay:
    """The frustum and the estimate of one run with the camera on.

    Args:
        robot: The robot (its pointing frame carries the camera).
        run: A run with ``run.perception`` (the camera's log).
        radius: The true target's sphere radius [m] (the estimate's is
            1.5 times it).
    """

    def __init__(self, robot: Robot, run: Run, radius: float) -> None:
        log = run.perception
        if log is None:
            raise ValueError("a run with the camera on")
        self.robot = robot
        self.camera: CameraModel = log.camera
        self.ticks = np.asarray(log.ticks, dtype=float)
        self.estimates = _held(np.asarray(log.estimates[:, :3], dtype=float))
        self.lost = ~np.all(np.isfinite(log.estimates[:, :3]), axis=1)
        self.lost |= np.asarray(log.estimates[:, 6]) != 0.0
        self.radius = 1.5 * radius

    @classmethod
    def for_run(cls, robot: Robot, run: Run, radius: float) -> PerceptionOverlay | None:
        """The overlay, or None for a run without a camera."""
        return None if run.perception is None else cls(robot, run, radius)

    #: Nodes whose pose carries a scale (the animation gives them a track).
    scaled = frozenset({FRUSTUM_NODE, ESTIMATE_NODE})

    def draw(self, vis: meshcat.Visualizer) -> None:
        """Create the frustum's lines and the estimate's sphere."""
        points = frustum_segments(self.camera).T.astype(np.float32)
        vis[f"{FRUSTUM_NODE}/lines"].set_object(
            mg.LineSegments(
                mg.PointsGeometry(points), mg.LineBasicMaterial(color=FRUSTUM_COLOR)
            )
        )
        vis[ESTIMATE_NODE].set_object(mg.Sphere(self.radius), material(ESTIMATE_RGBA))

    def estimate_at(self, t: float) -> tuple[np.ndarray, bool]:
        """The IK's target at the last tick at or before t [m], and lost."""
        k = int(np.clip(np.searchsorted(self.ticks, t, side="right") - 1, 0, None))
        return self.estimates[k], bool(self.lost[k])

    def poses(
        self, q: np.ndarray, target: np.ndarray, t: float
    ) -> dict[str, np.ndarray]:
        """World poses of the two nodes at configuration q and time t.

        Args:
            q: ``(x, y, heading, pan, tilt)``.
            target: The true target at t [m] (the frustum reaches its distance).
            t: Time [s].
        """
        frames = self.robot.pointing_frames(np.asarray(q, dtype=float)[None, :5])
        origin = frames.origin[0]
        pose = np.eye(4)
        reach = max(REACH * float(np.linalg.norm(target - origin)), 1e-3)
        pose[:3, :3] = self.camera.camera_rotation(frames.rotation[0]) * reach
        pose[:3, 3] = origin
        point, lost = self.estimate_at(t)
        estimate = translation(*point)
        if lost:
            estimate[:3, :3] *= HIDDEN
        return {FRUSTUM_NODE: pose, ESTIMATE_NODE: estimate}


def _held(points: np.ndarray) -> np.ndarray:
    """Rows with a non-finite value replaced by the previous finite row.

    Leading ones by the first finite row (the origin if none).
    """
    out = points.copy()
    finite = np.flatnonzero(np.all(np.isfinite(out), axis=1))
    last = out[finite[0]] if finite.size else np.zeros(3)
    for k, row in enumerate(out):
        if np.all(np.isfinite(row)):
            last = row
        else:
            out[k] = last
    return out
