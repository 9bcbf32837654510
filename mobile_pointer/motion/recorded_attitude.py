"""A base attitude from a log (t, roll, pitch, heave), smoothed like a route.

An IMU-style record of the base's roll, pitch and heave is read strictly
(``tables.read_table``: a bad value is refused naming the file, the row and
the column) and each column is smoothed as ``recorded_route`` smooths
odometry, with the same thinning bound. See ``docs/motion.md``, "Base
attitude".
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InvalidInputError
from .attitude import (
    DEFAULT_KEY,
    LEVEL,
    MAX_TILT,
    AttitudeState,
    checked_height,
    require_time,
)
from .piecewise import PiecewiseCubic
from .recorded_route import MAX_SMOOTHED_RECORDS, MIN_SMOOTHED_RECORDS, thinned
from .tables import read_table

__all__ = ["ATTITUDE_COLUMNS", "RecordedAttitude"]

#: Header of an attitude log: time [s], roll [rad], pitch [rad], heave [m].
ATTITUDE_COLUMNS = ("t", "roll", "pitch", "heave")
_CHANNELS = ("roll", "pitch", "heave")


class RecordedAttitude:
    """Roll, pitch and heave from a log, each column smoothed.

    The columns are smoothed as a recorded route's are (``RecordedDrive``):
    scipy's ``make_smoothing_spline``, its weight chosen by generalised
    cross-validation, so the attitude is C^2 over the record; a record
    longer than ``MAX_SMOOTHED_RECORDS`` is thinned to that many, evenly
    spaced, ends kept. Times count from the first record. After the last
    record the attitude holds its last smoothed value with zero rates and
    accelerations (so the rates jump to zero there).

    Args:
        path: CSV file with the header ``t,roll,pitch,heave`` [s, rad, rad,
            m], at least ``MIN_SMOOTHED_RECORDS`` rows, times strictly increasing,
            ``|roll|`` and ``|pitch|`` below ``MAX_TILT``.
        centre_height: Height of the rotation centre above the level base
            origin [m].
        key: Scenario key ``centre_height`` is reported under.

    Attributes:
        records: How many records the file holds.
        end_time: Time of the last record, from the first [s].
        knot_times: Times of the smoothed records [s].

    Raises:
        InvalidInputError: Naming the file, the row and the column of a bad
            value (the record and its time for a tilt beyond the bound), or
            the key of a bad ``centre_height``.
    """

    def __init__(
        self, path: str | Path, centre_height: float = 0.0, *, key: str = DEFAULT_KEY
    ) -> None:
        from scipy.interpolate import make_smoothing_spline

        self.centre_height = checked_height(key, centre_height)
        table = read_table(path, ATTITUDE_COLUMNS, min_rows=MIN_SMOOTHED_RECORDS)
        for column in ("roll", "pitch"):
            _check_tilt(str(path), table["t"], table[column], column)
        kept = thinned(len(table["t"]), MAX_SMOOTHED_RECORDS)
        t = (np.array(table["t"]) - table["t"][0])[kept]
        self.records = len(table["t"])
        self.end_time = float(t[-1])
        self.knot_times = [float(v) for v in t]
        self._channels = [
            PiecewiseCubic(make_smoothing_spline(t, np.asarray(table[c])[kept]))
            for c in _CHANNELS
        ]
        roll, pitch, heave = (c.evaluate(self.end_time)[0][0] for c in self._channels)
        self._end = LEVEL._replace(roll=roll, pitch=pitch, heave=heave)

    @property
    def channels(self) -> tuple[PiecewiseCubic, PiecewiseCubic, PiecewiseCubic]:
        """The smoothed roll(t), pitch(t) and heave(t)."""
        roll, pitch, heave = self._channels
        return roll, pitch, heave

    def at(self, t: float) -> AttitudeState:
        """The smoothed log at time t >= 0 [s]; its last value, at rest, after."""
        require_time(t)
        if t > self.end_time:
            return self._end
        roll, pitch, heave = (
            tuple(v for (v,) in channel.evaluate(t)) for channel in self._channels
        )
        return AttitudeState.of_channels(roll, pitch, heave)


def _check_tilt(
    name: str, times: list[float], values: list[float], column: str
) -> None:
    """Refuse the first record whose ``|value|`` reaches ``MAX_TILT``."""
    for k, value in enumerate(values):
        if not abs(value) < MAX_TILT:
            raise InvalidInputError(
                name,
                value,
                f"|{column}| below pi/2 = {MAX_TILT:.6g} rad in every record",
                f"record {k + 1} (t = {times[k]:.17g} s), column {column!r}",
            )
