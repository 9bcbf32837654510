"""A real head's IK in plain math (``pointing.head_formulas``), in Python and
compiled by numba, against the Newton IK on Pinocchio's kinematics it
replaced (``support/newton_head_ik.py``), Pinocchio's forward kinematics
and finite differences."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from numba import njit
from support.heads import mast_urdf
from support.newton_head_ik import NewtonHeadIK

import mobile_pointer as mp
from mobile_pointer.motion import ConstantVelocityTarget, PlatformState, motion_in_world
from mobile_pointer.pointing.head_chain_formulas import CLOSED, HEAD_SIZE
from mobile_pointer.pointing.head_formulas import head_reference
from mobile_pointer.pointing.head_ik import HeadPointingIK, head_chain_of
from mobile_pointer.simulation.fast import jit  # noqa: F401  (registers the formulas)

ROBOTS = {name: mp.load_robot(name) for name in ("tiago", "pr2", "paper")}


@njit(cache=False)
def _compiled(chain, target, platform, previous_pan, previous_tilt, has_previous):
    return head_reference(
        chain, target, platform, previous_pan, previous_tilt, has_previous
    )


def _cases(seed: int, count: int):
    """Random platform states (moving) and reachable moving targets."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        x, y = rng.uniform(-20.0, 20.0, 2)
        heading = rng.uniform(-math.pi, math.pi)
        azimuth, elevation = rng.uniform(-1.2, 1.2), rng.uniform(-0.3, 0.3)
        distance = rng.uniform(1.5, 40.0)
        direction = heading + azimuth
        position = (
            x + distance * math.cos(elevation) * math.cos(direction),
            y + distance * math.cos(elevation) * math.sin(direction),
            1.2 + distance * math.sin(elevation),
        )
        target = ConstantVelocityTarget(position, tuple(rng.uniform(-1.0, 1.0, 3)))
        t = rng.uniform(0.0, 3.0)
        moving = [*rng.uniform(-1.0, 1.0, 3).tolist(), rng.uniform(-2.0, 2.0)]
        state = PlatformState(t, x, y, heading, *moving, 0.0)
        yield target, state


def _platform(state):
    return tuple(float(v) for v in state[1:8])


def _pointing_error(robot, q, target) -> float:
    """The angle by which the frame's axis misses the target (Pinocchio FK)."""
    model = robot.model
    data = model.createData()
    frame = model.getFrameId(robot.pointing_frame)
    pin.framesForwardKinematics(model, data, robot.to_pinocchio(q))
    pose = data.oMf[frame]
    axis = pose.rotation @ (robot.pointing_axis / np.linalg.norm(robot.pointing_axis))
    to_target = np.asarray(target) - pose.translation
    return math.atan2(np.linalg.norm(np.cross(axis, to_target)), axis @ to_target)


def test_the_shipped_heads_are_in_closed_form():
    for robot in ROBOTS.values():
        chain = head_chain_of(robot)
        assert len(chain) == HEAD_SIZE
        assert chain[CLOSED] == 1.0


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_python_and_compiled_equal_the_newton_ik_and_point_at_the_target(name):
    """To 1e-12 rad in angles, relative 1e-12 in rates and accelerations.

    The Newton IK stops within 1e-12 rad of the target (measured: up to
    7e-13 rad off on PR2, which is the largest difference here); the plain
    math's axis passes within 1e-14 rad of it by Pinocchio (measured 1e-15).
    """
    robot = ROBOTS[name]
    chain = np.array(head_chain_of(robot))
    for target, state in _cases(7, 150):
        newton = NewtonHeadIK(robot, target).reference(state)
        python = HeadPointingIK(robot, target).reference(state)
        values = target.at(state.time)
        compiled = _compiled(chain, values, _platform(state), 0.0, 0.0, False)
        assert compiled[0] == 1.0
        for got in (python, compiled[1:]):
            assert abs(mp.wrap_angle(got[0] - newton.pan)) <= 1e-12
            assert abs(got[1] - newton.tilt) <= 1e-12
            for k in range(2, 6):
                assert abs(got[k] - newton[k]) <= 1e-12 * max(1.0, abs(newton[k]))
        q = np.array([state.x, state.y, state.heading, compiled[1], compiled[2]])
        assert _pointing_error(robot, q, values[:3]) <= 1e-14


