"""The piecewise dense output of a run split at its joint stops' events.

Each segment is one ``solve_ivp`` solution with the plant's mode (which
joints are held at a stop) fixed over it (:mod:`.hybrid`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..values import Joints

__all__ = ["Segments", "held_time"]


class Segments:
    """The piecewise dense output: each segment's solution and held joints."""

    def __init__(self) -> None:
        self.starts: list[float] = []
        self.solutions: list[Any] = []
        self.modes: list[dict[int, float]] = []

    def append(self, start: float, solution: Any, mode: dict[int, float]) -> None:
        """Add the segment from ``start`` [s] on (after the last)."""
        self.starts.append(start)
        self.solutions.append(solution)
        self.modes.append(dict(mode))

    def index(self, t: float | np.ndarray) -> Any:
        """The segment (or segments) holding time(s) t: the last started."""
        k = np.searchsorted(self.starts, t, side="right") - 1
        return np.clip(k, 0, len(self.starts) - 1)

    def mode_at(self, t: float) -> dict[int, float]:
        """The joints held at time t [s] (joint -> side of its stop)."""
        return self.modes[int(self.index(t))]

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """States at one time (shape (4,)) or many (shape (4, n))."""
        if len(self.solutions) == 1:  # no event: the solver's output as it is
            return self.solutions[0](t)
        if np.ndim(t) == 0:
            return self.solutions[int(self.index(t))](t)
        times = np.asarray(t, dtype=float)
        which = self.index(times)
        out = np.empty((4, times.size))
        for k in np.unique(which):
            mask = which == k
            out[:, mask] = self.solutions[k](times[mask])
        return out

    def at_stop(self, times: np.ndarray) -> np.ndarray:
        """1.0 where a joint is held at a stop, else 0.0: shape (n, 2)."""
        which = self.index(times)
        held = np.array([[j in mode for j in (0, 1)] for mode in self.modes])
        return held[which].astype(float)

    def time_at_stop(self, end: float) -> Joints[float]:
        """How long each joint was held up to ``end`` [s]."""
        held = [(0 in mode, 1 in mode) for mode in self.modes]
        return held_time(self.starts, held, end)


def held_time(
    starts: Sequence[float], held: Sequence[tuple[bool, bool]], end: float
) -> Joints[float]:
    """How long each joint was held up to ``end`` [s].

    Args:
        starts: Each segment's start [s], in order.
        held: Each segment's ``(pan held, tilt held)``.
        end: The run's end [s].
    """
    bounds = [*starts[1:], end]
    total = [0.0, 0.0]
    for start, stop, mode in zip(starts, bounds, held, strict=True):
        for j in (0, 1):
            if mode[j]:
                total[j] += max(0.0, min(stop, end) - start)
    return Joints(total[0], total[1])
