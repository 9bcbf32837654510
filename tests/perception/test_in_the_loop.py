"""Perception in the closed loop (issue 24): each against something independent.

No camera is today's run bit for bit; a constant-velocity target seen at
30 Hz with 1 px noise is estimated within the filter's own steady-state
covariance (``scipy.linalg.solve_discrete_are``) and stays within pixels of
the image centre; a target faster than the head is lost and reported; the
camera's seed decides the files; RK45-fast runs the same ticks.
"""

from __future__ import annotations

import copy
import filecmp

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are
from support.paths import assert_same_run

import mobile_pointer as mp
from mobile_pointer.perception import process_noise, transition
from mobile_pointer.results import write_csv
from mobile_pointer.simulation import CSV_COLUMNS
from mobile_pointer.simulation.perceived import camera_model
from mobile_pointer.simulation.perceived_rows import PERCEPTION_COLUMNS

#: The IK's angles at t = 0 towards (5, 3, 2) m from the paper robot at the
#: origin [rad]: the camera sees the walker from the first frame.
AT_WALKER = [0.5404195002705842, 0.2598143905440296]
VELOCITY = (-0.3, 0.2, 0.0)
#: A walker at 30 Hz, 1 px noise, an RGB-D depth; the controller at 300 Hz.
WALKER = {
    "simulation": {"duration": 4.0, "output_rate": 60.0, "gains": "optimal"},
    "gains": {"horizon": 1.0},
    "controller": {"rate": 300.0},
    "target": {"kind": "velocity", "position": [5.0, 3.0, 2.0], "velocity": VELOCITY},
    "arm": {"initial_position": AT_WALKER},
    "camera": {"rate": 30.0, "pixel_noise": 1.0, "depth_noise": 0.001, "seed": 4},
    "estimator": {"kind": "constant_velocity", "acceleration_noise": 0.1},
}


def _scenario(changes: dict | None = None, method: str = "RK45") -> mp.Scenario:
    data = copy.deepcopy(WALKER)
    for section, table in (changes or {}).items():
        data.setdefault(section, {}).update(table)
    data["simulation"]["method"] = method
    return mp.load_scenario(data)


@pytest.fixture(scope="module")
def walker(robot):
    return mp.simulate(robot, _scenario())


@pytest.mark.parametrize("rate", [0.0, 300.0])
def test_no_camera_and_the_oracle_is_todays_run_bit_for_bit(robot, tmp_path, rate):
    base = {
        "simulation": {"duration": 1.5, "method": "RK45", "gains": "optimal"},
        "controller": {"rate": rate},
        "sensors": {"angle_noise": 1e-4 if rate else 0.0},
    }
    written = {
        **base,
        "camera": {"rate": 0.0, "pixel_noise": 3.0},
        "estimator": {"kind": "oracle"},
        "sensors": {**base["sensors"], "rates": "measured"},
    }
    today = mp.simulate(robot, mp.load_scenario(base))
    run = mp.simulate(robot, mp.load_scenario(written))
    assert run.perception is None and list(run.columns) == list(CSV_COLUMNS)
    for column, values in today.columns.items():
        np.testing.assert_array_equal(run.columns[column], values, err_msg=column)
    write_csv(today, tmp_path / "today.csv")
    write_csv(run, tmp_path / "run.csv")
    assert filecmp.cmp(tmp_path / "today.csv", tmp_path / "run.csv", shallow=False)
    assert "perception" not in mp.summarize(run).to_json()
    assert mp.summarize(run).to_json() == mp.summarize(today).to_json() | {
        "wall_time_s": mp.summarize(run).wall_time_s
    }


def _steady_state(robot, scenario, run, t):
    """The filter's prior steady-state covariance with R of a detection at t."""
    c = run.columns
    k = int(np.searchsorted(c["t"], t))
    camera = camera_model(robot, scenario)
    pose = np.array([[c[n][k] for n in ("x", "y", "heading", "pan", "tilt")]])
    frames = robot.pointing_frames(pose)
    target = np.array([c[f"target_{a}"][k] for a in "xyz"])
    point = camera.to_camera(frames.origin[0], frames.rotation[0], target)
    u, v = camera.project(point)
    rotation = camera.camera_rotation(frames.rotation[0])
    noise = rotation @ camera.covariance(float(u), float(v), point[2]) @ rotation.T
    dt, q = 1.0 / scenario.camera.rate, scenario.estimator.acceleration_noise
    f = transition("constant_velocity", dt)
    p = solve_discrete_are(
        f.T, np.eye(3, 6).T, process_noise("constant_velocity", dt, q), noise
    )
    across = rotation[:, :2]  # the image's u and v directions in the world
    pixel = camera.focal_length * np.sqrt(np.trace(across.T @ p[:3, :3] @ across))
    return np.sqrt(np.trace(p[3:, 3:])), pixel / point[2]