@pytest.mark.parametrize("name", ["tiago", "pr2"])
def test_compiled_rates_and_accelerations_are_the_finite_differences(name):
    """Along a moving platform and a moving target (the platform's state
    integrated exactly to second order)."""
    robot = ROBOTS[name]
    chain = np.array(head_chain_of(robot))
    h = 1e-5
    for target, state in _cases(11, 30):

        def at(dt, state=state, target=target):
            _, x, y, heading, speed, yaw_rate, acc, yaw_acc, _ = state
            th = heading + yaw_rate * dt + 0.5 * yaw_acc * dt * dt
            # x, y by a Taylor step: O(h^3), within the differences' O(h^2).
            vx, vy, ax, ay = motion_in_world(heading, speed, yaw_rate, acc)
            px = x + vx * dt + 0.5 * ax * dt * dt
            py = y + vy * dt + 0.5 * ay * dt * dt
            platform = (
                px,
                py,
                th,
                speed + acc * dt,
                yaw_rate + yaw_acc * dt,
                acc,
                yaw_acc,
            )
            return _compiled(
                chain, target.at(state.time + dt), platform, 0.0, 0.0, False
            )

        mid, before, after = at(0.0), at(-h), at(h)
        for angle, rate, acc in ((1, 3, 5), (2, 4, 6)):
            difference = mp.wrap_angle(after[angle] - before[angle]) / (2 * h)
            assert mid[rate] == pytest.approx(difference, abs=1e-6)
            difference = (after[rate] - before[rate]) / (2 * h)
            assert mid[acc] == pytest.approx(difference, abs=1e-5, rel=1e-5)


def test_a_camera_askew_to_the_tilt_axis_is_solved_by_newton(tmp_path):
    """No closed form (a2 . u != 0): Newton's method on the chain, warm
    started, equal to the Newton IK on Pinocchio and on the target."""
    robot = mp.load_robot(mast_urdf(tmp_path, camera_rpy=(-1.3, 0.2, -1.5)))
    chain = np.array(head_chain_of(robot))
    assert chain[CLOSED] == 0.0
    solved = 0
    for target, state in _cases(3, 80):
        newton = NewtonHeadIK(robot, target)
        try:
            expected = newton.solve(state, np.array(target.at(state.time)[:3]))
        except mp.PointingSingularityError:
            continue
        reference = newton.reference(state)
        values = target.at(state.time)
        got = _compiled(chain, values, _platform(state), 0.0, 0.0, False)
        python = HeadPointingIK(robot, target).reference(state)
        if got[0] != 1.0:
            continue
        solved += 1
        assert abs(mp.wrap_angle(got[1] - mp.wrap_angle(expected[3]))) <= 1e-12
        assert abs(got[2] - expected[4]) <= 1e-12
        np.testing.assert_allclose(got[1:], python, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[3:], reference[2:], rtol=1e-10, atol=1e-10)
        q = np.array([state.x, state.y, state.heading, got[1], got[2]])
        assert _pointing_error(robot, q, values[:3]) <= 1e-11
    assert solved >= 60


@pytest.mark.parametrize("name", ["tiago", "pr2"])
def test_the_branch_nearest_the_previous_solution_and_overhead_holding(name):
    robot = ROBOTS[name]
    chain = np.array(head_chain_of(robot))
    platform = (0.0,) * 7
    ahead = (4.0, 1.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    first = _compiled(chain, ahead, platform, 0.0, 0.0, False)
    again = _compiled(chain, ahead, platform, first[1] + 0.3, first[2] - 0.2, True)
    assert again[1:3] == pytest.approx(first[1:3], abs=1e-14)
    # Straight above the pan axis: out of reach; the previous pan is held,
    # the target's elevation asked for, at rest.
    pan_axis = robot.frame_in_world(np.zeros(5), robot.model.names[4])[:3, 3]
    above = (pan_axis[0], pan_axis[1], pan_axis[2] + 2.0, 0, 0, 0, 0, 0, 0)
    held = _compiled(chain, tuple(map(float, above)), platform, 0.7, 0.1, True)
    assert held[0] == 0.0 and held[1] == 0.7
    assert abs(held[2]) > 1.5 and held[3:] == (0.0, 0.0, 0.0, 0.0)
