"""simulation.method = "RK45-fast" (the compiled loop) against the reference
path: scipy's solve_ivp RK45 on ClosedLoop (CRBA + RNEA controller, ABA +
M^-1 plant), on the same steps and adaptively."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import RK45
from support.paths import assert_same_run as _assert_same_run

import mobile_pointer as mp
from mobile_pointer.control import controller_for_law
from mobile_pointer.scenario import design_gains
from mobile_pointer.simulation import ClosedLoop, PointingSimulation
from mobile_pointer.simulation.fast import FastLoop, loop_table

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
MOVING = {
    "velocity": {
        "kind": "velocity",
        "position": [6.0, 3.0, 2.0],
        "velocity": [-0.4, 0.3, 0.1],
    },
    "orbit": {"kind": "orbit", "orbit_radius": 4.0, "orbit_angular_speed": 0.3},
    "waypoints": {
        "kind": "waypoints",
        "waypoints": [[0, 5, 3, 2], [4, 2, 6, 3], [10, 8, 2, 1]],
    },
}


def _both(robot, changes, gains="optimal"):
    runs = {}
    for method in ("RK45", "RK45-fast"):
        data = {
            **changes,
            "simulation": {**changes.get("simulation", {}), "method": method},
        }
        runs[method] = mp.simulate(robot, mp.load_scenario(data), gains)
    return runs["RK45"], runs["RK45-fast"]


@pytest.mark.parametrize("gains", ["optimal", "riccati"])
def test_the_paper_run_is_the_reference_run(robot, gains):
    """Measured: 8e-12 rad in pan (optimal), the same 1904 evaluations."""
    reference, fast = _both(robot, {}, gains)
    _assert_same_run(reference, fast)
    assert fast.rhs_evaluations == {"optimal": 1904, "riccati": 5708}[gains]


def test_steps_kept_in_small_chunks_give_the_same_run(robot, monkeypatch):
    from mobile_pointer.simulation.fast import driver

    scenario = mp.load_scenario({"simulation": {"method": "RK45-fast"}})
    whole = mp.simulate(robot, scenario)
    monkeypatch.setattr(driver, "_CHUNK", 7)
    chunked = mp.simulate(robot, scenario)
    assert chunked.rhs_evaluations == whole.rhs_evaluations
    for column, values in whole.columns.items():
        np.testing.assert_array_equal(chunked.columns[column], values, column)


def test_a_gain_set_it_does_not_cover_is_refused_before_any_runs(robot):
    scenario = mp.load_scenario({"simulation": {"method": "RK45-fast", "gains": "all"}})
    simulation = PointingSimulation(robot, scenario)
    with pytest.raises(mp.ScenarioError, match="finite-horizon gains"):
        simulation.require_affordable(scenario.gain_sets())


@pytest.mark.parametrize("kind", sorted(MOVING))
def test_moving_targets_are_the_reference_runs(robot, kind):
    _assert_same_run(*_both(robot, {"target": MOVING[kind]}))


CONDITIONS = {
    # the uncompensated payload sags the tilt onto its lower stop (held
    # there), and without the stops 0.25 rad past it
    "payload": {"model_error": {"payload_mass": 1.5}},
    "payload without stops": {
        "model_error": {"payload_mass": 1.5},
        "arm": {"joint_stops": False},
    },
    "scaled model": {
        "model_error": {"mass_scale": [1.2, 0.8], "inertia_scale": [1.1, 0.9]}
    },
    "disturbance": {"disturbance": {"yaw_acceleration": 2.0, "yaw_frequency": 0.7}},
}


@pytest.mark.parametrize("name", sorted(CONDITIONS))
def test_model_error_and_disturbance_are_the_reference_runs(robot, name):
    _assert_same_run(*_both(robot, CONDITIONS[name]))


def test_saturated_torques_are_the_reference_run(robot):
    """Riccati gains ask 37 N m at the start; the URDF allows 30."""
    reference, fast = _both(robot, {"actuators": {"limits": "urdf"}}, "riccati")
    assert np.max(np.abs(reference.columns["tau_pan"])) > 30.0
    assert np.max(np.abs(reference.columns["tau_pan_applied"])) == 30.0
    _assert_same_run(reference, fast)


DISCRETE = {
    "100 Hz": {"controller": {"rate": 100.0}},
    "1 kHz, 2 ms latency": {
        "controller": {"rate": 1000.0, "latency": 0.002},
        "simulation": {"duration": 3.0},
        "gains": {"horizon": 3.0},
    },
    "sensors": {
        "controller": {"rate": 500.0},
        "sensors": {
            "encoder_counts": 4096,
            "angle_noise": 1e-4,
            "rate_noise": 1e-3,
            "platform_noise": 0.01,
            "seed": 3,
        },
    },
    "PD + gravity, analytic model": {
        "controller": {"rate": 200.0, "law": "pd_gravity"},
        "arm": {"controller_model": "analytic"},
    },
}


@pytest.mark.parametrize("name", sorted(DISCRETE))
def test_discrete_control_is_the_reference_run(robot, name):
    """Ticks in Python on both paths (the same sensors, IK and law); between
    them only the plant, compiled: the same evaluations, 1e-16 rad."""
    _assert_same_run(*_both(robot, DISCRETE[name]))


def test_finite_horizon_gains_at_a_rate_and_saturation(robot):
    changes = {"controller": {"rate": 200.0}, "actuators": {"limits": "urdf"}}
    _assert_same_run(*_both(robot, changes, "riccati_finite"))


@pytest.mark.parametrize("method", ["RK45", "RK45-fast"])
def test_an_unstable_rate_is_refused_alike_on_both_paths(robot, method):
    """Below the sampled PD's stability limit (7.7 Hz, tests/control)."""
    scenario = mp.load_scenario(
        {"controller": {"rate": 5.0}, "simulation": {"method": method}}
    )
    with pytest.raises(mp.ScenarioError) as info:
        mp.simulate(robot, scenario)
    assert info.value.name == "controller.rate"
    assert "rad/s at t = " in str(info.value)


