"""Real heads on the fast path: TIAGo and PR2 on RK45-fast against RK45.

Their IK is compiled from the head's chain (``pointing.head_formulas``) and
the loop makes the paper robot's Pinocchio calls on the head's reduced
model; the runs agree to the integrator's error, as the paper robot's do
(``tests/simulation/test_fast_path.py``), for the examples shortened and for
the targets, routes and conditions the paper robot is tested with."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
from support.paths import assert_same_run

import mobile_pointer as mp

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SHORT = {"simulation": {"duration": 4.0}, "gains": {"horizon": 4.0}}


def _merged(data: dict, changes: dict) -> dict:
    out = copy.deepcopy(data)
    for key, value in changes.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _both(name: str, changes: dict, gains: str = "optimal"):
    example = mp.load_scenario(EXAMPLES / f"{name}.toml")
    robot = mp.load_robot(example.robot.config)
    data = _merged(example.as_dict(), SHORT)
    for section in ("target", "platform"):  # a new kind: the whole section
        if section in changes:
            data[section] = changes[section]
    data = _merged(data, changes)
    runs = []
    for method in ("RK45", "RK45-fast"):
        scenario = mp.load_scenario(_merged(data, {"simulation": {"method": method}}))
        runs.append(mp.simulate(robot, scenario, gains))
    return runs


@pytest.mark.parametrize("name", ["tiago", "pr2"])
def test_the_example_is_the_reference_run(name):
    """Measured: 7e-14 rad in pan over the whole 10-s example, the same
    evaluations (TIAGo 2162, PR2 2120)."""
    reference, fast = _both(name, {})
    assert_same_run(reference, fast)
    assert fast.rhs_evaluations == reference.rhs_evaluations
    for column in ("pan_des", "tilt_des", "pan_rate_des", "tilt_acc_des"):
        np.testing.assert_allclose(
            fast.columns[column], reference.columns[column], rtol=0, atol=1e-11
        )


CASES = {
    "orbit": {"target": {"kind": "orbit", "orbit_radius": 4.0, "orbit_height": 1.4}},
    "velocity": {
        "target": {
            "kind": "velocity",
            "position": [6.0, 3.0, 1.5],
            "velocity": [-0.4, 0.3, 0.05],
        }
    },
    "waypoints target": {
        "target": {
            "kind": "waypoints",
            "waypoints": [[0, 5, 3, 1.5], [2, 3, 5, 1.2], [4, 6, 1, 1.0]],
        }
    },
    "waypoint route": {
        "platform": {"kind": "waypoints", "waypoints": [[0, 0], [3, 1], [4, 4]]},
        "target": {"position": [3.0, 3.0, 1.5]},
    },
    "payload": {"model_error": {"payload_mass": 0.05, "payload_distance": 0.05}},
    "scaled model": {
        "model_error": {"mass_scale": [1.2, 0.8], "inertia_scale": [1.1, 0.9]}
    },
    "disturbance": {"disturbance": {"yaw_acceleration": 2.0, "yaw_frequency": 0.7}},
    "torque limits": {"actuators": {"limits": "urdf"}},
    "100 Hz": {"controller": {"rate": 100.0}},
    "behind, clamped": {"target": {"position": [-6.0, 0.5, 1.2]}},
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_tiago_targets_routes_and_conditions_are_the_reference_runs(case):
    assert_same_run(*_both("tiago", CASES[case]))


@pytest.mark.parametrize("case", ["orbit", "waypoint route", "disturbance"])
def test_pr2_targets_routes_and_conditions_are_the_reference_runs(case):
    assert_same_run(*_both("pr2", CASES[case]))


def test_a_target_out_of_reach_is_clamped_and_reported_alike():
    reference, fast = _both("tiago", CASES["behind, clamped"])
    assert reference.unreachable_time > 1.0
    assert fast.unreachable_time == reference.unreachable_time
