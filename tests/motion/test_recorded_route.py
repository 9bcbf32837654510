"""Recorded odometry: smoothed into a C2 route whose velocity and acceleration
match the analytic trajectory it was generated from, within the noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.motion import PlatformTrajectory
from mobile_pointer.motion.recorded_route import RecordedDrive

NOISE_XY, NOISE_HEADING = 0.002, 0.003  # [m], [rad]: wheel odometry's order


def _write(path, times, states, rng, slip_angle=0.0):
    rows = ["t,x,y,heading"]
    for t, s in zip(times, states, strict=True):
        rows.append(
            f"{t!r},{s.x + rng.normal(0, NOISE_XY)!r},"
            f"{s.y + rng.normal(0, NOISE_XY)!r},"
            f"{s.heading + slip_angle + rng.normal(0, NOISE_HEADING)!r}"
        )
    path.write_text("\n".join(rows) + "\n")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory, default_path):
    times = [float(t) for t in np.arange(0.0, 12.0, 0.02)]
    path = tmp_path_factory.mktemp("odometry") / "route.csv"
    _write(
        path, times, [default_path.state(t) for t in times], np.random.default_rng(1)
    )
    drive = RecordedDrive(path)
    return drive, PlatformTrajectory(drive, drive.start_pose)


def test_recovered_motion_matches_the_analytic_one_within_the_noise(
    recorded, default_path
):
    drive, route = recorded
    times = np.linspace(0.5, 11.5, 300)

    def rms(field):
        return math.sqrt(
            np.mean(
                [
                    (
                        getattr(route.state(t), field)
                        - getattr(default_path.state(t), field)
                    )
                    ** 2
                    for t in times
                ]
            )
        )

    # Smoothing 2 mm / 3 mrad noise at 50 Hz: the velocity is good to a few
    # mm/s, the acceleration (a second derivative) to a few cm/s^2.
    assert rms("x") < 5 * NOISE_XY and rms("y") < 5 * NOISE_XY
    assert rms("speed") < 0.01
    assert rms("acceleration") < 0.1
    assert rms("yaw_rate") < 0.03
    assert rms("yaw_acceleration") < 0.3
    assert drive.side_slip < 0.05


def test_the_smoothed_route_does_not_slide_and_is_consistent(recorded):
    _, route = recorded
    h = 1e-5
    for t in np.linspace(0.1, 11.9, 50):
        before, now, after = route.state(t - h), route.state(t), route.state(t + h)
        vx, vy = (after.x - before.x) / (2 * h), (after.y - before.y) / (2 * h)
        assert -vx * math.sin(now.heading) + vy * math.cos(now.heading) == (
            pytest.approx(0.0, abs=1e-7)
        )
        assert now.acceleration == pytest.approx(
            (after.speed - before.speed) / (2 * h), abs=1e-5
        )


def test_a_sliding_record_is_refused_with_the_row(tmp_path, default_path):
    times = [float(t) for t in np.arange(0.0, 6.0, 0.02)]
    path = tmp_path / "sliding.csv"
    _write(
        path,
        times,
        [default_path.state(t) for t in times],
        np.random.default_rng(2),
        0.3,
    )
    with pytest.raises(
        mp.InvalidInputError, match="sliding.csv.*side slip.*near row"
    ) as info:
        RecordedDrive(path)
    assert "at most 0.05 m/s sideways" in str(info.value)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("t,x,y\n0,0,0\n", "missing column"),
        ("t,x,y,heading\n0,0,0,0\n", "at least 5 data rows"),
        # four good rows: too few for scipy's smoothing spline (was a bare
        # ValueError from scipy)
        ("t,x,y,heading\n0,0,0,0\n1,1,0,0\n2,2,0,0\n3,3,0,0\n", "at least 5 data"),
        ("t,x,y,heading\n0,0,0,0\n1,nan,0,0\n2,0,0,0\n3,0,0,0\n", "row 3, column 'x'"),
        ("t,x,y,heading\n0,0,0,0\n1,0,0,0\n1,0,0,0\n3,0,0,0\n", "row 4, column 't'"),
        ("t,x,y,heading\n0,0,0,0\n2,0,0,0\n1,0,0,0\n3,0,0,0\n", "row 4, column 't'"),
    ],
)
def test_bad_records_name_the_file_the_row_and_the_column(tmp_path, text, match):
    path = tmp_path / "odometry.csv"
    path.write_text(text)
    with pytest.raises(mp.InvalidInputError, match=match) as info:
        RecordedDrive(path)
    assert "odometry.csv" in str(info.value)