def test_a_waypoint_route_is_the_reference_run(robot):
    route = {"kind": "waypoints", "waypoints": [[0, 0], [3, 1], [4, 4], [1, 6]]}
    changes = {"platform": route, "target": {"position": [3.0, 3.0, 2.0]}}
    _assert_same_run(*_both(robot, changes))


def test_a_recorded_route_is_the_reference_run_to_the_integrators_error(
    robot, tmp_path
):
    """The smoothed record's third derivative jumps at every record, so last
    bits change the steps: at rtol 1e-7 the two paths take 10004 and 10340
    evaluations and differ by 2e-6 rad, each as far from a tight solution.
    At rtol 1e-11 they agree to 7e-10 rad (over 10 s; 4 s here)."""
    lines = (EXAMPLES / "recorded_route.csv").read_text().splitlines()
    record = tmp_path / "route.csv"  # every 4th record: quicker to smooth
    record.write_text("\n".join(lines[:1] + lines[1::4]) + "\n")
    route = {"kind": "csv", "csv": str(record)}
    changes = {
        "platform": route,
        "target": {"position": [3.0, 3.0, 2.0]},
        "simulation": {"rtol": 1e-11, "atol": 1e-13, "duration": 4.0},
        "gains": {"horizon": 4.0},
    }
    reference, fast = _both(robot, changes)
    for column in ("pan", "tilt"):
        difference = np.max(np.abs(fast.columns[column] - reference.columns[column]))
        assert difference < 1e-8, column
    for column in ("x", "y", "heading", "speed", "pan_des", "tilt_des", "target_x"):
        np.testing.assert_allclose(
            fast.columns[column], reference.columns[column], rtol=1e-12, atol=1e-12
        )


def test_a_target_out_of_range_is_clamped_as_on_the_reference(robot):
    reference, fast = _both(robot, {"target": {"position": [3.0, 1.0, -2.5]}})
    assert reference.unreachable_time > 1.0
    _assert_same_run(reference, fast)


