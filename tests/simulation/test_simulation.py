"""The closed loop: computed torque on the prescribed platform (Section 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.arm import arm_matrices

import mobile_pointer as mp
from mobile_pointer.control import PDGains
from mobile_pointer.motion import WheelDrive
from mobile_pointer.scenario import design_gains, resolve_scenario
from mobile_pointer.simulation import PointingSimulation


@pytest.fixture(scope="module")
def tight(robot):
    scenario = resolve_scenario(
        {"simulation": {"duration": 4.0, "rtol": 1e-11, "atol": 1e-13, "gains": "all"}}
    )
    simulation = PointingSimulation(robot, scenario)
    return {name: simulation.run(name) for name in scenario.gain_sets()}


@pytest.fixture(scope="module")
def paper(robot):
    scenario = resolve_scenario({})
    simulation = PointingSimulation(robot, scenario)
    return {name: simulation.run(name) for name in ("optimal", "riccati")}


def test_error_follows_eq_26(tight):
    """Exact model: e(t) = e0 (1 + lam t) exp(-lam t), since e'(0) = 0 (arm
    and platform start at rest)."""
    run = tight["optimal"]
    t = run.columns["t"]
    for joint, gains in (("pan", run.schedule.pan), ("tilt", run.schedule.tilt)):
        lam = gains.kv / 2
        error = run.columns[f"{joint}_error"]
        expected = error[0] * (1 + lam * t) * np.exp(-lam * t)
        np.testing.assert_allclose(error, expected, rtol=0, atol=1e-8)
        assert abs(error[0]) > 0.05  # a real initial error to remove


def test_riccati_error_follows_its_two_real_poles(tight):
    run = tight["riccati"]
    t = run.columns["t"]
    g = run.schedule.pan
    poles = np.roots([1.0, g.kv, g.kp])
    e0 = run.columns["pan_error"][0]
    # e = c1 exp(p1 t) + c2 exp(p2 t), e(0) = e0, e'(0) = 0.
    c = np.linalg.solve([[1.0, 1.0], poles], [e0, 0.0])
    expected = c[0] * np.exp(poles[0] * t) + c[1] * np.exp(poles[1] * t)
    np.testing.assert_allclose(run.columns["pan_error"], expected, atol=1e-8)


def test_errors_at_tf_are_admissible_with_the_optimal_gains(paper):
    """Both errors <= 0.005 rad at t_f = 1 s (Table 2) — the paper's claim."""
    run = paper["optimal"]
    assert max(abs(e) for e in run.error_at_tf) <= 0.005
    # The logged samples agree with the value at t_f (t_f is on the grid).
    k = int(np.argmin(np.abs(run.columns["t"] - run.horizon)))
    assert run.columns["pan_error"][k] == pytest.approx(run.error_at_tf[0], abs=1e-12)


def test_tracking_holds_after_tf_while_the_platform_turns(paper):
    """From 3 s on the platform turns both ways; the error stays tiny."""
    run = paper["optimal"]
    late = run.columns["t"] >= 3.0
    assert np.ptp(run.columns["heading"][late]) > 2.0  # it really turns
    assert np.ptp(run.columns["pan_des"][late]) > 2.0  # and the arm must follow
    assert np.max(np.abs(run.columns["pan_error"][late])) < 1e-6
    assert np.max(np.abs(run.columns["tilt_error"][late])) < 1e-6


def test_riccati_starts_with_far_higher_torques(paper):
    optimal, riccati = paper["optimal"].columns, paper["riccati"].columns
    ratio = abs(riccati["tau_pan"][0]) / abs(optimal["tau_pan"][0])
    assert ratio > 4.0
    # ... and its slow closed-loop pole misses the t_f tolerance on pan.
    assert abs(paper["riccati"].error_at_tf[0]) > 0.005


