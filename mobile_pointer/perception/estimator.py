"""The target in the world: a Kalman filter on the camera's detections.

:class:`TargetEstimator` keeps the target's position and velocity (and
acceleration, for the constant-acceleration model) in the world frame, with
the exactly discretised models of :mod:`~mobile_pointer.perception.models`.
A detection is fused at its capture time and the state predicted to the
controller's tick (latency); without detections it coasts on its
prediction, and after ``max_coast`` reports the target lost; the next
detection re-initialises it (:class:`TargetEstimator` says how).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import InvalidInputError
from .checks import nonnegative
from .detection import WorldDetection
from .models import EstimatorModel, process_noise, state_size, transition

__all__ = ["Estimate", "Innovation", "TargetEstimator"]

#: Slack on the coasting time's comparison with ``max_coast`` [s] (time
#: summed from many steps is off by rounding).
COAST_SLACK = 1e-9

#: Steps (F, Q) kept for reuse: the controller's period and a few latencies.
STEP_CACHE = 16


class Estimate(NamedTuple):
    """The target predicted to one instant, in the world frame.

    Attributes:
        position: [m], shape (3,) (nan before the first detection).
        velocity: [m/s], shape (3,).
        acceleration: [m/s²], shape (3,) (zero for the CV model).
        covariance: Of the state at that instant, (6, 6) or (9, 9).
        lost: Whether the target is lost (never seen, or coasted for
            ``max_coast`` or longer).
        coast: Time since the last fused detection [s] (inf if none).
    """

    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    covariance: np.ndarray
    lost: bool
    coast: float


class Innovation(NamedTuple):
    """What one fused detection did.

    Attributes:
        residual: The measurement less its prediction, (3,) [m] (a point)
            or (2,) [m] (across a bearing's ray).
        covariance: The residual's predicted covariance S [m²].
        gain: The Kalman gain K, (state, residual).
        nis: The normalised innovation squared residual · S⁻¹ residual [-]:
            chi-square with ``len(residual)`` degrees of freedom if the
            filter is consistent.
    """

    residual: np.ndarray
    covariance: np.ndarray
    gain: np.ndarray
    nis: float


class TargetEstimator:
    """A Kalman filter of the target in the world.

    * **Time.** The state lives at :attr:`time`; :meth:`predict` moves it
      forward; ``update(..., time=t_capture)`` first predicts to a
      detection's capture time and fuses it there, so a camera's latency is
      a detection fused late at the right instant; :meth:`estimate` then
      predicts, without changing the filter, to the controller's tick.
    * **Measurements.** A detection in the world
      (:meth:`~mobile_pointer.perception.camera.CameraModel.to_world`) is a
      point with its covariance (H = [I 0]). A bearing-only one is the ray
      from the camera's centre: the filter uses the target's offset across
      it, linearised at the predicted range along it (the range is
      observable only through the camera's own manoeuvres: parallax).
    * **Coasting.** Without detections it predicts (its covariance grows);
      once ``max_coast`` [s] has passed since the last fused detection,
      :meth:`estimate` reports ``lost=True`` (the head should hold still).
    * **(Re-)acquisition.** The first detection, and the first after the
      target was lost, initialise the filter: the position from the
      detection (covariance: the detection's plus ``position_std``² I), the
      velocity and acceleration zero (``velocity_std``² I,
      ``acceleration_std``² I); :attr:`reacquisitions` counts the restarts.
      A bearing-only detection cannot initialise it (it has no range): it
      is ignored until :meth:`reset` gives a position.

    Args:
        model: The motion model and initial uncertainty.
        time: The filter's starting time [s].

    Attributes:
        model: As given.
        time: The instant of the state [s].
        state: Position, velocity (, acceleration), shape (6,) or (9,).
        covariance: The state's covariance.
        last_update: When the last detection was fused [s] (nan if none).
        acquisitions: Initialisations from a detection (the first and each
            re-acquisition).
    """

    def __init__(self, model: EstimatorModel, time: float = 0.0) -> None:
        self.model = model
        self.time = float(time)
        n = state_size(model.kind)
        self.state = np.full(n, np.nan)
        self.covariance = np.full((n, n), np.nan)
        self.last_update = float("nan")
        self.acquisitions = 0
        self._steps: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    @property
    def reacquisitions(self) -> int:
        """Initialisations after the first: each after the target was lost."""
        return max(self.acquisitions - 1, 0)

    def _step(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        if dt not in self._steps:
            if len(self._steps) >= STEP_CACHE:
                self._steps.clear()
            kind, q = self.model.kind, self.model.acceleration_noise
            self._steps[dt] = (transition(kind, dt), process_noise(kind, dt, q))
        return self._steps[dt]

    def coast(self, t: float) -> float:
        """The time from the last fused detection to ``t`` [s] (inf if none)."""
        return float("inf") if np.isnan(self.last_update) else t - self.last_update

    def lost(self, t: float) -> bool:
        """Whether at ``t`` the target is lost (never seen, or coasted too long)."""
        return self.coast(t) >= self.model.max_coast - COAST_SLACK

    def predict(self, dt: float) -> None:
        """Move the state forward by ``dt`` [s] >= 0.

        Raises:
            InvalidInputError: If ``dt`` is negative or not finite.
        """
        dt = nonnegative("dt", dt, "s")
        if dt > 0.0:
            transition_matrix, noise = self._step(dt)
            self.state = transition_matrix @ self.state
            p = transition_matrix @ self.covariance @ transition_matrix.T + noise
            self.covariance = 0.5 * (p + p.T)
        self.time += dt

    def estimate(self, t: float) -> Estimate:
        """The target predicted to ``t`` [s] >= :attr:`time` (the filter is kept).

        Raises:
            InvalidInputError: If ``t`` is before the filter's time.
        """
        dt = nonnegative("t - time", t - self.time, "s")
        state, covariance = self.state, self.covariance
        if dt > 0.0:
            transition_matrix, noise = self._step(dt)
            state = transition_matrix @ state
            covariance = transition_matrix @ covariance @ transition_matrix.T + noise
        acceleration = state[6:9] if len(state) == 9 else np.zeros(3)
        return Estimate(
            state[:3].copy(),
            state[3:6].copy(),
            acceleration.copy(),
            covariance,
            self.lost(t),
            self.coast(t),
        )

    def reset(self, position: np.ndarray, covariance: np.ndarray) -> None:
        """Initialise the filter at :attr:`time`: the target at ``position``.

        Args:
            position: [m], shape (3,).
            covariance: Its covariance [m²], (3, 3); ``position_std``² I is
                added, and the velocity (, acceleration) start at zero with
                ``velocity_std``² I (``acceleration_std``² I).
        """
        position = _finite("position", position, (3,))
        covariance = _finite("covariance", covariance, (3, 3))
        m = self.model
        n = len(self.state)
        self.state = np.zeros(n)
        self.state[:3] = position
        variances = [m.velocity_std**2, m.acceleration_std**2][: n // 3 - 1]
        self.covariance = np.diag(np.repeat([0.0, *variances], 3))
        self.covariance[:3, :3] = covariance + m.position_std**2 * np.eye(3)
        self.last_update = self.time
        self.acquisitions += 1

    def fuse(self, detection: WorldDetection, time: float) -> Innovation | None:
        """:meth:`update` with a detection from ``CameraModel.to_world``.

        Args:
            detection: The detection in the world.
            time: Its capture time [s] >= :attr:`time`.
        """
        origin = detection.origin if detection.bearing_only else None
        return self.update(
            detection.point, detection.covariance, time=time, ray_origin=origin
        )

    def update(
        self,
        point: np.ndarray,
        covariance: np.ndarray,
        *,
        time: float | None = None,
        ray_origin: np.ndarray | None = None,
    ) -> Innovation | None:
        """Fuse one detection in the world.

        Args:
            point: The detected target [m], (3,); with ``ray_origin``, a
                point of the ray at unit range from it.
            covariance: Its covariance in the world, (3, 3) [m²; rad² with
                ``ray_origin``, that of the unit-range point].
            time: The capture time [s]: the filter first predicts to it
                (default: fuse at :attr:`time`).
            ray_origin: The camera's centre for a bearing-only detection.

        Returns:
            The innovation, or None if the detection initialised the filter
            (or was a bearing it could not use: not tracking, or the target
            predicted behind the camera).

        Raises:
            InvalidInputError: If ``time`` is before :attr:`time`.
        """
        if time is not None:
            self.predict(time - self.time)
        point = _finite("point", point, (3,))
        covariance = _finite("covariance", covariance, (3, 3))
        if self.lost(self.time):
            if ray_origin is None:
                self.reset(point, covariance)
            return None
        if ray_origin is None:
            rows = np.eye(3, len(self.state))
            return self._fuse(rows, point - self.state[:3], covariance)
        origin = np.asarray(ray_origin, dtype=float)
        ray = (point - origin) / np.linalg.norm(point - origin)
        rng = float(ray @ (self.state[:3] - origin))  # the predicted range
        if not rng > 0.0:
            return None
        across = _across(ray)
        rows = across.T @ np.eye(3, len(self.state))
        noise = rng**2 * across.T @ covariance @ across
        return self._fuse(rows, across.T @ (origin - self.state[:3]), noise)

    def _fuse(
        self, rows: np.ndarray, residual: np.ndarray, noise: np.ndarray
    ) -> Innovation:
        p = self.covariance
        s = rows @ p @ rows.T + noise
        s = 0.5 * (s + s.T)
        gain = np.linalg.solve(s, rows @ p).T
        nis = float(residual @ np.linalg.solve(s, residual))
        self.state = self.state + gain @ residual
        keep = np.eye(len(self.state)) - gain @ rows
        p = keep @ p @ keep.T + gain @ noise @ gain.T  # Joseph form
        self.covariance = 0.5 * (p + p.T)
        self.last_update = self.time
        return Innovation(residual, s, gain, nis)


def _across(ray: np.ndarray) -> np.ndarray:
    """Two unit vectors perpendicular to the unit ``ray`` and each other, (3, 2)."""
    helper = np.eye(3)[int(np.argmin(np.abs(ray)))]
    first = np.cross(ray, helper)
    first /= np.linalg.norm(first)
    return np.column_stack([first, np.cross(ray, first)])


def _finite(name: str, value: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != shape or not np.all(np.isfinite(array)):
        raise InvalidInputError(name, value, f"finite numbers of shape {shape}")
    return array
