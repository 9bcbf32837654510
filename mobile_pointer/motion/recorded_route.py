"""A platform route from recorded odometry (t, x, y, heading), smoothed.

Each column is smoothed by scipy's ``make_smoothing_spline`` (a cubic
smoothing spline, its weight chosen by generalised cross-validation), so the
trajectory is C^2. The platform then drives along the smoothed heading at
the smoothed velocity's component along it; the component across it is the
record's side slip, which is measured, reported and refused above a bound.
After the last record speed and yaw rate stay constant. See
``docs/derivations.md``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import InvalidInputError, require_positive
from .drives import PathPoint
from .formulas import constant_rates, recorded_path
from .piecewise import PiecewiseCubic
from .tables import read_table

__all__ = [
    "MAX_SIDE_SLIP",
    "MAX_SMOOTHED_RECORDS",
    "MIN_SMOOTHED_RECORDS",
    "RecordedDrive",
    "thinned",
]

#: Default bound on the record's side slip [m/s]: a wheel that slides more
#: than this is not following the differential-drive model.
MAX_SIDE_SLIP = 0.05
#: Most records smoothed. A longer record is thinned to this many, evenly
#: spaced, first and last kept: the smoothing spline's weight is chosen by
#: generalised cross-validation at about 1 ms per record, so this bounds a
#: build near 10 s, and 2000 records still resolve an hour of driving every
#: 1.8 s (a minute of 100 Hz odometry every 30 ms).
MAX_SMOOTHED_RECORDS = 2000
#: Fewest records smoothed: ``make_smoothing_spline`` needs five points.
MIN_SMOOTHED_RECORDS = 5
#: Most nodes of the platform's position table along a record (the nodes are
#: 0.02 s apart up to 400 s of record, farther apart beyond): an hour's
#: record builds in seconds, and the smoothed record varies slowly between.
MAX_NODES = 20_000
_COLUMNS = ("t", "x", "y", "heading")


class RecordedDrive:
    """Drive along a recorded, smoothed odometry track.

    Args:
        path: CSV file with the columns ``t, x, y, heading`` [s, m, m, rad],
            at least 4 rows, times strictly increasing.
        max_side_slip: Largest side slip accepted [m/s].

    Attributes:
        node_spacing: Time between the platform's position nodes [s].
        records: How many records the file holds (at most
            ``MAX_SMOOTHED_RECORDS`` of them, evenly spaced, are smoothed).
        start_pose: ``(x, y, heading)`` of the smoothed track at t = 0 (the
            first record's time is t = 0).
        side_slip: Largest side slip of the smoothed record [m/s].
        side_slip_time: When it occurs [s].
        end_time: Time of the last record [s].

    Raises:
        InvalidInputError: Naming the file, the row and the column of a bad
            value, or the side slip above the bound.
    """

    def __init__(self, path: str | Path, max_side_slip: float = MAX_SIDE_SLIP) -> None:
        from scipy.interpolate import CubicHermiteSpline, make_smoothing_spline

        bound = require_positive("max_side_slip", max_side_slip, "a speed")
        table = read_table(path, _COLUMNS, min_rows=MIN_SMOOTHED_RECORDS)
        kept = thinned(len(table["t"]), MAX_SMOOTHED_RECORDS)
        t = (np.array(table["t"]) - table["t"][0])[kept]
        heading = np.unwrap(table["heading"])[kept]
        self.records = len(table["t"])
        self._track = [
            PiecewiseCubic(make_smoothing_spline(t, np.asarray(v)))
            for v in (
                np.asarray(table["x"])[kept],
                np.asarray(table["y"])[kept],
                heading,
            )
        ]
        self.end_time = float(t[-1])
        self.knot_times = [float(v) for v in t]
        self.node_spacing = max(0.02, self.end_time / MAX_NODES)
        # Side slip and path length on a grid four times finer than the record.
        grid = np.linspace(0.0, self.end_time, 4 * len(t) - 3)
        slip, speed = [], []
        for time in grid:
            forward, lateral = self._velocity(float(time))
            slip.append(abs(lateral))
            speed.append(forward)
        k = int(np.argmax(slip))
        self.side_slip = float(slip[k])
        self.side_slip_time = float(grid[k])
        if self.side_slip > bound:
            row = int(np.searchsorted(t, self.side_slip_time)) + 2
            raise InvalidInputError(
                str(path),
                f"{self.side_slip:.3g} m/s side slip",
                f"a record that slides at most {bound:g} m/s sideways",
                f"near row {row} (t = {self.side_slip_time:.3g} s), the heading "
                "column disagrees with the direction of motion",
            )
        distance = np.concatenate(
            [[0.0], np.cumsum(0.5 * np.diff(grid) * (np.add(speed[1:], speed[:-1])))]
        )
        self._distance = PiecewiseCubic(CubicHermiteSpline(grid, distance, speed))
        (x0, y0, h0), _, _ = self._evaluate(0.0)
        self.start_pose = (x0, y0, h0)
        self._heading0 = h0
        self._end = self._point(self.end_time)

    @property
    def track(self) -> tuple[PiecewiseCubic, PiecewiseCubic, PiecewiseCubic]:
        """The smoothed x(t), y(t) and unwrapped heading(t)."""
        x, y, heading = self._track
        return x, y, heading

    @property
    def distance(self) -> PiecewiseCubic:
        """Path length driven s(t) along the record [m]."""
        return self._distance

    @property
    def end_point(self) -> PathPoint:
        """The path coordinates at the last record (constant speeds after)."""
        return self._end

    def _evaluate(self, t: float) -> tuple[list[float], list[float], list[float]]:
        values, firsts, seconds = [], [], []
        for spline in self._track:
            (v,), (d,), (dd,) = spline.evaluate(t)
            values.append(v)
            firsts.append(d)
            seconds.append(dd)
        return values, firsts, seconds

    def _velocity(self, t: float) -> tuple[float, float]:
        (_, _, heading), (vx, vy, _), _ = self._evaluate(t)
        c, s = math.cos(heading), math.sin(heading)
        return vx * c + vy * s, -vx * s + vy * c

    def _point(self, t: float) -> PathPoint:
        (_, _, heading), (vx, vy, yaw_rate), (ax, ay, yaw_acc) = self._evaluate(t)
        (distance,), _, _ = self._distance.evaluate(t)
        return recorded_path(
            distance, heading, self._heading0, (vx, vy), (ax, ay), yaw_rate, yaw_acc
        )

    def path(self, t: float) -> PathPoint:
        """Path coordinates of the smoothed record; constant speeds after it."""
        if t <= self.end_time:
            return self._point(t)
        s, turned, speed, yaw_rate, _, _ = self._end
        return constant_rates(s, turned, speed, yaw_rate, t - self.end_time)


def thinned(count: int, most: int) -> np.ndarray:
    """Indices of at most ``most`` of ``count`` records, evenly spaced, ends kept."""
    if count <= most:
        return np.arange(count)
    return np.unique(np.round(np.linspace(0.0, count - 1.0, most)).astype(int))
