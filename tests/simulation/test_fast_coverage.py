"""Every scenario key has a decision of the compiled path, and it holds.

For each leaf key of the scenario: a valid value other than the default
(every other choice of a choice key), on a short run, with what else the
value needs to mean something (a ``velocity`` needs ``kind = "velocity"``, a
latency a controller rate). RK45-fast then either refuses naming
``simulation.method``, or gives the RK45 run to the integrator's error.
A key added to the scenario without an entry in ``COVERAGE`` (and here,
without a value) fails the first two tests.
"""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path
from typing import Any

import pytest
from support.paths import assert_same_run

import mobile_pointer as mp
from mobile_pointer.keys import Bound, Choice, Real, Reals, leaf_keys
from mobile_pointer.scenario import Scenario, resolve_scenario, set_dotted
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.simulation.fast.coverage import COVERAGE

DEFAULTS = leaf_keys(Scenario())
#: Every run is short: 2 s, the gains' t_f 1 s, 50 rows a second.
SHORT = {
    "simulation": {"duration": 2.0, "output_rate": 50.0, "gains": "optimal"},
    "gains": {"horizon": 1.0},
}
RATE = {"controller": {"rate": 100.0}}
VELOCITY = {"target": {"kind": "velocity", "position": [5.0, 3.0, 2.0]}}
ORBIT = {"target": {"kind": "orbit"}}
WAYPOINTS = {
    "target": {"kind": "waypoints", "waypoints": [[0, 4, 2, 3], [3, 5, -1, 2]]}
}
ROUTE = {"platform": {"kind": "waypoints", "waypoints": [[0, 0], [3, 1], [4, 4]]}}
RECORD = "t,x,y,heading\n" + "".join(
    f"{k * 0.1:.1f},{k * 0.05:.3f},0.0,0.0\n" for k in range(30)
)
#: A gentle sea: roll, pitch and heave on the level route (a rolling base).
WAVES = {
    "platform": {
        "attitude": {
            "kind": "waves",
            "roll_amplitude": 0.05,
            "roll_period": 4.0,
            "pitch_amplitude": 0.02,
            "pitch_period": 3.0,
            "heave_amplitude": 0.1,
            "heave_period": 5.0,
        }
    }
}
ATTITUDE_LOG = str(Path(__file__).resolve().parents[1] / "support" / "attitude.csv")
PAYLOAD = {"model_error": {"payload_mass": 1.5}}
#: The plant without joint stops (the payload's tilt then sags past its stop).
NO_STOPS = {"arm": {"joint_stops": False}}
DISTURBED = {"disturbance": {"yaw_acceleration": 2.0, "yaw_frequency": 0.7}}
#: A walker the camera sees from t = 0 (the arm starts pointing at it), at
#: 50 frames/s with 1 px noise, estimated at a 100 Hz controller's ticks.
SEEN = {
    **RATE,
    "target": {
        "kind": "velocity",
        "position": [5.0, 3.0, 2.0],
        "velocity": [-0.3, 0.2, 0],
    },
    "arm": {"initial_position": [0.5404195002705842, 0.2598143905440296]},
    "camera": {"rate": 50.0, "pixel_noise": 1.0, "depth_noise": 0.001},
    "estimator": {"kind": "constant_velocity"},
}
SEEN_CA = {**SEEN, "estimator": {"kind": "constant_acceleration"}}
DIFFERENTIATED = {**RATE, "sensors": {"rates": "differentiated"}}

