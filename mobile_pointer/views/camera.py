"""The recording's camera: it follows the robot, with the target in view.

meshcat 0.3.2's camera is a ``PerspectiveCamera(75, ...)`` (75 degrees of
vertical field of view) whose orbit controls always look at the viewer's
origin. Per frame, :func:`follow` picks the point looked at (between the
robot and the target) and the camera's place (behind the robot, off to one
side of the line to the target, above it) so that the robot's base, its head
and the target fit in the middle :data:`MARGIN` of an image of aspect
:data:`ASPECT` or wider, with the robot as large as that allows and the
camera at least :data:`CLOSEST` robot heights from the point looked at. The
scene shifts the world to put that point at the viewer's origin and moves
the camera with it; as the world slides under meshcat's fixed grid, the scene
hides that grid and draws its own (:func:`ground_grid`) on the ground.
"""

from __future__ import annotations

import numpy as np

from ._meshcat import mg

__all__ = [
    "ASPECT",
    "MARGIN",
    "VERTICAL_FOV",
    "follow",
    "ground_grid",
    "three_position",
]

#: meshcat's camera: vertical field of view [deg].
VERTICAL_FOV = 75.0
#: The narrowest page framed (width / height).
ASPECT = 4.0 / 3.0
#: Part of the half-image the framed points stay in.
MARGIN = 0.75
#: Least distance from the camera to the point it looks at [robot heights].
CLOSEST = 2.5
#: The camera's angle off the line from the target through the robot [rad].
SIDE = np.radians(35.0)
_ELEVATIONS = np.radians([12.0, 20.0, 30.0, 40.0])
_SHARES = np.linspace(0.0, 0.6, 13)
_UP = np.array([0.0, 0.0, 1.0])


def follow(
    base: np.ndarray, head: np.ndarray, target: np.ndarray, smooth: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """The point looked at and the camera's place, per sample.

    Args:
        base: The robot's base link origin per sample, shape (T, 3) [m].
        head: The robot's head (tilt link) origin per sample, shape (T, 3).
        target: The target per sample, shape (T, 3) [m].
        smooth: Samples of the moving average that steadies the camera.

    Returns:
        The point looked at and the camera's position, each (T, 3) [m].
    """
    base, head, target = (
        np.atleast_2d(np.asarray(a, dtype=float)) for a in (base, head, target)
    )
    centres, eyes = np.empty_like(base), np.empty_like(base)
    away = np.array([-1.0, 0.0])
    for k in range(len(base)):
        middle = 0.5 * (base[k] + head[k])
        ahead = target[k, :2] - middle[:2]
        if np.linalg.norm(ahead) > 1e-6:
            away = -ahead / np.linalg.norm(ahead)
        centres[k], eyes[k] = _frame(base[k], head[k], target[k], middle, away)
    return _average(centres, smooth), _average(eyes, smooth)


def _frame(
    base: np.ndarray,
    head: np.ndarray,
    target: np.ndarray,
    middle: np.ndarray,
    away: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The best (point looked at, camera position) of one sample."""
    height = max(float(np.linalg.norm(head - base)), 0.5)
    cos, sin = np.cos(SIDE), np.sin(SIDE)
    back = np.array([cos * away[0] - sin * away[1], sin * away[0] + cos * away[1]])
    tan_v = np.tan(np.radians(VERTICAL_FOV) / 2.0) * MARGIN
    points = np.array([base, head, target])
    best: tuple[float, np.ndarray, np.ndarray] | None = None
    for elevation in _ELEVATIONS:
        offset = np.array([*(np.cos(elevation) * back), np.sin(elevation)])
        forward = -offset
        right = np.cross(forward, _UP)
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        for share in _SHARES:
            centre = middle + share * (target - middle)
            rel = points - centre
            x, y, ahead = rel @ right, rel @ up, rel @ forward
            # depth of point i is ahead_i + distance; it must see |x| and |y|.
            need = np.maximum(np.abs(x) / (tan_v * ASPECT), np.abs(y) / tan_v)
            distance = max(
                float(np.max(np.maximum(need, 0.05) - ahead)), CLOSEST * height
            )
            depth = ahead + distance
            size = abs(y[1] / depth[1] - y[0] / depth[0])  # the robot's height
            if best is None or size > best[0]:
                best = (size, centre, centre + distance * offset)
    assert best is not None
    return best[1], best[2]


def _average(values: np.ndarray, window: int) -> np.ndarray:
    """Centred moving average over ``window`` samples (fewer at the ends)."""
    if window <= 1 or len(values) < 3:
        return values
    half = window // 2
    sums = np.vstack([np.zeros(values.shape[1]), np.cumsum(values, axis=0)])
    index = np.arange(len(values))
    low, high = np.maximum(index - half, 0), np.minimum(index + half + 1, len(values))
    return (sums[high] - sums[low]) / (high - low)[:, None]


def three_position(eye: np.ndarray, centre: np.ndarray) -> list[float]:
    """The camera's ``position`` property, relative to the point looked at.

    meshcat's camera sits in a y-up frame.
    """
    x, y, z = (float(v) for v in np.asarray(eye) - np.asarray(centre))
    return [x, z, -y]


def ground_grid(points_xy: np.ndarray) -> mg.LineSegments:
    """Grey lines on the ground around ``points_xy`` (N, 2) [m].

    At a round spacing: about 10 to 100 cells across the largest extent.
    """
    low, high = points_xy.min(axis=0), points_xy.max(axis=0)
    extent = max(float(np.max(high - low)), 1.0)
    step = 10.0 ** np.floor(np.log10(extent / 10.0)) if extent > 10.0 else 1.0
    low = np.floor(low / step - 2.0) * step
    high = np.ceil(high / step + 2.0) * step
    segments = []
    for x in np.arange(low[0], high[0] + 0.5 * step, step):
        segments += [(x, low[1], 0.0), (x, high[1], 0.0)]
    for y in np.arange(low[1], high[1] + 0.5 * step, step):
        segments += [(low[0], y, 0.0), (high[0], y, 0.0)]
    return mg.LineSegments(
        mg.PointsGeometry(np.array(segments, dtype=np.float32).T),
        mg.LineBasicMaterial(color=0x9A9AB0),
    )