def test_logged_torques_satisfy_the_equations_of_motion(robot, paper):
    """M_M q'' + h_M = tau, with the hand-derived model (not the one that made
    the torques), at every logged sample."""
    for run in paper.values():
        c = run.columns
        for k in range(0, len(c["t"]), 25):
            heading = c["heading"][k]
            cs, sn = math.cos(heading), math.sin(heading)
            speed, yaw_rate = c["speed"][k], c["yaw_rate"][k]
            state = mp.PlatformTrajectory(
                WheelDrive(
                    mp.default_wheel_speed_profile(),
                    robot.parameters.wheel_radius,
                    robot.parameters.track,
                )
            ).state(c["t"][k])
            q = np.array([c["x"][k], c["y"][k], heading, c["pan"][k], c["tilt"][k]])
            v = np.array(
                [speed * cs, speed * sn, yaw_rate, c["pan_rate"][k], c["tilt_rate"][k]]
            )
            a = np.array([*state.acceleration_in_world, state.yaw_acceleration])
            m, h = arm_matrices(robot, q, v, a, method="analytic")
            tau = m @ [c["pan_acc"][k], c["tilt_acc"][k]] + h
            np.testing.assert_allclose(
                tau, [c["tau_pan"][k], c["tau_tilt"][k]], rtol=1e-9, atol=1e-9
            )


def test_still_platform_steady_torques_are_gravity(robot):
    """At rest and on target, the tilt motor holds M2 g C cos(tilt), pan none."""
    scenario = resolve_scenario(
        {
            "platform": {
                "knot_times": [0.0],
                "right_wheel_speeds": [0.0],
                "left_wheel_speeds": [0.0],
            },
            "target": {"position": [3.0, 4.0, 2.0]},
            "simulation": {"duration": 3.0, "gains": "optimal"},
        }
    )
    run = PointingSimulation(robot, scenario).run("optimal")
    p = robot.parameters
    tilt = run.columns["tilt"][-1]
    assert run.columns["tau_tilt"][-1] == pytest.approx(
        p.arm_mass * p.gravity * p.arm_com_distance * math.cos(tilt), rel=1e-6
    )
    assert abs(run.columns["tau_pan"][-1]) < 1e-6


def test_moving_platform_torques_depart_from_gravity(paper, robot):
    """...and follow the platform's motion: during the turns they differ."""
    c = paper["optimal"].columns
    p = robot.parameters
    gravity = p.arm_mass * p.gravity * p.arm_com_distance * np.cos(c["tilt"])
    late = c["t"] >= 3.0
    assert np.max(np.abs(c["tau_tilt"][late] - gravity[late])) > 0.02
    assert np.max(np.abs(c["tau_pan"][late])) > 0.2


def test_analytic_controller_model_gives_the_same_run(robot):
    scenario = resolve_scenario(
        {"simulation": {"duration": 2.0}, "arm": {"controller_model": "analytic"}}
    )
    analytic = PointingSimulation(robot, scenario).run("optimal")
    pinocchio = PointingSimulation(
        robot, resolve_scenario({"simulation": {"duration": 2.0}})
    ).run("optimal")
    np.testing.assert_allclose(
        analytic.columns["pan"], pinocchio.columns["pan"], atol=1e-9
    )


def test_finite_horizon_gains_go_to_zero_at_tf(tight):
    run = tight["riccati_finite"]
    assert run.schedule.time_varying
    zero = mp.Joints(PDGains(0.0, 0.0), PDGains(0.0, 0.0))
    assert run.schedule.at(1.0) == zero
    # Without feedback after t_f the error is no longer driven to zero.
    after = run.columns["t"] > 1.5
    assert np.max(np.abs(run.columns["pan_error"][after])) > 0.005


def test_runs_record_their_cost(robot, monkeypatch):
    """rhs_evaluations is the number of calls the right-hand side really saw
    (counted by wrapping it), and wall_time_s lies within the time the whole
    run took."""
    import time

    from mobile_pointer.simulation.closed_loop import ClosedLoop

    calls = []
    original = ClosedLoop.rhs

    def counted(self, t, state):
        calls.append(t)
        return original(self, t, state)

    monkeypatch.setattr(ClosedLoop, "rhs", counted)
    # RK45 named: "auto" could take the compiled path, which has no ClosedLoop.
    scenario = resolve_scenario(
        {"simulation": {"duration": 2.0, "gains": "optimal", "method": "RK45"}}
    )
    simulation = PointingSimulation(robot, scenario)
    start = time.perf_counter()
    run = simulation.run("optimal")
    elapsed = time.perf_counter() - start
    assert run.rhs_evaluations == len(calls) > 100
    assert 0.0 < run.wall_time_s <= elapsed
    assert min(calls) == 0.0 and max(calls) == pytest.approx(2.0, abs=1e-12)


def test_target_on_the_pan_axis_is_a_scenario_error(robot):
    scenario = resolve_scenario({"target": {"position": [0.0, 0.0, 5.0]}})
    with pytest.raises(mp.ScenarioError, match="target.position"):
        PointingSimulation(robot, scenario)