def _replay(rhs, steps: np.ndarray, y0) -> np.ndarray:
    """scipy's RK45 tableau (RK45.A, B, C, P) on given steps: the step rows
    (t, h, y, Q) a reference integration on exactly those steps gives."""
    rows = []
    y = np.asarray(y0, dtype=float)
    for t, h in steps[:, :2]:
        K = np.zeros((7, 4))
        K[0] = rhs(t, y)
        for s in range(1, 6):
            K[s] = rhs(t + RK45.C[s] * h, y + h * K[:s].T @ RK45.A[s, :s])
        y_new = y + h * K[:6].T @ RK45.B
        K[6] = rhs(t + h, y_new)
        rows.append([t, h, *y, *(K.T @ RK45.P).ravel()])
        y = y_new
    return np.array(rows)


def test_on_the_same_steps_the_trajectories_agree_to_1e_9_rad(robot):
    """The fast path's own steps replayed on the reference loop: only the
    right-hand sides' rounding differs."""
    scenario = mp.load_scenario({"target": MOVING["orbit"]})
    parts = PointingSimulation(robot, scenario).parts
    schedule = design_gains(scenario, "optimal")
    table = loop_table(
        parts.platform,
        parts.target,
        robot.parameters.pivot_height,
        schedule.at(0.0),
        parts.limits,
    )
    fast = FastLoop(robot.model).integrate(table, 10.0, np.zeros(4), 1e-7, 1e-9)
    law = controller_for_law("computed_torque", parts.controller_dynamics, schedule)
    loop = ClosedLoop(parts.platform, parts.pointing, law, parts.plant, parts.limits)
    replayed = _replay(lambda t, y: loop.rhs(t, y), fast.steps, np.zeros(4))
    times = np.linspace(0.0, 10.0, 1001)
    reference = type(fast)(replayed, 0)(times)
    # The dense output itself checked against scipy's formula on one step.
    t, h = replayed[100, :2]
    x = 0.37
    q = replayed[100, 6:].reshape(4, 4)
    expected = replayed[100, 2:6] + h * q @ np.cumprod(np.full(4, x))
    np.testing.assert_allclose(type(fast)(replayed, 0)(t + x * h), expected, atol=1e-15)
    difference = np.max(np.abs(fast(times)[:2] - reference[:2]))
    assert difference < 1e-9
    assert np.max(np.abs(fast.steps[:, 2:6] - replayed[:, 2:6])) < 1e-9


@pytest.mark.parametrize(
    ("changes", "named"),
    [
        (
            {"controller": {"law": "pd_gravity"}},
            "controller.law = 'pd_gravity'",
        ),
        ({"simulation": {"gains": "riccati_finite"}}, "finite-horizon gains"),
        ({"arm": {"controller_model": "analytic"}}, "controller_model = 'analytic'"),
    ],
)
def test_the_fast_path_refuses_what_it_does_not_cover(robot, changes, named):
    simulation = {**changes.pop("simulation", {}), "method": "RK45-fast"}
    scenario = mp.load_scenario({**changes, "simulation": simulation})
    with pytest.raises(mp.ScenarioError) as info:
        gains = scenario.simulation.gains
        mp.simulate(robot, scenario, "optimal" if gains == "both" else gains)
    assert info.value.name == "simulation.method"
    assert "'RK45'" in str(info.value)
    assert named in str(info.value)


@pytest.mark.parametrize("method", ["RK45", "RK45-fast"])
def test_a_target_crossing_the_pan_axis_is_named_on_both_paths(robot, method):
    """A still platform; the target flies through the pan axis at t = 1 s."""
    scenario = mp.load_scenario(
        {
            "platform": {
                "knot_times": [0.0],
                "right_wheel_speeds": [0.0],
                "left_wheel_speeds": [0.0],
            },
            "target": {
                "kind": "velocity",
                "position": [1.0, 0.0, 3.0],
                "velocity": [-1.0, 0.0, 0.0],
            },
            "simulation": {"method": method, "duration": 2.0},
            "gains": {"horizon": 2.0},
        }
    )
    with pytest.raises(mp.ScenarioError) as info:
        mp.simulate(robot, scenario)
    assert info.value.name == "target.position"
    assert "at t = 1 s" in str(info.value)