#: Values the generic rule below would not make meaningful: (value, context).
VALUES: dict[str, list[tuple[Any, dict[str, Any]]]] = {
    "robot.config": [
        ("tiago", {"target": {"position": [5.0, 3.0, 1.0]}}),
        ("pr2", {"target": {"position": [4.0, -3.0, 1.2]}}),
    ],
    "target.kind": [
        ("velocity", VELOCITY),
        ("orbit", {}),
        ("waypoints", WAYPOINTS),
        ("csv", {"target": {"csv": "target.csv"}}),
    ],
    "target.position": [([5.0, 3.0, 2.0], {})],
    "target.velocity": [([-0.5, 0.2, 0.1], VELOCITY)],
    "target.orbit_centre": [([1.0, 2.0], ORBIT)],
    "target.orbit_radius": [(4.0, ORBIT)],
    "target.orbit_height": [(2.5, ORBIT)],
    "target.orbit_angular_speed": [(0.5, ORBIT)],
    "target.orbit_phase": [(0.3, ORBIT)],
    "target.waypoints": [
        ([[0, 5, 3, 2], [2, 2, 6, 3]], {"target": {"kind": "waypoints"}})
    ],
    "target.csv": [("target.csv", {"target": {"kind": "csv"}})],
    "platform.kind": [
        ("waypoints", ROUTE),
        ("csv", {"platform": {"csv": "route.csv"}}),
    ],
    "platform.initial_pose": [([1.0, 2.0, 0.5], {})],
    "platform.knot_times": [
        (
            [0.0, 1.0],
            {"platform": {"right_wheel_speeds": [0, 5], "left_wheel_speeds": [0, 4]}},
        )
    ],
    "platform.right_wheel_speeds": [
        ([0.0, 5.0], {"platform": {"knot_times": [0, 1], "left_wheel_speeds": [0, 4]}})
    ],
    "platform.left_wheel_speeds": [
        ([0.0, 4.0], {"platform": {"knot_times": [0, 1], "right_wheel_speeds": [0, 5]}})
    ],
    "platform.waypoints": [
        ([[0, 0], [2, 2], [4, 1]], {"platform": {"kind": "waypoints"}})
    ],
    "platform.top_speed": [(0.8, ROUTE)],
    "platform.acceleration_limit": [(0.4, ROUTE)],
    "platform.lateral_acceleration_limit": [(0.4, ROUTE)],
    "platform.csv": [("route.csv", {"platform": {"kind": "csv"}})],
    "platform.max_side_slip": [
        (0.04, {"platform": {"kind": "csv", "csv": "route.csv"}})
    ],
    "platform.attitude.kind": [
        ("waves", WAVES),
        ("csv", {"platform": {"attitude": {"csv": ATTITUDE_LOG}}}),
    ],
    **{
        f"platform.attitude.{name}": [(value, WAVES)]
        for name, value in (
            ("roll_amplitude", 0.08),
            ("roll_period", 5.0),
            ("roll_phase", 0.4),
            ("pitch_amplitude", 0.03),
            ("pitch_period", 2.5),
            ("pitch_phase", 0.2),
            ("heave_amplitude", 0.2),
            ("heave_period", 4.0),
            ("heave_phase", 0.3),
            ("centre_height", -1.5),
        )
    },
    "platform.attitude.csv": [
        (ATTITUDE_LOG, {"platform": {"attitude": {"kind": "csv"}}})
    ],
    **{
        f"sensors.{name}": [(value, {**WAVES, **RATE})]
        for name, value in (
            ("attitude_noise", 1e-3),
            ("heave_noise", 0.01),
            ("gyro_noise", 1e-3),
            ("imu_rate", 50.0),
        )
    },
    "controller.base_rotation_feedforward": [("none", WAVES)],
    "arm.initial_position": [([0.3, 0.1], {})],
    "arm.initial_velocity": [([0.2, -0.1], {})],
    "arm.joint_stops": [(False, {})],
    "arm.controller_model": [("analytic", {}), ("analytic", RATE)],
    "gains.horizon": [(1.5, {})],
    "gains.design_initial_error": [([1.0, 1.0], {})],
    "gains.design_initial_error_rate": [([0.1, 0.1], {})],
    "simulation.gains": [
        ("riccati", {}),
        ("riccati_finite", {}),
        ("riccati_finite", RATE),
        ("both", {}),
        ("all", RATE),
    ],
    "simulation.duration": [(2.5, {})],
    "simulation.method": [],  # the key the test compares on
    "simulation.rtol": [(1e-8, {})],
    "simulation.atol": [(1e-10, {})],
    "simulation.output_rate": [(40.0, {})],
    "actuators.limits": [("urdf", {"simulation": {"gains": "riccati"}})],
    "controller.law": [
        ("computed_torque_fixed_platform", {}),
        ("pd_gravity", {}),
        ("pd_gravity", RATE),
    ],
    "controller.rate": [(100.0, {})],
    "controller.latency": [(0.02, RATE)],
    "sensors.seed": [(3, {**RATE, "sensors": {"angle_noise": 1e-4}})],
    "sensors.encoder_counts": [(4096, RATE)],
    "sensors.angle_noise": [(1e-4, RATE)],
    "sensors.rate_noise": [(1e-3, RATE)],
    "sensors.platform_noise": [(0.01, RATE)],
    "model_error.mass_scale": [([1.2, 0.8], {})],
    "model_error.inertia_scale": [([1.1, 0.9], {})],
    "model_error.payload_mass": [(1.5, {}), (1.5, NO_STOPS)],  # the tilt sags
    "model_error.payload_distance": [(0.2, PAYLOAD), (0.2, {**PAYLOAD, **NO_STOPS})],
    "disturbance.yaw_acceleration": [(2.0, DISTURBED)],
    "disturbance.yaw_frequency": [(0.7, DISTURBED)],
    "sensors.rates": [("differentiated", RATE)],
    "sensors.rate_cutoff": [(30.0, DIFFERENTIATED)],
    "camera.rate": [(50.0, RATE), (25.0, SEEN)],
    "camera.latency": [(0.03, SEEN)],
    "camera.image_size": [([320.0, 240.0], SEEN)],
    "camera.focal_length": [(400.0, SEEN)],
    "camera.pixel_noise": [(2.0, SEEN)],
    "camera.depth_noise": [(0.002, SEEN)],
    "camera.dropout": [(0.3, SEEN)],
    "camera.seed": [(3, SEEN)],
    "estimator.kind": [
        ("constant_velocity", {**SEEN, "estimator": {}}),
        ("constant_acceleration", {**SEEN, "estimator": {}}),
    ],
    "estimator.acceleration_noise": [(0.5, SEEN)],
    "estimator.position_std": [(0.05, SEEN)],
    "estimator.velocity_std": [(0.5, SEEN)],
    "estimator.acceleration_std": [(0.5, SEEN_CA)],
    "estimator.max_coast": [
        (0.05, {**SEEN, "camera": {**SEEN["camera"], "dropout": 0.6}})
    ],
    "estimator.feedforward": [(False, SEEN)],
}


