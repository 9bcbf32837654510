"""The compiled loop's pieces against the Python classes they mirror:
platform motion, targets, pointing IK with its clamp, the plant's solve."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import mobile_pointer as mp
from mobile_pointer.control import ArmRange, GainValues, PDGains, clamp_reference
from mobile_pointer.motion import (
    ConstantVelocityTarget,
    FixedTarget,
    OrbitTarget,
    WaypointTarget,
)
from mobile_pointer.pointing import PointingIK
from mobile_pointer.simulation import COLUMN
from mobile_pointer.simulation.fast import FastLoop, kernels, motion
from mobile_pointer.simulation.fast.layout import LoopArrays, loop_ref
from mobile_pointer.simulation.fast.tables import (
    loop_table,
    platform_table,
    target_table,
)

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
TARGETS = {
    "fixed": FixedTarget([4.0, 2.0, 3.0]),
    "velocity": ConstantVelocityTarget([4.0, 2.0, 3.0], [-0.3, 0.2, 0.05]),
    "orbit": OrbitTarget([1.0, 2.0], 3.0, 2.5, 0.4, 0.3),
    "waypoints": WaypointTarget(
        [0.5, 3.0, 7.0, 9.0],
        [[4.0, 2.0, 3.0], [5.0, -1.0, 2.0], [1.0, 4.0, 3.5], [6.0, 6.0, 1.0]],
    ),
}


def _ref(table):
    """The compiled loop's arrays, as the driver lays them out, and a table."""
    arrays = FastLoop(mp.load_robot().model).arrays
    return arrays, loop_ref(table, arrays)


def _times(rng, count=400, knots=(0.0, 2.0, 3.0, 4.0, 5.5, 6.5, 8.0, 9.0)):
    """Random times over the run and past the last knot and node, plus knots."""
    return np.concatenate([rng.uniform(0.0, 30.0, count), knots, [0.5, 7.0, 9.0]])


ROUTE = EXAMPLES / "recorded_route.csv"
PLATFORMS = {
    "wheels": {"initial_pose": [0.0, 0.0, 0.0]},
    "wheels, posed": {"initial_pose": [3.0, -2.0, 2.5]},
    "waypoints": {"kind": "waypoints", "waypoints": [[0, 0], [3, 1], [4, 4], [1, 6]]},
    "recorded": {"kind": "csv", "csv": str(ROUTE)},
}


