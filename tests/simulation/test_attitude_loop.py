"""The closed loop on a rolling, pitching, heaving base (``[platform.attitude]``).

- ``kind = "none"`` is today's run, bit for bit, on the reference path and
  the compiled one.
- The ship case (issue 26): the paper robot on a deck rolling +-10 deg at
  8 s, pitching +-3 deg at 6 s, heaving +-0.5 m at 7 s, pointing at a fixed
  target 50 m off and 5 m up. The line of sight is checked by an FK of our
  own: Pinocchio's placement of the pointing frame on the robot's planar
  model at the origin, carried by the base pose built here from scipy's
  ``Rotation.from_euler("ZYX", ...)`` and the centre offset, the attitude
  from its sinusoids written out here (not the IK, not ``spatial_motion``,
  not the free-flyer model under test).
- With the base's rotation left out of the feedforward the error is far
  larger (the issue asks 100x).
- RK45-fast refuses the attitude naming ``simulation.method``; ``auto``
  runs RK45.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

import mobile_pointer as mp
from mobile_pointer.results import summarize
from mobile_pointer.results.files import write_csv
from mobile_pointer.scenario import load_scenario
from mobile_pointer.simulation import CSV_COLUMNS

TARGET = (50.0, 0.0, 5.0)
#: ``(amplitude, period, phase)`` of each channel [rad or m, s, rad].
SEA = {
    "roll": (math.radians(10.0), 8.0, 0.0),
    "pitch": (math.radians(3.0), 6.0, 1.0),
    "heave": (0.5, 7.0, 0.0),
}
CENTRE = -1.0  # the deck turns about a point 1 m below the base origin
TF = 1.0
STILL = {"knot_times": [0.0], "right_wheel_speeds": [0.0], "left_wheel_speeds": [0.0]}


def _ship(duration: float = 4.0, **controller: str) -> mp.Scenario:
    waves: dict[str, object] = {"kind": "waves", "centre_height": CENTRE}
    for channel, (amplitude, period, phase) in SEA.items():
        waves[f"{channel}_amplitude"] = amplitude
        waves[f"{channel}_period"] = period
        waves[f"{channel}_phase"] = phase
    return load_scenario(
        {
            "platform": {**STILL, "attitude": waves},
            "target": {"position": list(TARGET)},
            "controller": controller,
            "gains": {"horizon": TF},
            "simulation": {
                "duration": duration,
                "method": "RK45",
                "gains": "optimal",
                "output_rate": 50.0,
            },
        }
    )


def _channel(name: str, t: np.ndarray, sea: dict = SEA) -> np.ndarray:
    amplitude, period, phase = sea[name]
    return amplitude * np.sin(2.0 * np.pi * t / period + phase)


def _line_of_sight(
    robot: mp.Robot,
    columns: dict[str, np.ndarray],
    sea: dict = SEA,
    centre: float = CENTRE,
    target: tuple[float, float, float] = TARGET,
) -> np.ndarray:
    """The angle by which the pointing axis misses the target (our own FK)."""
    model = robot.model
    data = model.createData()
    frame = model.getFrameId(robot.pointing_frame)
    t = columns["t"]
    roll, pitch, heave = (_channel(c, t, sea) for c in ("roll", "pitch", "heave"))
    angles = np.empty(t.size)
    for k in range(t.size):
        rotation = Rotation.from_euler(
            "ZYX", [columns["heading"][k], pitch[k], roll[k]]
        ).as_matrix()
        point = np.array([columns["x"][k], columns["y"][k], centre + heave[k]])
        origin = point - rotation @ np.array([0.0, 0.0, centre])
        q = robot.to_pinocchio([0.0, 0.0, 0.0, columns["pan"][k], columns["tilt"][k]])
        pin.framesForwardKinematics(model, data, q)
        placement = data.oMf[frame]
        eye = origin + rotation @ placement.translation
        axis = rotation @ placement.rotation @ np.asarray(robot.pointing_axis)
        to_target = np.asarray(target) - eye
        angles[k] = math.atan2(
            float(np.linalg.norm(np.cross(axis, to_target))), float(axis @ to_target)
        )
    return angles


@pytest.fixture(scope="module")
def ship_runs(robot):
    return {
        feedforward: mp.simulate(robot, _ship(base_rotation_feedforward=feedforward))
        for feedforward in ("full", "none")
    }


@pytest.mark.parametrize("method", ["RK45", "RK45-fast"])
def test_kind_none_is_todays_run_bit_for_bit(robot, method, tmp_path):
    short = {
        "simulation": {"duration": 2.0, "method": method, "gains": "optimal"},
        "gains": {"horizon": 1.0},
    }
    today = mp.simulate(robot, load_scenario(short))
    none = mp.simulate(
        robot, load_scenario({**short, "platform": {"attitude": {"kind": "none"}}})
    )
    assert today.method == none.method == method
    assert today.columns.keys() == none.columns.keys()
    for name, values in today.columns.items():
        assert np.array_equal(values, none.columns[name]), name
    assert today.error_at_tf == none.error_at_tf
    assert today.rhs_evaluations == none.rhs_evaluations
    assert summarize(today).to_json().keys() == summarize(none).to_json().keys()
    assert "attitude" not in summarize(none).to_json()
    write_csv(today, tmp_path / "today.csv")
    write_csv(none, tmp_path / "none.csv")
    assert (tmp_path / "today.csv").read_bytes() == (tmp_path / "none.csv").read_bytes()


def test_on_a_ship_the_axis_passes_through_the_target_after_tf(robot, ship_runs):
    run = ship_runs["full"]
    c = run.columns
    sight = _line_of_sight(robot, c)
    after = c["t"] >= TF
    e_max = min(run.e_max)
    assert np.max(sight[after]) <= e_max
    # and it keeps converging: at the integrator's level once the start has gone
    assert np.max(sight[c["t"] >= 3.0 * TF]) < 1e-6
    # the loop's own errors agree with the FK
    assert abs(sight[after][0] - math.hypot(*run.error_at_tf)) < 1e-4


def test_leaving_the_rotation_out_of_the_feedforward_costs_100x(robot, ship_runs):
    full, none = (_line_of_sight(robot, ship_runs[k].columns) for k in ship_runs)
    t = ship_runs["full"].columns["t"]
    steady = t >= 2.0 * TF  # the start's error (the same for both) has decayed
    assert np.max(none[steady]) > 100.0 * np.max(full[steady])
    assert np.max(none[steady]) > min(ship_runs["none"].e_max)  # misses e_max


def test_the_outputs_say_the_attitude(robot, ship_runs, tmp_path):
    run = ship_runs["full"]
    path = tmp_path / "trajectory.csv"
    write_csv(run, path)
    header = path.read_text().splitlines()[0].split(",")
    assert header == [*CSV_COLUMNS, "roll", "pitch", "heave"]
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    t = table[:, header.index("t")]
    for channel in ("roll", "pitch", "heave"):
        column = table[:, header.index(channel)]
        assert np.allclose(column, _channel(channel, t), atol=1e-15, rtol=1e-13)
    sight = table[:, header.index("line_of_sight_error")]
    assert np.allclose(sight, _line_of_sight(robot, run.columns), atol=1e-12)
    summary = summarize(run)
    assert summary.attitude == "waves"
    assert summary.to_json()["attitude"] == "waves"
    assert summary.max_line_of_sight_error_after_tf == pytest.approx(
        float(np.max(sight[t >= TF])), abs=1e-15
    )


@pytest.mark.parametrize(
    "law", ["computed_torque_fixed_platform", "pd_gravity", "computed_torque"]
)
def test_every_law_runs_on_a_rolling_base(robot, law):
    """The still-platform laws see the pose only: as 'none' on a still route."""
    scenario = _ship(duration=1.5, law=law)
    run = mp.simulate(robot, scenario)
    assert np.all(np.isfinite(run.columns["tau_pan"]))
    if law == "computed_torque_fixed_platform":
        none = mp.simulate(robot, _ship(duration=1.5, base_rotation_feedforward="none"))
        for name in ("pan", "tilt", "tau_pan", "tau_tilt"):
            assert np.array_equal(run.columns[name], none.columns[name]), name


def test_rk45_fast_refuses_an_attitude_and_auto_runs_rk45(robot):
    import dataclasses

    scenario = _ship(duration=1.5)
    fast = dataclasses.replace(
        scenario,
        simulation=dataclasses.replace(scenario.simulation, method="RK45-fast"),
    )
    with pytest.raises(mp.ScenarioError) as info:
        mp.simulate(robot, fast)
    assert info.value.name == "simulation.method"
    assert "platform.attitude.kind = 'waves'" in str(info.value)
    auto = dataclasses.replace(
        scenario, simulation=dataclasses.replace(scenario.simulation, method="auto")
    )
    run = mp.simulate(robot, auto)
    assert run.method == "RK45"


def test_a_ticking_controller_converges_to_the_continuous_one(robot):
    """At the ticks the IK sets the base the controller's model then uses."""
    import dataclasses

    continuous = mp.simulate(robot, _ship(duration=1.5))
    gaps = []
    for rate in (200.0, 1000.0):
        scenario = _ship(duration=1.5)
        ticking = dataclasses.replace(
            scenario, controller=dataclasses.replace(scenario.controller, rate=rate)
        )
        run = mp.simulate(robot, ticking)
        gaps.append(
            max(
                float(np.max(np.abs(run.columns[j] - continuous.columns[j])))
                for j in ("pan", "tilt")
            )
        )
    # a zero-order hold: the gap shrinks with the tick (first order)
    assert gaps[1] < gaps[0] / 3.0
    assert gaps[1] < 1e-3