def _generic(name: str) -> list[tuple[Any, dict[str, Any]]]:
    """Another valid value: the other choices, or a number moved by a quarter."""
    spec, default = DEFAULTS[name]
    if isinstance(spec, Choice):
        return [(option, {}) for option in spec.options if option != default]
    bounds: Bound | tuple[Bound, ...]
    if isinstance(spec, Real):
        return [(_moved(default, spec.bound), {})]
    if isinstance(spec, Reals) and spec.names:
        bounds = spec.bounds
        each = bounds if isinstance(bounds, tuple) else (bounds,) * len(default)
        return [([_moved(v, b) for v, b in zip(default, each, strict=True)], {})]
    raise AssertionError(f"{name}: give a value in VALUES")


def _moved(value: float, bound: Bound) -> float:
    moved = 1.25 * value if value else bound.low or 0.1 * bound.high
    assert bound.holds(moved)
    return moved


def _cases() -> list[tuple[str, Any, dict[str, Any]]]:
    cases = []
    for name in DEFAULTS:
        for value, context in VALUES.get(name, None) or (
            [] if name in VALUES else _generic(name)
        ):
            cases.append((name, value, context))
    return cases


def _merge(base: dict[str, Any], extra: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(base)
    for section, table in extra.items():
        out.setdefault(section, {}).update(table)
    return out


def test_every_scenario_key_has_a_decision():
    assert set(COVERAGE) == set(DEFAULTS)


def test_every_scenario_key_has_a_case():
    assert {name for name, _, _ in _cases()} == set(DEFAULTS) - {"simulation.method"}


def _runs(data: dict[str, Any], method: str, source: str) -> dict[str, mp.Run]:
    scenario = resolve_scenario(set_dotted(data, "simulation.method", method), source)
    simulation = PointingSimulation(mp.robot_for(scenario), scenario)
    simulation.require_affordable(scenario.gain_sets())
    return {name: simulation.run(name) for name in scenario.gain_sets()}


@pytest.mark.parametrize(
    ("name", "value", "context"),
    _cases(),
    ids=[f"{n}={v!r}{'+' if c else ''}" for n, v, c in _cases()],
)
def test_the_compiled_path_runs_or_refuses_every_key(tmp_path, name, value, context):
    (tmp_path / "target.csv").write_text("t,x,y,z\n0,4,2,3\n1,5,1,2\n2,3,4,3\n")
    (tmp_path / "route.csv").write_text(RECORD)
    data = set_dotted(_merge(SHORT, context), name, value)
    source = str(tmp_path / "scenario.toml")
    reference = _runs(data, "RK45", source)
    try:
        fast = _runs(data, "RK45-fast", source)
    except mp.ScenarioError as refusal:
        assert refusal.name == "simulation.method", refusal
        assert "does not cover" in str(refusal)  # what it lacks, before the run
        return
    assert fast.keys() == reference.keys()
    for gains, run in reference.items():
        assert_same_run(run, fast[gains])


def test_a_key_without_a_decision_is_refused(monkeypatch, robot):
    """The whitelist: a key the compiled loop does not know is not run on it."""
    from mobile_pointer.simulation.fast import coverage

    monkeypatch.delitem(coverage.COVERAGE, "disturbance.yaw_frequency")
    scenario = mp.load_scenario(
        _merge(
            SHORT,
            {**DISTURBED, "simulation": {**SHORT["simulation"], "method": "RK45-fast"}},
        )
    )
    with pytest.raises(mp.ScenarioError) as info:
        mp.simulate(robot, scenario)
    assert info.value.name == "simulation.method"
    assert "disturbance.yaw_frequency = 0.7 (no decision" in str(info.value)
    defaults = dataclasses.replace(scenario, disturbance=Scenario().disturbance)
    mp.simulate(robot, dataclasses.replace(defaults, simulation=scenario.simulation))
