"""The general pointing IK (closed form or Newton's method on the head's chain),
for the paper robot (equal to Eq. 6's closed form), TIAGo and PR2 (offset axes)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mobile_pointer as mp
from mobile_pointer.motion import ConstantVelocityTarget, OrbitTarget, PlatformState
from mobile_pointer.pointing.head_chain_formulas import head_target
from mobile_pointer.pointing.head_formulas import head_newton
from mobile_pointer.pointing.head_ik import HeadPointingIK
from mobile_pointer.robot.head import load_head_robot

HEADS = {name: load_head_robot(name) for name in ("tiago", "pr2")}


def _axis_error(robot, q, target):
    pose = robot.frame_in_world(q, robot.pointing_frame)
    axis = pose[:3, :3] @ robot.pointing_axis
    to_target = np.asarray(target) - pose[:3, 3]
    return math.atan2(np.linalg.norm(np.cross(axis, to_target)), axis @ to_target)


def test_the_paper_robot_through_the_general_path_is_the_closed_form(
    robot, default_path, params
):
    closed = mp.PointingIK((100.0, 100.0, 10.0), params.pivot_height)
    general = HeadPointingIK(robot, (100.0, 100.0, 10.0))
    for t in np.linspace(0.0, 10.0, 201):
        state = default_path.state(t)
        np.testing.assert_allclose(
            general.reference(state), closed.reference(state), rtol=0, atol=1e-11
        )


@settings(max_examples=60, deadline=None)
@given(
    name=st.sampled_from(sorted(HEADS)),
    x=st.floats(-20, 20),
    y=st.floats(-20, 20),
    heading=st.floats(-math.pi, math.pi),
    azimuth=st.floats(-1.2, 1.2),
    elevation=st.floats(-0.3, 0.3),
    distance=st.floats(1.5, 40.0),
)
def test_the_axis_of_the_ik_solution_passes_through_the_target(
    name, x, y, heading, azimuth, elevation, distance
):
    """Random base poses and reachable targets (within the head's range)."""
    robot = HEADS[name]
    direction = heading + azimuth
    target = (
        x + distance * math.cos(elevation) * math.cos(direction),
        y + distance * math.cos(elevation) * math.sin(direction),
        1.2 + distance * math.sin(elevation),
    )
    ik = HeadPointingIK(robot, target)
    state = PlatformState(0.0, x, y, heading, 0.0, 0.0, 0.0, 0.0)
    ref = ik.reference(state)
    q = np.array([x, y, heading, ref.pan, ref.tilt])
    assert _axis_error(robot, q, target) < 1e-9


@pytest.mark.parametrize("name", sorted(HEADS))
def test_rates_and_accelerations_match_finite_differences(name, default_path):
    robot = HEADS[name]
    for target in (
        ConstantVelocityTarget((6.0, 2.0, 1.5), (-0.4, 0.3, 0.05)),
        OrbitTarget((0.5, 0.5), 5.0, 1.4, 0.3),
    ):
        ik = HeadPointingIK(robot, target)
        h = 1e-5
        for t in np.linspace(0.5, 9.5, 13):
            ref = ik.reference(default_path.state(t))
            before = ik.reference(default_path.state(t - h))
            after = ik.reference(default_path.state(t + h))
            for rate, angle in (("pan_rate", "pan"), ("tilt_rate", "tilt")):
                difference = mp.wrap_angle(
                    getattr(after, angle) - getattr(before, angle)
                )
                assert getattr(ref, rate) == pytest.approx(
                    difference / (2 * h), abs=1e-6
                )
            for acc, rate in (("pan_acc", "pan_rate"), ("tilt_acc", "tilt_rate")):
                difference = getattr(after, rate) - getattr(before, rate)
                assert getattr(ref, acc) == pytest.approx(
                    difference / (2 * h), abs=1e-6
                )


@pytest.mark.parametrize("name", sorted(HEADS))
def test_a_target_straight_above_asks_for_the_head_to_look_up(name):
    """Above the pan axis no pan and tilt point at it: the reference asks to
    look up (the simulation clamps it at the tilt limit) and to stay still."""
    robot = HEADS[name]
    state = PlatformState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    pan_axis = robot.frame_in_world(np.zeros(5), robot.model.names[4])[:3, 3]
    ik = HeadPointingIK(robot, (pan_axis[0], pan_axis[1], pan_axis[2] + 2.0))
    ref = ik.reference(state)
    up = robot.frame_in_world(
        np.array([0, 0, 0, ref.pan, 0.9 * ref.tilt]), robot.pointing_frame
    )
    assert (up[:3, :3] @ robot.pointing_axis)[2] > 0.5  # towards the target, up
    assert abs(ref.tilt) > robot.arm_limits.tilt.upper - 1e-9 or abs(ref.tilt) > 1.0
    assert (ref.pan_rate, ref.tilt_rate, ref.pan_acc, ref.tilt_acc) == (0, 0, 0, 0)


@pytest.mark.parametrize("name", sorted(HEADS))
def test_newton_started_on_the_away_branch_turns_round(name):
    """A start whose axis points away from the target (the solution's
    (pan + pi, -tilt)) must still end on the axis pointing at it."""
    robot = HEADS[name]
    target = np.array([3.0, 1.0, 1.5])
    state = PlatformState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    ik = HeadPointingIK(robot, target)
    pan, tilt = ik.solve(state, target)[3:5].tolist()
    seen, _, _ = head_target(
        ik.chain, (*target, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), (0.0,) * 7
    )
    ok, pan, tilt = head_newton(ik.chain, seen, pan + math.pi, -tilt)
    assert ok
    q = np.array([0.0, 0.0, 0.0, pan, tilt])
    assert _axis_error(robot, q, target) < 1e-9
