"""The perception columns of a run's rows (camera on), from its log and state.

The frames and the estimates are logged at the ticks
(:class:`~mobile_pointer.simulation.perceived.PerceptionLog`); each output
row takes the last frame and the last tick at or before it, and the pixel
error is computed at the row from the true state.
"""

from __future__ import annotations

import numpy as np

from ..robot import CONFIGURATION_NAMES, Robot
from .perceived import PerceptionLog

__all__ = ["PERCEPTION_COLUMNS", "perception_columns"]

#: CSV columns added when the camera is on (``docs/perception.md``).
PERCEPTION_COLUMNS: tuple[str, ...] = (
    "u",
    "v",
    "detected",
    "target_est_x",
    "target_est_y",
    "target_est_z",
    "target_est_vx",
    "target_est_vy",
    "target_est_vz",
    "target_lost",
    "pixel_error",
    "in_view",
)


def perception_columns(
    log: PerceptionLog, robot: Robot, columns: dict[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """The ``PERCEPTION_COLUMNS`` (and ``in_view``) at the output rows.

    ``u``, ``v``, ``detected``: the last frame captured at or before the
    row (u, v nan without a detection); the estimate and ``target_lost``:
    the last tick's; ``pixel_error``: the true target's projection from the
    image centre through the true camera pose at the row [px] (nan behind
    the camera); ``in_view``: 1.0 if it projects inside the image.

    Args:
        log: The run's perception.
        robot: The robot.
        columns: The run's columns (``t``, the configuration, the target).
    """
    t = columns["t"]
    frame = np.clip(np.searchsorted(log.frames[:, 0], t, side="right") - 1, 0, None)
    tick = np.clip(np.searchsorted(log.ticks, t, side="right") - 1, 0, None)
    out = {
        "u": log.frames[frame, 1],
        "v": log.frames[frame, 2],
        "detected": log.frames[frame, 3],
    }
    estimates = log.estimates[tick]
    for k, name in enumerate(("x", "y", "z", "vx", "vy", "vz")):
        out[f"target_est_{name}"] = estimates[:, k]
    out["target_lost"] = estimates[:, 6]
    configurations = np.column_stack([columns[k] for k in CONFIGURATION_NAMES])
    frames = robot.pointing_frames(configurations)
    target = np.column_stack([columns[f"target_{a}"] for a in "xyz"])
    camera = log.camera
    in_camera = camera.to_camera(frames.origin, frames.rotation, target)
    u, v = camera.project(in_camera)
    cx, cy = camera.principal_point
    out["pixel_error"] = np.hypot(u - cx, v - cy)
    out["in_view"] = camera.in_view(in_camera).astype(float)
    return out
