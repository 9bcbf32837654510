"""Defects found when the package was tried as a new user (issue 9), each
checked against an independent quantity."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.simulation import PointingSimulation


@pytest.mark.parametrize("name", ["Optimal", "lqr", "", "riccati "])
def test_unknown_gain_sets_are_refused_by_name(robot, name):
    simulation = PointingSimulation(robot, mp.load_scenario())
    with pytest.raises(mp.InvalidInputError) as info:
        simulation.run(name)
    message = str(info.value)
    for valid in mp.GAIN_SETS:
        assert repr(valid) in message or valid in message
    with pytest.raises(mp.InvalidInputError):
        mp.simulate(robot, gains=name)


def _circling():
    """A platform that drives circles for 15 s: the heading winds past 2 pi."""
    return mp.load_scenario(
        {
            "platform": {
                "knot_times": [0.0, 1.0],
                "right_wheel_speeds": [0.0, 11.5],
                "left_wheel_speeds": [0.0, 8.5],
            },
            "simulation": {"duration": 15.0},
        }
    )


def test_desired_pan_follows_the_actual_pan_on_a_circling_path(robot):
    run = mp.simulate(robot, _circling(), gains="optimal")
    c = run.columns
    after = c["t"] >= 3.0
    # The arm winds round with the target: the actual pan leaves (-pi, pi].
    assert np.ptp(c["pan"]) > 2 * math.pi
    # Desired and actual are on the same turn, so their difference is the
    # (wrapped) error, which is tiny after the transient.
    np.testing.assert_allclose(c["pan"] - c["pan_des"], c["pan_error"], atol=1e-12)
    assert np.max(np.abs(c["pan"][after] - c["pan_des"][after])) < 1e-6
    # And pan_des is still the IK's angle, up to whole turns.
    ik = mp.PointingIK(
        mp.load_scenario().target.position, robot.parameters.pivot_height
    )
    platform = _circling().platform_trajectory(robot.parameters)
    for k in range(0, len(c["t"]), 150):
        wrapped = ik.reference(platform.state(float(c["t"][k]))).pan
        turns = (c["pan_des"][k] - wrapped) / (2 * math.pi)
        assert abs(turns - round(turns)) < 1e-9


def test_a_missed_tolerance_and_an_over_speed_are_reported(robot):
    riccati = mp.simulate(robot, gains="riccati")
    warnings = mp.summarize(riccati).to_json()["warnings"]
    error = abs(riccati.error_at_tf.pan)
    assert error > riccati.e_max.pan  # the paper's Riccati gains miss on pan
    assert any("pan error" in w and f"{error:.3g}" in w for w in warnings)
    assert mp.summarize(riccati).to_json()["tolerance_met_at_tf"] is False
    # A target that passes 5 cm beside the pivot asks for a pan rate far past
    # the URDF's 10 rad/s: reported, with the peak from the trajectory.
    near = mp.load_scenario(
        {
            "target": {"position": [2.0, 0.05, 0.45]},
            "platform": {
                "knot_times": [0.0, 1.0],
                "right_wheel_speeds": [10.0, 10.0],
                "left_wheel_speeds": [10.0, 10.0],
            },
            "simulation": {"duration": 3.0},
        }
    )
    run = mp.simulate(robot, near, gains="optimal")
    summary = mp.summarize(run).to_json()
    peak = float(np.max(np.abs(run.columns["pan_rate"])))
    limit = robot.arm_limits.pan.velocity
    assert peak > limit
    assert summary["peak_rate"]["pan"] == peak
    assert summary["over_velocity_limit"]["pan"] is True
    assert any("pan rate" in w and f"{limit:g} rad/s" in w for w in summary["warnings"])
    # The optimal run on the paper's scenario has nothing to report.
    assert mp.summarize(mp.simulate(robot)).to_json()["warnings"] == []


def test_an_overhead_target_gets_one_clear_sentence(robot):
    overhead = mp.load_scenario({"target": {"position": [0.0, 0.0, 20.0]}})
    with pytest.raises(mp.ScenarioError) as info:
        PointingSimulation(robot, overhead)
    message = str(info.value)
    assert message.count("is invalid") == 1 and message.count("expected") == 1
    assert message.startswith("target.position = [0.0, 0.0, 20.0] is invalid")
    assert "pan is undefined" in message
