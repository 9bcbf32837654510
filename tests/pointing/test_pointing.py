"""Pointing IK (Eq. 6, corrected) and its time derivatives."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import mobile_pointer as mp

finite = st.floats(-200.0, 200.0, allow_nan=False)
angle = st.floats(-10.0, 10.0, allow_nan=False)
rate = st.floats(-3.0, 3.0, allow_nan=False)


def _state(x=0.0, y=0.0, heading=0.0, speed=0.0, yaw_rate=0.0, acc=0.0, yaw_acc=0.0):
    return mp.PlatformState(0.0, x, y, heading, speed, yaw_rate, acc, yaw_acc)


def _arm_axis_angle(robot, q, target):
    """Angle between the arm axis (Pinocchio FK) and the pivot-to-target ray."""
    tip = robot.frame_in_world(q, "arm_tip")
    pivot = robot.frame_in_world(q, "arm")[:3, 3]
    to_target = np.asarray(target) - pivot
    axis = tip[:3, 0]
    cos = axis @ to_target / np.linalg.norm(to_target)
    sin = np.linalg.norm(np.cross(axis, to_target)) / np.linalg.norm(to_target)
    return math.atan2(sin, cos)


@settings(max_examples=300, deadline=None)
@given(
    x=finite,
    y=finite,
    heading=angle,
    tx=finite,
    ty=finite,
    tz=st.floats(-50.0, 50.0, allow_nan=False),
)
def test_fk_of_ik_points_at_the_target(robot, params, x, y, heading, tx, ty, tz):
    # On the pan axis: covered by test_target_on_pan_axis_is_refused.
    assume(math.hypot(tx - x, ty - y) >= 1e-3)
    target = (tx, ty, tz)
    ref = mp.PointingIK(target, params.pivot_height).reference(_state(x, y, heading))
    q = np.array([x, y, heading, ref.pan, ref.tilt])
    assert _arm_axis_angle(robot, q, target) < 1e-10
    assert -math.pi < ref.pan <= math.pi
    assert -math.pi / 2 <= ref.tilt <= math.pi / 2


def _reference_along(path, params, target, t):
    return mp.PointingIK(target, params.pivot_height).reference(path.state(t))


@pytest.mark.parametrize(
    "target", [(100.0, 100.0, 10.0), (2.0, 3.0, 0.2), (-1.0, 1.5, 4.0)]
)
def test_derivatives_match_central_differences(default_path, params, target):
    """Along the default path (it turns both ways): rates and accelerations."""
    h = 1e-4
    for t in np.linspace(0.05, 11.0, 60):
        ref = _reference_along(default_path, params, target, t)
        before = _reference_along(default_path, params, target, t - h)
        after = _reference_along(default_path, params, target, t + h)
        pan_rate = mp.wrap_angle(after.pan - before.pan) / (2 * h)
        tilt_rate = (after.tilt - before.tilt) / (2 * h)
        pan_acc = (after.pan_rate - before.pan_rate) / (2 * h)
        tilt_acc = (after.tilt_rate - before.tilt_rate) / (2 * h)
        scale = 1.0 + abs(ref.pan_acc) + abs(ref.tilt_acc)
        np.testing.assert_allclose(ref.pan_rate, pan_rate, rtol=0, atol=1e-6 * scale)
        np.testing.assert_allclose(ref.tilt_rate, tilt_rate, rtol=0, atol=1e-6 * scale)
        np.testing.assert_allclose(ref.pan_acc, pan_acc, rtol=0, atol=2e-6 * scale)
        np.testing.assert_allclose(ref.tilt_acc, tilt_acc, rtol=0, atol=2e-6 * scale)


@settings(max_examples=200, deadline=None)
@given(
    x=finite,
    y=finite,
    heading=angle,
    speed=rate,
    yaw_rate=rate,
    acc=rate,
    yaw_acc=rate,
    tx=finite,
    ty=finite,
)
def test_derivatives_match_differences_of_a_free_state(
    params, x, y, heading, speed, yaw_rate, acc, yaw_acc, tx, ty
):
    """Random platform states: integrate the state by +-h exactly to 2nd order."""
    assume(math.hypot(tx - x, ty - y) >= 1.0)
    target = (tx, ty, 5.0)
    h = 1e-5

    def shifted(dt):
        # Taylor expansion of the platform motion, exact to O(dt^3).
        hd = heading + yaw_rate * dt + 0.5 * yaw_acc * dt * dt
        sp = speed + acc * dt
        c, s = math.cos(heading), math.sin(heading)
        ax = acc * c - speed * yaw_rate * s
        ay = acc * s + speed * yaw_rate * c
        px = x + speed * c * dt + 0.5 * ax * dt * dt
        py = y + speed * s * dt + 0.5 * ay * dt * dt
        return mp.PointingIK(target, params.pivot_height).reference(
            _state(px, py, hd, sp, yaw_rate + yaw_acc * dt, acc, yaw_acc)
        )

    ref, before, after = shifted(0.0), shifted(-h), shifted(h)
    scale = 1.0 + abs(ref.pan_rate) + abs(ref.pan_acc)
    assert ref.pan_rate == pytest.approx(
        mp.wrap_angle(after.pan - before.pan) / (2 * h), abs=1e-6 * scale
    )
    assert ref.tilt_rate == pytest.approx(
        (after.tilt - before.tilt) / (2 * h), abs=1e-6 * scale
    )
    second = mp.wrap_angle(after.pan - 2 * ref.pan + before.pan) / h**2
    assert ref.pan_acc == pytest.approx(second, abs=1e-3 * scale)


def test_pan_error_wraps_the_shortest_way():
    assert mp.wrap_angle(3.1 - (-3.1)) == pytest.approx(6.2 - 2 * math.pi, abs=1e-15)
    assert mp.wrap_angle(-math.pi) == math.pi
    assert mp.wrap_angle(math.pi) == math.pi
    assert mp.wrap_angle(7 * math.pi / 2) == pytest.approx(-math.pi / 2, abs=1e-15)


@given(st.floats(-1e4, 1e4, allow_nan=False))
def test_wrap_angle_properties(value):
    wrapped = mp.wrap_angle(value)
    assert -math.pi < wrapped <= math.pi
    turns = (value - wrapped) / (2 * math.pi)
    assert abs(turns - round(turns)) < 1e-9


@pytest.mark.parametrize(
    "offset", [(0.0, 0.0, 0.0), (0.0, 0.0, 5.0), (0.0, 0.0, -1.0), (1e-8, 0.0, 3.0)]
)
def test_target_on_pan_axis_is_refused(params, offset):
    state = _state(2.0, 3.0, 0.5)
    target = (2.0 + offset[0], 3.0 + offset[1], params.pivot_height + offset[2])
    with pytest.raises(mp.PointingSingularityError, match="pan is undefined"):
        mp.PointingIK(target, params.pivot_height).reference(state)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_inputs_are_named(params, bad):
    with pytest.raises(mp.InvalidInputError, match=r"target_in_world\[1\]"):
        mp.PointingIK((1.0, bad, 0.0), params.pivot_height)
    with pytest.raises(mp.InvalidInputError, match="pivot_height"):
        mp.PointingIK((10.0, 0.0, 0.0), bad)
    with pytest.raises(mp.InvalidInputError, match="target_in_world"):
        mp.PointingIK((10.0, 0.0), params.pivot_height)
