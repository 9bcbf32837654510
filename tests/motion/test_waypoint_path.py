"""Waypoint routes: through every waypoint, no side slip, curvature
continuous, and the speed profile within its limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.motion import PlatformTrajectory
from mobile_pointer.motion.waypoint_path import SpeedLimits, WaypointDrive

WAYPOINTS = [(0.0, 0.0), (4.0, 0.0), (6.0, 3.0), (3.0, 6.0), (-2.0, 4.0)]
LIMITS = SpeedLimits(top_speed=1.5, acceleration=0.5, lateral_acceleration=0.4)


@pytest.fixture(scope="module")
def route():
    drive = WaypointDrive(WAYPOINTS, LIMITS)
    return drive, PlatformTrajectory(drive, drive.start_pose)


def test_the_path_passes_through_every_waypoint(route):
    drive, path = route
    for point, s in zip(WAYPOINTS, drive.waypoint_distances, strict=True):
        state = path.state(drive.time_at(s))
        assert math.hypot(state.x - point[0], state.y - point[1]) < 1e-8


def test_the_platform_never_slides_sideways(route):
    """Finite differences of the world position, against the heading."""
    drive, path = route
    h = 1e-5
    for t in np.linspace(0.01, drive.end_time - 0.01, 400):
        before, now, after = path.state(t - h), path.state(t), path.state(t + h)
        vx, vy = (after.x - before.x) / (2 * h), (after.y - before.y) / (2 * h)
        lateral = -vx * math.sin(now.heading) + vy * math.cos(now.heading)
        assert abs(lateral) < 1e-8
        assert vx * math.cos(now.heading) + vy * math.sin(now.heading) == (
            pytest.approx(now.speed, abs=1e-8)
        )


def test_heading_rates_match_finite_differences(route):
    drive, path = route
    h = 1e-5
    for t in np.linspace(0.05, drive.end_time - 0.05, 200):
        before, now, after = path.state(t - h), path.state(t), path.state(t + h)
        assert now.yaw_rate == pytest.approx(
            (after.heading - before.heading) / (2 * h), abs=1e-7
        )
        assert now.yaw_acceleration == pytest.approx(
            (after.yaw_rate - before.yaw_rate) / (2 * h), abs=1e-5
        )


def test_curvature_is_continuous_at_the_waypoints(route):
    drive, path = route
    for s in drive.waypoint_distances[1:-1]:
        t = drive.time_at(s)
        left, right = path.state(t - 1e-7), path.state(t + 1e-7)
        kappa_left = left.yaw_rate / left.speed
        kappa_right = right.yaw_rate / right.speed
        assert kappa_left == pytest.approx(kappa_right, abs=1e-5)


def test_the_speed_profile_respects_its_limits(route):
    drive, path = route
    states = [path.state(t) for t in np.linspace(0.0, drive.end_time + 1.0, 3000)]
    assert max(s.speed for s in states) <= LIMITS.top_speed + 1e-12
    assert max(abs(s.acceleration) for s in states) <= LIMITS.acceleration * (1 + 1e-9)
    lateral = max(abs(s.speed * s.yaw_rate) for s in states)
    assert lateral <= LIMITS.lateral_acceleration * (1 + 1e-6)
    assert lateral > 0.9 * LIMITS.lateral_acceleration  # the bend sets the speed
    assert states[0].speed == 0.0 and states[-1].speed == 0.0
    assert path.state(drive.end_time + 5).x == pytest.approx(WAYPOINTS[-1][0], abs=1e-8)


@pytest.mark.parametrize(
    ("points", "match"),
    [
        ([(0.0, 0.0)], "at least 2 points"),
        ([(0.0, 0.0), (0.0, 0.0), (1.0, 1.0)], r"waypoints\[1\]"),
        ([(0.0, 0.0), (math.nan, 1.0)], "finite"),
    ],
)
def test_bad_waypoints_are_named(points, match):
    with pytest.raises(mp.InvalidInputError, match=match):
        WaypointDrive(points)
