"""The pointing IK with a moving target: exact rates and accelerations, FK of
the IK result on the target, and the fixed target unchanged bit for bit."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.motion import (
    ConstantVelocityTarget,
    FixedTarget,
    OrbitTarget,
    WaypointTarget,
    target_from_csv,
)

TARGETS = {
    "velocity": ConstantVelocityTarget((30.0, -20.0, 8.0), (-15.0, 4.0, 1.5)),
    "orbit": OrbitTarget((1.0, 2.0), 5.0, 1.7, 0.4, phase=0.3),
    "waypoints": WaypointTarget(
        [0.0, 2.0, 5.0, 9.0, 10.0],
        [(20, 0, 5), (10, 10, 20), (-5, 15, 12), (-12, -3, 2), (-10, -8, 4)],
    ),
}


@pytest.mark.parametrize("kind", sorted(TARGETS))
def test_target_derivatives_match_finite_differences(kind):
    target, h = TARGETS[kind], 1e-4
    for t in np.linspace(0.1, 9.9, 23):
        s, before, after = target.at(t), target.at(t - h), target.at(t + h)
        for p, v, a in (("x", "vx", "ax"), ("y", "vy", "ay"), ("z", "vz", "az")):
            d1 = (getattr(after, p) - getattr(before, p)) / (2 * h)
            d2 = (getattr(after, p) - 2 * getattr(s, p) + getattr(before, p)) / h**2
            scale = 1.0 + abs(getattr(s, a))
            assert getattr(s, v) == pytest.approx(d1, abs=1e-6 * scale)
            assert getattr(s, a) == pytest.approx(d2, abs=1e-4 * scale)


def test_waypoint_spline_passes_through_its_points_and_rests_at_the_ends():
    target = TARGETS["waypoints"]
    for t, point in zip(
        target.times, [(20, 0, 5), (10, 10, 20), (-5, 15, 12)], strict=False
    ):
        assert target.at(t)[:3] == pytest.approx(point, abs=1e-12)
    assert target.at(0.0)[3:6] == pytest.approx((0, 0, 0), abs=1e-12)
    assert target.at(10.0 - 1e-12)[3:6] == pytest.approx((0, 0, 0), abs=1e-9)


@pytest.mark.parametrize("kind", sorted(TARGETS))
def test_ik_rates_and_accelerations_include_the_target_motion(
    default_path, params, kind
):
    ik = mp.PointingIK(TARGETS[kind], params.pivot_height)
    h = 1e-5  # small: the platform's and the spline's jerk jump at their knots
    for t in np.linspace(0.3, 9.7, 19):
        ref = ik.reference(default_path.state(t))
        before = ik.reference(default_path.state(t - h))
        after = ik.reference(default_path.state(t + h))
        scale = 1.0 + abs(ref.pan_acc) + abs(ref.tilt_acc)
        pan_rate = mp.wrap_angle(after.pan - before.pan) / (2 * h)
        assert ref.pan_rate == pytest.approx(pan_rate, abs=1e-6 * scale)
        assert ref.tilt_rate == pytest.approx(
            (after.tilt - before.tilt) / (2 * h), abs=1e-6 * scale
        )
        assert ref.pan_acc == pytest.approx(
            (after.pan_rate - before.pan_rate) / (2 * h), abs=1e-6 * scale
        )
        assert ref.tilt_acc == pytest.approx(
            (after.tilt_rate - before.tilt_rate) / (2 * h), abs=1e-6 * scale
        )


@pytest.mark.parametrize("kind", sorted(TARGETS))
def test_fk_of_the_ik_points_at_the_moving_target(robot, default_path, params, kind):
    target = TARGETS[kind]
    ik = mp.PointingIK(target, params.pivot_height)
    for t in np.linspace(0.0, 10.0, 21):
        p = default_path.state(t)
        ref = ik.reference(p)
        q = np.array([p.x, p.y, p.heading, ref.pan, ref.tilt])
        tip = robot.frame_in_world(q, "arm_tip")
        pivot = robot.frame_in_world(q, "arm")[:3, 3]
        to_target = np.array(target.at(t)[:3]) - pivot
        axis = tip[:3, 0]
        angle = math.atan2(np.linalg.norm(np.cross(axis, to_target)), axis @ to_target)
        assert angle < 1e-10


def test_a_target_with_zero_velocity_is_the_fixed_target_bit_for_bit(
    default_path, params
):
    position = (100.0, 100.0, 10.0)
    fixed = mp.PointingIK(position, params.pivot_height)
    still = mp.PointingIK(
        ConstantVelocityTarget(position, (0.0, 0.0, 0.0)), params.pivot_height
    )
    for t in np.linspace(0.0, 10.0, 101):
        p = default_path.state(t)
        assert tuple(still.reference(p)) == tuple(fixed.reference(p))
    assert isinstance(fixed.target, FixedTarget)


def test_a_csv_track_is_the_spline_through_its_rows(tmp_path):
    path = tmp_path / "track.csv"
    path.write_text("t,x,y,z\n0,1,2,3\n1,2,2,3\n2.5,4,0,5\n")
    target = target_from_csv(path)
    assert target.at(1.0)[:3] == pytest.approx((2, 2, 3), abs=1e-12)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("t,x,y\n0,1,2\n1,2,3\n", r"row 1: missing column\(s\) \['z'\]"),
        ("t,x,y,z\n0,1,2,3\n", "at least 2 data rows"),
        ("t,x,y,z\n0,1,2,3\n1,nan,2,3\n", "row 3, column 'x'"),
        ("t,x,y,z\n0,1,2,3\n0,2,2,3\n", "row 3, column 't': after 0"),
        ("t,x,y,z\n1,1,2,3\n0,2,2,3\n", "row 3, column 't'"),
        ("t,x,y,z\n0,1,2,3\n1,2,abc,3\n", "row 3, column 'y'"),
    ],
)
def test_bad_csv_tracks_name_the_file_the_row_and_the_column(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(mp.InvalidInputError, match=match) as info:
        target_from_csv(path)
    assert "bad.csv" in str(info.value)