@pytest.mark.parametrize(
    "law", ["computed_torque", "pd_gravity", "computed_torque_fixed_platform"]
)
def test_a_level_attitude_is_the_planar_loop(robot, law):
    """Waves of zero amplitude: the spatial parts give the planar loop's run.

    Independent algorithms (the free-flyer's CRBA and RNEA with the base
    imposed, against the planar ABA and M^-1 and RNEA), on the paper's
    driving route, with a payload on the plant, a scaled controller model
    and the tilt at its stop: the same run to rounding.
    """
    data = {
        "simulation": {
            "duration": 2.0,
            "method": "RK45",
            "gains": "optimal",
            "output_rate": 50.0,
        },
        "gains": {"horizon": 1.0},
        "model_error": {"payload_mass": 1.0, "mass_scale": [1.1, 0.9]},
        "target": {"position": [5.0, 3.0, 2.0]},
        "controller": {"law": law},
    }
    planar = mp.simulate(robot, load_scenario(data))
    level = mp.simulate(
        robot, load_scenario({**data, "platform": {"attitude": {"kind": "waves"}}})
    )
    assert planar.stops.stop_impacts == level.stops.stop_impacts
    assert planar.stops.stop_impacts.tilt >= 1  # the payload sags onto a stop
    for name in ("pan", "tilt", "pan_rate", "tilt_rate", "line_of_sight_error"):
        assert np.allclose(level.columns[name], planar.columns[name], atol=1e-11)
    for name in ("tau_pan", "tau_tilt", "pan_acc", "tilt_acc"):
        assert np.allclose(level.columns[name], planar.columns[name], atol=1e-10)


