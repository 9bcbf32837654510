"""Closed loops with moving targets, other platform paths and real heads:
each against the linear error dynamics of Eq. 26 or an independent run."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.pointing import HeadPointingIK
from mobile_pointer.robot.spec import CONFIGS
from mobile_pointer.simulation import PointingSimulation

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _eq26_error(run, joint: str, until: float) -> float:
    """Largest gap between the logged error and Eq. 26's
    e(t) = (e0 + (e0' + lam e0) t) exp(-lam t), lam = K_v / 2, on [0, until]."""
    c = run.columns
    gains = run.schedule.at(0.0)
    kv = gains.pan.kv if joint == "pan" else gains.tilt.kv
    lam = kv / 2.0
    e0 = c[f"{joint}_error"][0]
    de0 = c[f"{joint}_rate"][0] - c[f"{joint}_rate_des"][0]
    t = c["t"]
    kept = t <= until
    predicted = (e0 + (de0 + lam * e0) * t[kept]) * np.exp(-lam * t[kept])
    return float(np.max(np.abs(c[f"{joint}_error"][kept] - predicted)))


def test_a_walker_is_tracked_with_the_linear_error_dynamics(robot):
    scenario = mp.load_scenario(EXAMPLES / "walker_circle.toml")
    data = scenario.as_dict()
    data["simulation"]["duration"] = 4.0
    data["arm"]["initial_position"] = [0.4, 0.1]
    run = mp.simulate(robot, mp.load_scenario(data))
    for joint in ("pan", "tilt"):
        assert _eq26_error(run, joint, 4.0) < 1e-6
    assert np.ptp(run.columns["target_x"]) > 1.0  # the target did move


def test_a_still_velocity_target_is_the_fixed_target_bit_for_bit(robot):
    fixed = mp.simulate(robot)
    still = mp.simulate(
        robot, mp.load_scenario({"target": {"kind": "velocity", "velocity": [0, 0, 0]}})
    )
    for column, values in fixed.columns.items():
        assert still.columns[column].tolist() == values.tolist(), column


@pytest.mark.parametrize("config", ["tiago.toml", "pr2.toml"])
def test_real_heads_track_with_the_linear_error_dynamics(config):
    scenario = mp.load_scenario(EXAMPLES / config)
    robot = mp.load_robot(scenario.robot.config)
    data = scenario.as_dict()
    data["simulation"]["duration"] = 3.0
    run = mp.simulate(robot, mp.load_scenario(data))
    summary = mp.summarize(run).to_json()
    assert summary["unreachable_time"] == 0.0 and summary["warnings"] == []
    for joint in ("pan", "tilt"):
        assert _eq26_error(run, joint, 3.0) < 1e-6
        assert summary["peak_torque"][joint] < getattr(robot.arm_limits, joint).effort


def test_the_paper_robot_through_the_general_ik_runs_the_same_loop(robot):
    scenario = mp.load_scenario({"simulation": {"duration": 3.0}})
    closed = PointingSimulation(robot, scenario)
    general = PointingSimulation(robot, scenario)
    general.parts = dataclasses.replace(
        general.parts, pointing=HeadPointingIK(robot, general.parts.target)
    )
    a, b = closed.run("optimal"), general.run("optimal")
    for column in ("pan", "tilt", "tau_pan", "tau_tilt", "pan_des", "tilt_des"):
        np.testing.assert_allclose(
            b.columns[column], a.columns[column], rtol=0, atol=1e-9
        )


@pytest.mark.parametrize(
    ("target", "what"),
    [((-6.0, 0.5, 1.2), "behind"), ((0.2158, 0.0, 5.0), "above")],
)
def test_tiago_out_of_reach_is_clamped_and_reported(target, what):
    robot = mp.load_robot("tiago")
    scenario = mp.load_scenario(
        {
            "target": {"position": list(target)},
            "platform": {
                "knot_times": [0.0],
                "right_wheel_speeds": [0.0],
                "left_wheel_speeds": [0.0],
            },
            "simulation": {"duration": 2.0, "gains": "optimal"},
        }
    )
    run = mp.simulate(robot, scenario)
    summary = mp.summarize(run).to_json()
    assert summary["unreachable_time"] == pytest.approx(2.0, abs=1e-12), what
    limits = robot.arm_limits
    held = (
        ("pan", limits.pan.upper if what == "behind" else None),
        ("tilt", limits.tilt.upper if what == "above" else None),
    )
    for joint, limit in held:
        if limit is not None:
            assert run.columns[f"{joint}_des"][-1] == pytest.approx(limit, abs=1e-12)


def _config(tmp_path, **changes):
    text = (CONFIGS / "tiago.toml").read_text()
    for key, value in changes.items():
        line = next(x for x in text.splitlines() if x.startswith(f"{key} ="))
        text = text.replace(line, f'{key} = "{value}"')
    path = tmp_path / "robot.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("changes", "named"),
    [
        ({"pan_joint": "neck_joint"}, "pan_joint"),
        ({"tilt_joint": "arm_1_joint"}, "tilt_joint"),
        ({"pointing_frame": "eye"}, "pointing_frame"),
    ],
)
def test_bad_robot_configs_exit_2_naming_the_key(tmp_path, changes, named):
    config = _config(tmp_path, **changes)
    out = tmp_path / "out"
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "mobile_pointer",
            "simulate",
            "--robot",
            str(config),
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 2, result.stderr
    assert named in result.stderr and not out.exists()
