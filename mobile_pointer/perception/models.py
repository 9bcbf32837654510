"""The target's motion models, discretised exactly, and the estimator's settings.

The state is ``(position, velocity)`` [m, m/s] for the constant-velocity
model and ``(position, velocity, acceleration)`` [m, m/s, m/s²] for the
constant-acceleration one, each a 3-vector in the world frame, stacked by
derivative (index ``3 i + axis``). The process noise is white acceleration of
spectral density q [m²/s³] (CV) or white jerk of density q [m²/s⁵] (CA);
over a step dt, F = exp(A dt) and Q its exact (Van Loan) integral, in closed
form (:func:`process_noise`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from .checks import nonnegative, positive

__all__ = ["KINDS", "EstimatorModel", "process_noise", "state_size", "transition"]

#: The motion models an estimator may assume.
KINDS: tuple[str, ...] = ("constant_velocity", "constant_acceleration")


def _order(kind: str) -> int:
    if kind not in KINDS:
        raise InvalidInputError("kind", kind, f"one of {list(KINDS)}")
    return 2 if kind == "constant_velocity" else 3


def state_size(kind: str) -> int:
    """The length of the state of model ``kind``: 6 (CV) or 9 (CA)."""
    return 3 * _order(kind)


def transition(kind: str, dt: float) -> np.ndarray:
    """The state transition F over ``dt`` [s], shape (6, 6) or (9, 9)."""
    order = _order(kind)
    axis = np.eye(order)
    for k in range(1, order):  # dt^k / k! on the k-th superdiagonal
        axis += np.diag(np.full(order - k, dt**k / np.prod(np.arange(1, k + 1))), k)
    return np.kron(axis, np.eye(3))


def process_noise(kind: str, dt: float, q: float) -> np.ndarray:
    """The process noise Q over ``dt`` [s], shape (6, 6) or (9, 9).

    Per axis (Bar-Shalom, Li & Kirubarajan, *Estimation with Applications
    to Tracking and Navigation*, §6.2-6.3): CV, Q = q [[dt³/3, dt²/2],
    [dt²/2, dt]]; CA, Q = q [[dt⁵/20, dt⁴/8, dt³/6], [dt⁴/8, dt³/3, dt²/2],
    [dt³/6, dt²/2, dt]]. F (:func:`transition`) has dt^k/k! on its k-th
    superdiagonal.

    Args:
        kind: The model.
        dt: The step [s].
        q: The white noise's spectral density (acceleration [m²/s³] for
            CV, jerk [m²/s⁵] for CA).
    """
    if _order(kind) == 2:
        axis = np.array([[dt**3 / 3.0, dt**2 / 2.0], [dt**2 / 2.0, dt]])
    else:
        axis = np.array(
            [
                [dt**5 / 20.0, dt**4 / 8.0, dt**3 / 6.0],
                [dt**4 / 8.0, dt**3 / 3.0, dt**2 / 2.0],
                [dt**3 / 6.0, dt**2 / 2.0, dt],
            ]
        )
    return np.kron(q * axis, np.eye(3))


@dataclass(frozen=True)
class EstimatorModel:
    """How the target is assumed to move, and how little is known at first.

    Attributes:
        kind: ``"constant_velocity"`` or ``"constant_acceleration"``.
        acceleration_noise: The process noise q, >= 0: the spectral density
            of the white acceleration [m²/s³] (CV) or of the white jerk
            [m²/s⁵] (CA).
        position_std: Added to the first detection's position σ [m], >= 0.
        velocity_std: The initial velocity's σ per axis [m/s], >= 0.
        acceleration_std: The initial acceleration's σ per axis [m/s²], >= 0
            (CA only).
        max_coast: Prediction without detections before the target is lost
            [s], > 0.

    Raises:
        InvalidInputError: Naming the first setting out of its range.
    """

    kind: str = "constant_velocity"
    acceleration_noise: float = 1.0
    position_std: float = 0.0
    velocity_std: float = 1.0
    acceleration_std: float = 1.0
    max_coast: float = 0.5

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InvalidInputError("kind", self.kind, f"one of {list(KINDS)}")
        unit = "m²/s³" if self.kind == "constant_velocity" else "m²/s⁵"
        values = {
            "acceleration_noise": nonnegative(
                "acceleration_noise", self.acceleration_noise, unit
            ),
            "position_std": nonnegative("position_std", self.position_std, "m"),
            "velocity_std": nonnegative("velocity_std", self.velocity_std, "m/s"),
            "acceleration_std": nonnegative(
                "acceleration_std", self.acceleration_std, "m/s²"
            ),
            "max_coast": positive("max_coast", self.max_coast, "s"),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)