def test_the_joint_stops_hold_on_a_rolling_base(robot):
    """A target low enough that the deck's roll drives the tilt onto its stop."""
    import dataclasses

    scenario = _ship(duration=4.0)
    low = dataclasses.replace(
        scenario,
        target=dataclasses.replace(scenario.target, position=(50.0, 0.0, -27.0)),
        arm=dataclasses.replace(scenario.arm, initial_position=(0.0, -0.45)),
    )
    run = mp.simulate(robot, low)
    lower = robot.arm_limits.tilt.lower
    assert run.stops.stop_impacts.tilt >= 1
    assert run.stops.time_at_stop.tilt > 0.5
    assert np.min(run.columns["tilt"]) >= lower - 1e-12
    held = run.columns["tilt_at_stop"] == 1.0
    assert np.all(run.columns["tilt"][held] == lower)


def test_a_real_head_points_from_a_rolling_base(tmp_path):
    """TIAGo's head on a gently rolling base (its own IK, its own chain)."""
    sea = {
        "roll": (0.05, 3.0, 0.0),
        "pitch": (0.03, 2.0, 0.0),
        "heave": (0.05, 2.5, 0.0),
    }
    target = (5.0, 3.0, 1.0)
    waves: dict[str, object] = {"kind": "waves", "centre_height": 0.3}
    for channel, (amplitude, period, phase) in sea.items():
        waves[f"{channel}_amplitude"] = amplitude
        waves[f"{channel}_period"] = period
        waves[f"{channel}_phase"] = phase
    data = {
        "robot": {"config": "tiago"},
        "target": {"position": list(target)},
        "gains": {"horizon": 1.0},
        "simulation": {
            "duration": 3.0,
            "method": "RK45",
            "gains": "optimal",
            "output_rate": 50.0,
        },
    }
    planar = load_scenario(data)
    tiago = mp.robot_for(planar)
    level = mp.simulate(
        tiago, load_scenario({**data, "platform": {"attitude": {"kind": "waves"}}})
    )
    flat = mp.simulate(tiago, planar)
    for name in ("pan", "tilt", "tau_pan", "tau_tilt"):
        assert np.allclose(level.columns[name], flat.columns[name], atol=1e-11)
    sight = {}
    for feedforward in ("full", "none"):
        rolling = load_scenario(
            {
                **data,
                "platform": {"attitude": waves},
                "controller": {"base_rotation_feedforward": feedforward},
            }
        )
        run = mp.simulate(tiago, rolling)
        sight[feedforward] = _line_of_sight(tiago, run.columns, sea, 0.3, target)
    t = level.columns["t"]
    assert np.max(sight["full"][t >= 1.0]) <= min(level.e_max)
    steady = t >= 2.0
    assert np.max(sight["none"][steady]) > 100.0 * np.max(sight["full"][steady])
