"""Prescribed platform motion: differential drive in path coordinates."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import mobile_pointer as mp
from mobile_pointer.motion import WheelDrive, WheelSpeedProfile


def _wheel_ode(profile, params, initial_pose):
    """Independent reference: integrate the differential-drive ODE directly."""
    r, b = params.wheel_radius, params.track

    def rhs(t, state):
        wheels = profile.evaluate(t)
        wr, wl = wheels.right_speed, wheels.left_speed
        heading = state[2]
        speed = 0.5 * r * (wr + wl)
        return [speed * math.cos(heading), speed * math.sin(heading), r * (wr - wl) / b]

    return rhs, list(initial_pose)


@pytest.mark.parametrize("initial_pose", [(0.0, 0.0, 0.0), (5.0, -3.0, 2.0)])
def test_positions_match_an_independent_integration(params, initial_pose):
    profile = mp.default_wheel_speed_profile()
    path = mp.PlatformTrajectory(
        WheelDrive(profile, params.wheel_radius, params.track), initial_pose
    )
    rhs, y0 = _wheel_ode(profile, params, initial_pose)
    times = np.linspace(0.0, 15.0, 301)
    reference = solve_ivp(
        rhs,
        (0.0, 15.0),
        y0,
        method="DOP853",
        t_eval=times,
        rtol=1e-13,
        atol=1e-13,
        max_step=0.05,
    )
    assert reference.success
    for k, t in enumerate(times):
        state = path.state(t)
        np.testing.assert_allclose(
            [state.x, state.y, state.heading], reference.y[:, k], rtol=0, atol=1e-9
        )


def test_no_lateral_velocity(default_path):
    """Zero sideways speed, both as reported and by differencing positions."""
    h = 1e-5
    for t in np.linspace(h, 14.0, 400):
        state = default_path.state(t)
        vx, vy = state.velocity_in_world
        lateral = -vx * math.sin(state.heading) + vy * math.cos(state.heading)
        assert abs(lateral) <= 1e-12
        before, after = default_path.state(t - h), default_path.state(t + h)
        dx, dy = (after.x - before.x) / (2 * h), (after.y - before.y) / (2 * h)
        assert dx == pytest.approx(vx, abs=1e-7)
        assert dy == pytest.approx(vy, abs=1e-7)
        assert -dx * math.sin(state.heading) + dy * math.cos(state.heading) == (
            pytest.approx(0.0, abs=1e-7)
        )


def test_accelerations_are_derivatives(default_path):
    h = 1e-5
    for t in np.linspace(h, 14.0, 400):
        state, before, after = (default_path.state(t + d) for d in (0.0, -h, h))
        assert state.acceleration == pytest.approx(
            (after.speed - before.speed) / (2 * h), abs=1e-7
        )
        assert state.yaw_acceleration == pytest.approx(
            (after.yaw_rate - before.yaw_rate) / (2 * h), abs=1e-7
        )
        assert state.yaw_rate == pytest.approx(
            (after.heading - before.heading) / (2 * h), abs=1e-7
        )
        ax, ay = state.acceleration_in_world
        (vx0, vy0), (vx1, vy1) = before.velocity_in_world, after.velocity_in_world
        assert ax == pytest.approx((vx1 - vx0) / (2 * h), abs=1e-7)
        assert ay == pytest.approx((vy1 - vy0) / (2 * h), abs=1e-7)


def test_speed_is_the_rate_of_arc_length(default_path):
    h = 1e-5
    for t in np.linspace(h, 14.0, 200):
        s0 = default_path.state(t - h).distance
        s1 = default_path.state(t + h).distance
        assert default_path.state(t).speed == pytest.approx(
            (s1 - s0) / (2 * h), abs=1e-7
        )


def test_c2_across_knots(default_path):
    """Accelerations are continuous at every knot (C^2 positions)."""
    eps = 1e-9
    for t in mp.default_wheel_speed_profile().times[1:]:
        a, b = default_path.state(t - eps), default_path.state(t + eps)
        assert a.acceleration == pytest.approx(b.acceleration, abs=1e-6)
        assert a.yaw_acceleration == pytest.approx(b.yaw_acceleration, abs=1e-6)
        assert a.speed == pytest.approx(b.speed, abs=1e-6)


def test_default_path_starts_at_rest_accelerates_and_turns(default_path):
    start = default_path.state(0.0)
    assert (start.speed, start.yaw_rate, start.acceleration) == (0.0, 0.0, 0.0)
    samples = [default_path.state(t) for t in np.linspace(0.0, 10.0, 1001)]
    assert max(s.acceleration for s in samples) > 0.5
    assert max(s.yaw_rate for s in samples) > 0.5  # turns left
    assert min(s.yaw_rate for s in samples) < -0.5  # and right
    assert all(s.speed >= 0.0 for s in samples)


def test_straight_and_arc_after_the_last_knot(params):
    """Constant wheel speeds: exact line and circle."""
    for right, left in ((10.0, 10.0), (12.0, 8.0), (10.0 + 1e-9, 10.0)):
        profile = WheelSpeedProfile([0.0, 1.0], [right, right], [left, left])
        path = mp.PlatformTrajectory(
            WheelDrive(profile, params.wheel_radius, params.track)
        )
        speed = 0.5 * params.wheel_radius * (right + left)
        yaw_rate = params.wheel_radius * (right - left) / params.track
        for t in (0.5, 1.0, 3.0, 20.0):
            state = path.state(t)
            if abs(yaw_rate) < 1e-6:
                expected = (speed * t, 0.5 * speed * yaw_rate * t * t)
            else:
                radius = speed / yaw_rate
                expected = (
                    radius * math.sin(yaw_rate * t),
                    radius * (1.0 - math.cos(yaw_rate * t)),
                )
            np.testing.assert_allclose([state.x, state.y], expected, atol=1e-9)


@pytest.mark.parametrize(
    ("times", "right", "left", "match"),
    [
        (
            [0.0, 1.0, 1.0],
            [0, 1, 2],
            [0, 1, 2],
            r"knot_times\[2\] = 1.0.*strictly increasing.*knot_times\[1\] = 1",
        ),
        ([0.5, 1.0], [0, 1], [0, 1], r"knot_times\[0\] = 0.5"),
        ([0.0, 1.0], [0, math.nan], [0, 1], r"right_wheel_speeds\[1\] = nan"),
        ([0.0, 1.0], [0, 1], [0, 1, 2], "left_wheel_speeds.*2 speeds"),
        ([], [], [], "knot_times = \\[\\].*at least 1 knot"),
    ],
)
def test_bad_profiles_are_named(times, right, left, match):
    with pytest.raises(mp.InvalidInputError, match=match):
        WheelSpeedProfile(times, right, left)


def test_bad_times_and_geometry_are_named(default_path, params):
    for bad in (-0.1, math.nan, math.inf):
        with pytest.raises(mp.InvalidInputError, match="t = "):
            default_path.state(bad)
    profile = mp.default_wheel_speed_profile()
    with pytest.raises(mp.InvalidInputError, match="track = 0.0"):
        WheelDrive(profile, params.wheel_radius, 0.0)
    with pytest.raises(mp.InvalidInputError, match=r"initial_pose\[2\]"):
        mp.PlatformTrajectory(WheelDrive(profile, 0.1, 0.3), (0.0, 0.0, math.nan))
