"""The waypoint target is what docs/motion.md says: at rest at its ends, with
the spline's (non-zero) acceleration there, held still outside; a time out of
order names its row's time column."""

from __future__ import annotations

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.motion import WaypointTarget

TIMES = [0.0, 1.0, 2.5]
POINTS = [[0.0, 0.0, 1.0], [2.0, 1.0, 1.5], [3.0, 3.0, 1.0]]


def _finite_difference_acceleration(target, t, h=1e-4):
    x = [np.array(target.at(s)[:3]) for s in (t - h, t, t + h)]
    return (x[0] - 2 * x[1] + x[2]) / h**2


def test_at_rest_at_the_ends_with_the_splines_acceleration():
    target = WaypointTarget(TIMES, POINTS)
    for end, inside in ((TIMES[0], 1e-3), (TIMES[-1], -1e-3)):
        state = target.at(end + inside)
        velocity = np.array(state[3:6])
        assert np.linalg.norm(velocity) < 0.02  # [m/s] near rest near the end
        # Inside, the acceleration (by finite differences) is the spline's ...
        inner = _finite_difference_acceleration(target, end + 10 * inside)
        assert np.linalg.norm(inner) > 0.5  # [m/s^2]
        # ... and outside the target stands still: the acceleration jumps.
        outer = _finite_difference_acceleration(target, end - 10 * inside)
        np.testing.assert_allclose(outer, 0.0, atol=1e-6)


def test_a_time_out_of_order_names_the_rows_time():
    rows = [[0.0, 1, 1, 1], [2.0, 2, 2, 2], [1.0, 3, 3, 3]]
    with pytest.raises(
        mp.ScenarioError, match=r"target\.waypoints\[2\]\[0\] = 1\.0.*row 1's, 2 s"
    ):
        mp.load_scenario({"target": {"kind": "waypoints", "waypoints": rows}})
