"""The perception metrics of a run with the camera on (``summary.json``).

From the run's rows (``PERCEPTION_COLUMNS``) and its perception log: how far
the true target's image wanders from the image centre, how long it stays in
the image, how long the estimator had lost it, and how good the estimate is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..simulation import Run

__all__ = ["PerceptionSummary", "summarize_perception"]


@dataclass(frozen=True)
class PerceptionSummary:
    """The ``perception`` entry of a run in ``summary.json`` (camera on).

    Attributes:
        pixel_error_rms_after_tf: RMS distance of the true target's
            projection from the image centre, rows from t_f on [px] (None:
            no row with the target in front of the camera).
        pixel_error_max_after_tf: Its largest value [px] (None likewise).
        in_view_fraction: Share of all rows with the true target inside the
            image [-].
        lost_time: Ticks at which the estimator had lost the target, times
            the tick [s] (0 for the oracle).
        reacquisitions: Restarts of the estimator after a loss.
        detections: Frames with a detection, of ``frames``.
        frames: Frames captured.
        position_error_rms: RMS of |estimate - truth| over the rows with an
            estimate (not lost) [m] (None: no such row).
        velocity_error_rms: The same for the velocity [m/s].
    """

    pixel_error_rms_after_tf: float | None
    pixel_error_max_after_tf: float | None
    in_view_fraction: float
    lost_time: float
    reacquisitions: int
    detections: int
    frames: int
    position_error_rms: float | None
    velocity_error_rms: float | None


def _rms(values: np.ndarray) -> float | None:
    return float(np.sqrt(np.mean(values * values))) if values.size else None


def summarize_perception(run: Run) -> PerceptionSummary | None:
    """The perception metrics, or None without a camera (or a scenario)."""
    log = run.perception
    if log is None or run.scenario is None:
        return None
    c = run.columns
    target = run.scenario.target_trajectory()
    velocity = np.array([target.at(float(t))[3:6] for t in c["t"]]).reshape(-1, 3)
    after = c["t"] >= run.horizon
    pixel = c["pixel_error"][after]
    pixel = pixel[np.isfinite(pixel)]
    tracked = c["target_lost"] == 0.0
    truth = np.column_stack([c[f"target_{a}"] for a in "xyz"])
    position = np.column_stack([c[f"target_est_{a}"] for a in "xyz"])
    rate = np.column_stack([c[f"target_est_v{a}"] for a in "xyz"])
    return PerceptionSummary(
        pixel_error_rms_after_tf=_rms(pixel),
        pixel_error_max_after_tf=float(np.max(pixel)) if pixel.size else None,
        in_view_fraction=float(np.mean(c["in_view"])),
        lost_time=float(np.count_nonzero(log.estimates[:, 6]) * log.period),
        reacquisitions=log.reacquisitions,
        detections=int(np.count_nonzero(log.frames[:, 3])),
        frames=len(log.frames),
        position_error_rms=_rms(np.linalg.norm(position - truth, axis=1)[tracked]),
        velocity_error_rms=_rms(np.linalg.norm(rate - velocity, axis=1)[tracked]),
    )