def test_initial_tilt_outside_the_limits_is_named(robot):
    scenario = resolve_scenario({"arm": {"initial_position": [0.0, 2.0]}})
    with pytest.raises(mp.ScenarioError, match=r"arm.initial_position\[1\].*-0.5"):
        PointingSimulation(robot, scenario)


def test_design_gains_for_each_set():
    scenario = resolve_scenario({})
    assert design_gains(scenario, "optimal").at(0.0).pan.kp == pytest.approx(
        58.9305, rel=1e-5
    )
    assert not design_gains(scenario, "riccati").time_varying


def test_pan_turns_the_short_way_round(robot):
    """Pan at -3 rad, target at azimuth +3 rad: the arm turns 0.28 rad across
    +-pi, not 6 rad the long way (the wrapped error of Eq. 21)."""
    azimuth = 3.0
    scenario = resolve_scenario(
        {
            "platform": {
                "knot_times": [0.0],
                "right_wheel_speeds": [0.0],
                "left_wheel_speeds": [0.0],
            },
            "target": {
                "position": [
                    10 * math.cos(azimuth),
                    10 * math.sin(azimuth),
                    robot.parameters.pivot_height,
                ]
            },
            "arm": {"initial_position": [-3.0, 0.0]},
            "simulation": {"duration": 2.0, "gains": "optimal"},
        }
    )
    run = PointingSimulation(robot, scenario).run("optimal")
    pan = run.columns["pan"]
    assert np.max(np.abs(pan - (-3.0))) < 0.3  # never far from where it began
    assert abs(mp.wrap_angle(pan[-1] - azimuth)) < 1e-6  # and on target


def test_unreachable_tilt_is_clamped_not_refused(robot):
    """A target below the tilt range runs (issue 11); the time is reported.

    tests/simulation/test_conditions.py checks the clamp and the time.
    """
    scenario = resolve_scenario({"target": {"position": [0.3, 0.3, 0.0]}})
    run = PointingSimulation(robot, scenario).run("optimal")
    assert mp.summarize(run).to_json()["unreachable_time"] > 0.0


def test_torques_are_reported_against_the_urdf_effort_limits(robot, paper):
    import xml.etree.ElementTree as ET

    from mobile_pointer.robot import default_urdf_path

    joints = {j.get("name"): j for j in ET.parse(default_urdf_path()).iter("joint")}
    for run in paper.values():
        summary = mp.summarize(run).to_json()
        for joint in ("pan", "tilt"):
            limit = float(joints[joint].find("limit").get("effort"))
            assert summary["effort_limit"][joint] == limit
            peak = np.max(np.abs(run.columns[f"tau_{joint}"]))
            assert summary["over_effort_limit"][joint] == bool(peak > limit)
    # The paper's point: the Riccati start exceeds what the pan motor gives.
    assert mp.summarize(paper["riccati"]).over_effort_limit.pan
    assert not mp.summarize(paper["optimal"]).over_effort_limit.pan


def test_paper_worst_case_misses_the_tolerance_with_its_own_gains(robot):
    """Erratum E25: designed for e0 = pi ("pointing in opposition"), the
    optimal gains leave e0 (1 + lam) exp(-lam) at t_f (Eq. 26) - over 0.005 rad
    for |e0| above about 1.24 rad."""
    e0 = 3.0  # nearly opposite, on a still platform
    scenario = resolve_scenario(
        {
            "platform": {
                "knot_times": [0.0],
                "right_wheel_speeds": [0.0],
                "left_wheel_speeds": [0.0],
            },
            "target": {"position": [10.0, 0.0, robot.parameters.pivot_height]},
            "arm": {"initial_position": [-e0, 0.0]},
            "simulation": {
                "duration": 1.5,
                "gains": "optimal",
                "rtol": 1e-10,
                "atol": 1e-12,
            },
        }
    )
    run = PointingSimulation(robot, scenario).run("optimal")
    lam = run.schedule.pan.kv / 2
    predicted = e0 * (1 + lam) * math.exp(-lam)
    assert abs(run.error_at_tf[0]) == pytest.approx(predicted, rel=1e-7)
    assert abs(run.error_at_tf[0]) > 0.005
    assert 0.005 / ((1 + lam) * math.exp(-lam)) == pytest.approx(1.24, abs=0.01)