@pytest.mark.parametrize("name", sorted(PLATFORMS))
def test_the_platform_is_the_trajectory_s_own(robot, name):
    scenario = mp.load_scenario({"platform": PLATFORMS[name]})
    platform = scenario.platform_trajectory(robot)
    table = platform_table(platform)
    knots = platform.drive.knot_times
    for t in _times(np.random.default_rng(1), knots=knots):
        p = platform.state(float(t))
        expected = (
            p.x,
            p.y,
            p.heading,
            p.speed,
            p.yaw_rate,
            p.acceleration,
            p.yaw_acceleration,
        )
        got = motion.platform_state(float(t), table)
        np.testing.assert_allclose(got, expected, rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("kind", sorted(TARGETS))
def test_each_target_is_the_trajectory_s_own(kind):
    target = TARGETS[kind]
    table = target_table(target)
    for t in _times(np.random.default_rng(2)):
        got = motion.target_state(float(t), table)
        np.testing.assert_allclose(got, target.at(float(t)), rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("kind", sorted(TARGETS))
def test_the_reference_and_the_command_are_the_ik_s_and_eq_20_s(robot, kind):
    """The desired angles (Eq. 6 corrected, clamped to a narrow range so that
    the clamp acts too), the errors and the commanded accelerations."""
    target = TARGETS[kind]
    platform = mp.load_scenario().platform_trajectory(robot)
    limits = ArmRange(-1.0, 1.5, -0.2, 0.5)
    gains = GainValues(PDGains(58.9, 15.4), PDGains(39.4, 12.5))
    table = loop_table(platform, target, 0.5, gains, limits)
    ik = PointingIK(target, 0.5)
    arrays, ref = _ref(table)
    qp, v, a, qpp, vp, a0, sample = (*arrays[:6], arrays.sample)
    rng = np.random.default_rng(3)
    clamped = 0
    r = COLUMN.pan_des
    for t in _times(rng, 200):
        y = rng.uniform([-3, -1, -2, -2], [3, 1, 2, 2])
        assert kernels.prepare(float(t), y, ref)
        p = platform.state(float(t))
        raw = ik.reference(p)
        reference = clamp_reference(raw, limits)
        clamped += reference != raw
        np.testing.assert_allclose(sample[r : r + 6], reference, rtol=1e-13, atol=1e-13)
        assert sample[COLUMN.reached] == float(limits.reaches(raw))
        pan_error = mp.wrap_angle(y[0] - reference.pan)
        assert sample[COLUMN.pan_error] == pytest.approx(pan_error, abs=1e-15)
        np.testing.assert_allclose(
            sample[COLUMN.target_x : COLUMN.target_z + 1],
            target.at(float(t))[:3],
            rtol=1e-14,
        )
        pan_cmd = (
            reference.pan_acc
            - gains.pan.kv * (y[2] - reference.pan_rate)
            - gains.pan.kp * pan_error
        )
        assert a[3] == pytest.approx(pan_cmd, rel=1e-13, abs=1e-12)
        np.testing.assert_allclose(
            qp, robot.to_pinocchio([p.x, p.y, p.heading, *y[:2]])
        )
        np.testing.assert_array_equal(a0[3:], 0.0)
        # No disturbance: the plant sees the controller's platform.
        np.testing.assert_array_equal(qpp, qp)
        np.testing.assert_array_equal(vp, v)
        np.testing.assert_array_equal(a0[:3], a[:3])
    assert clamped > 10  # the range was narrow enough to matter


def test_the_target_on_the_pan_axis_is_refused(robot):
    platform = mp.load_scenario().platform_trajectory(robot)
    table = loop_table(
        platform,
        FixedTarget([0.0, 0.0, 3.0]),
        0.5,
        GainValues(PDGains(1, 1), PDGains(1, 1)),
        ArmRange(),
    )
    assert not kernels.prepare(0.0, np.zeros(4), _ref(table)[1])
    with pytest.raises(mp.PointingSingularityError):
        PointingIK([0.0, 0.0, 3.0], 0.5).reference(platform.state(0.0))


def test_one_rnea_is_the_computed_torque_and_the_plant_inverts_it(robot):
    """Eqs. 18, 20: the arm rows of rnea(q, q', (a_p, v)) equal M_M v + h_M
    from CRBA and RNEA; the plant's 2 x 2 solve returns v from that torque."""
    model = robot.model
    data = model.createData()
    rng = np.random.default_rng(4)
    for _ in range(200):
        q5 = rng.uniform(-3, 3, 5)
        qp = robot.to_pinocchio(q5)
        v = rng.uniform(-2, 2, 5)
        a = rng.uniform(-5, 5, 5)
        tau = pin.rnea(model, data, qp, v, a).copy()
        mass = pin.crba(model, data, qp).copy()
        a0 = a.copy()
        a0[3:] = 0.0
        bias = pin.rnea(model, data, qp, v, a0).copy()
        expected = mass[3:, 3:] @ a[3:] + bias[3:]
        np.testing.assert_allclose(tau[3:], expected, rtol=1e-12, atol=1e-12)
        arrays = _arrays(tau, mass, bias)
        unlimited = np.array([np.inf, np.inf])
        got = kernels.arm_acceleration(arrays, unlimited)
        np.testing.assert_allclose(got[:2], a[3:], rtol=1e-10, atol=1e-10)
        assert got[2:] == (tau[3], tau[4])
        # Saturated: the applied torque is clipped, the solve uses it.
        limits = np.abs(tau[3:]) / 2.0
        pan_acc, tilt_acc, pan_tau, tilt_tau = kernels.arm_acceleration(arrays, limits)
        assert (pan_tau, tilt_tau) == tuple(np.sign(tau[3:]) * limits)
        expected = np.linalg.solve(mass[3:, 3:], [pan_tau, tilt_tau] - bias[3:])
        np.testing.assert_allclose((pan_acc, tilt_acc), expected, rtol=1e-10)


def _arrays(tau, mass, bias):
    """The loop's arrays with Pinocchio's outputs set to these."""
    vector = np.zeros(5)
    progress = np.zeros(3, dtype=np.int64)
    return LoopArrays(
        *(vector,) * 6, tau, np.asfortranarray(mass), bias, vector, vector, progress
    )


def test_the_compiled_wrap_is_the_ieee_remainder_bit_for_bit():
    """``wrap_angle`` (fmod and one exact step), compiled and in Python,
    against an independent definition: math.remainder, -pi taken as pi."""
    from numba import njit

    from mobile_pointer.pointing.formulas import wrap_angle

    compiled = njit(wrap_angle)
    rng = np.random.default_rng(5)
    angles = np.concatenate(
        [
            rng.uniform(-10.0, 10.0, 2000),
            rng.uniform(-1e6, 1e6, 2000),
            [np.pi, -np.pi, 3 * np.pi, -3 * np.pi, 2 * np.pi, 0.0, -0.0, 1e-300],
            [np.nextafter(np.pi, 0.0), np.nextafter(-np.pi, 0.0)],
        ]
    )
    for angle in angles.tolist():
        remainder = math.remainder(angle, math.tau)
        expected = math.pi if remainder == -math.pi else remainder
        assert compiled(angle) == wrap_angle(angle) == expected, angle


def test_a_loop_of_another_layout_is_refused(robot):
    """A float32 array would make numba compile another specialisation."""
    platform = mp.load_scenario().platform_trajectory(robot)
    gains = GainValues(PDGains(58.9, 15.4), PDGains(39.4, 12.5))
    table = loop_table(platform, TARGETS["fixed"], 0.5, gains, ArmRange())
    arrays, _ = _ref(table)  # the layout compiled for
    wrong = arrays._replace(sample=arrays.sample.astype(np.float32))
    with pytest.raises(TypeError, match="the loop's arrays"):
        loop_ref(table, wrong)