def test_a_walker_seen_at_30_hz_is_estimated_within_the_filters_covariance(
    robot, walker
):
    """Bounds from the filter's steady state, not from the run.

    The velocity's rms error after 3 s is under the steady-state prior σ
    sqrt(tr P_vv) of the DARE (the walker has no acceleration, so the
    filter's assumed q = 0.1 m²/s³ makes it an upper bound); the pixel
    error's rms after t_f is under the prior lateral σ of the position in
    pixels (f σ / z), its max under 4 times that.
    """
    scenario = _scenario()
    c = walker.columns
    velocity_bound, pixel_bound = _steady_state(robot, scenario, walker, 3.0)
    late = c["t"] >= 3.0
    error = np.column_stack([c[f"target_est_v{a}"] for a in "xyz"]) - VELOCITY
    velocity_rms = np.sqrt(np.mean(np.sum(error[late] ** 2, axis=1)))
    assert velocity_rms < velocity_bound  # measured 0.098 m/s < 0.197
    after = c["t"] >= walker.horizon
    pixel = c["pixel_error"][after]
    assert np.sqrt(np.mean(pixel**2)) < pixel_bound  # 0.66 px < 1.42 px
    assert np.max(pixel) < 4.0 * pixel_bound  # 1.50 px
    summary = mp.summarize(walker).to_json()["perception"]
    assert summary["in_view_fraction"] == 1.0
    assert summary["lost_time"] == 0.0 and summary["reacquisitions"] == 0
    assert summary["detections"] == summary["frames"] == 121  # 4 s at 30 Hz
    assert summary["pixel_error_rms_after_tf"] == pytest.approx(
        np.sqrt(np.mean(pixel**2))
    )
    assert list(walker.columns)[len(CSV_COLUMNS) :] == list(PERCEPTION_COLUMNS)


def test_a_target_faster_than_the_head_is_lost_and_reported(robot):
    """Past the pan's velocity limit (10 rad/s), with the URDF's torques."""
    scenario = _scenario(
        {
            "simulation": {"duration": 1.5},
            "gains": {"horizon": 0.5},
            "actuators": {"limits": "urdf"},
            "target": {"position": [3.0, -3.0, 1.0], "velocity": [0.0, 40.0, 0.0]},
            "arm": {"initial_position": [-0.7853981633974483, 0.12891727596934313]},
            "estimator": {"max_coast": 0.2},
        }
    )
    run = mp.simulate(robot, scenario)
    c = run.columns
    assert np.max(np.abs(c["pan_rate_des"])) > robot.arm_limits.pan.velocity  # 13.2
    summary = mp.summarize(run).to_json()["perception"]
    assert summary["in_view_fraction"] < 1.0  # measured 0.76
    assert summary["lost_time"] > 0.0  # 0.20 s
    assert summary["reacquisitions"] >= 1  # seen again as it goes away
    assert summary["detections"] < summary["frames"]
    assert np.any(c["target_lost"] == 1.0) and np.any(c["detected"] == 0.0)


def test_the_camera_seed_decides_the_files(robot, tmp_path, walker):
    short = {"simulation": {"duration": 1.0}, "gains": {"horizon": 0.5}}
    runs = {
        name: mp.simulate(robot, _scenario({**short, "camera": {**camera}}))
        for name, camera in (
            ("a", WALKER["camera"]),
            ("b", WALKER["camera"]),
            ("c", {**WALKER["camera"], "seed": 5}),
        )
    }
    for name, run in runs.items():
        write_csv(run, tmp_path / f"{name}.csv")
    assert filecmp.cmp(tmp_path / "a.csv", tmp_path / "b.csv", shallow=False)
    assert not filecmp.cmp(tmp_path / "a.csv", tmp_path / "c.csv", shallow=False)
    assert not np.array_equal(runs["a"].columns["u"], runs["c"].columns["u"])


def test_rk45_fast_runs_the_same_ticks(robot, walker):
    """The tick code is shared: the same run to the integrator's error."""
    changes = {
        "simulation": {"duration": 1.5},
        "camera": {**WALKER["camera"], "latency": 0.033, "dropout": 0.2},
        "sensors": {"angle_noise": 1e-4, "rates": "differentiated"},
    }
    reference = mp.simulate(robot, _scenario(changes, "RK45"))
    fast = mp.simulate(robot, _scenario(changes, "RK45-fast"))
    assert fast.method == "RK45-fast"
    assert np.any(reference.columns["detected"] == 0.0)  # the dropouts
    assert_same_run(reference, fast)  # the perception columns too


def test_position_only_pointing_drops_the_feedforward(robot, walker):
    """feedforward = false: the IK's target velocity is zero, the lag grows."""
    run = mp.simulate(robot, _scenario({"estimator": {"feedforward": False}}))
    rms = [
        mp.summarize(r).to_json()["perception"]["pixel_error_rms_after_tf"]
        for r in (walker, run)
    ]
    assert rms[1] > 5.0 * rms[0]  # measured 10.8 px against 0.66 px
