"""The base's IMU (issue 26, item 4): the controller's attitude is measured.

``[sensors]`` ``attitude_noise``, ``heave_noise``, ``gyro_noise`` and
``imu_rate``: the controller's roll, pitch, heave and rates come from a
sampled, noisy IMU (:class:`~mobile_pointer.simulation.attitude_loop.AttitudeImu`),
the plant's stay true. Checked here:

- all keys at their defaults: no IMU, today's run bit for bit;
- the held samples' noise (measured minus the true attitude at the sample
  time, from the IMU's own record): mean ~0, std within a few % of the key;
- sample-and-hold at ``imu_rate``;
- same seed, same run; another seed, another run;
- the ship's line of sight degrades with ``attitude_noise``;
- bad values and keys without an attitude or a controller rate refused,
  naming the key, the value and the range.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.scenario import load_scenario
from mobile_pointer.simulation.attitude_loop import AttitudeImu, attitude_imu
from mobile_pointer.simulation.runner import PointingSimulation

SHIP = "examples/ship_antenna.toml"
RATE = 1000.0  # [Hz]: the controller's ticks (the IMU keys need them)


def _ship(duration: float = 3.0, **sensors: Any) -> mp.Scenario:
    base = load_scenario(SHIP)
    return dataclasses.replace(
        base,
        simulation=dataclasses.replace(
            base.simulation, duration=duration, method="RK45"
        ),
        controller=dataclasses.replace(base.controller, rate=RATE),
        sensors=dataclasses.replace(base.sensors, **sensors),
    )


def _simulation(robot: mp.Robot, scenario: mp.Scenario) -> PointingSimulation:
    """The simulation (its base holder has the scenario's IMU, if any)."""
    simulation = PointingSimulation(robot, scenario)
    assert simulation.parts.attitude is not None
    return simulation


def _run(robot: mp.Robot, scenario: mp.Scenario) -> tuple[mp.Run, PointingSimulation]:
    simulation = _simulation(robot, scenario)
    return simulation.run("optimal"), simulation


def test_defaults_build_no_imu_and_run_today_bit_for_bit(robot):
    scenario = _ship(duration=1.5)
    attitude = scenario.platform_attitude()
    assert attitude is not None
    assert attitude_imu(attitude, scenario.sensors, RATE) is None
    today = PointingSimulation(robot, scenario).run("optimal")
    assert PointingSimulation(robot, scenario).parts.attitude.imu is None
    again, _ = _run(robot, scenario)
    assert today.columns.keys() == again.columns.keys()
    for name, values in today.columns.items():
        assert np.array_equal(values, again.columns[name]), name
    assert today.error_at_tf == again.error_at_tf
    assert today.rhs_evaluations == again.rhs_evaluations


def test_a_noiseless_imu_at_the_ticks_is_the_exact_attitude_bit_for_bit(robot):
    """The IMU's own path, at zero noise and the ticks' rate: today's run."""
    scenario = _ship(duration=1.5)
    today = PointingSimulation(robot, scenario).run("optimal")
    simulation = PointingSimulation(robot, scenario)
    now = simulation.parts.attitude
    assert now is not None
    now.imu = AttitudeImu(now.attitude, scenario.sensors, RATE)
    sensed = simulation.run("optimal")
    assert len(now.imu.samples) == 1501  # it was read, at every tick
    for name, values in today.columns.items():
        assert np.array_equal(values, sensed.columns[name]), name
    assert today.error_at_tf == sensed.error_at_tf


def test_the_scenario_builds_the_imu(robot):
    now = PointingSimulation(robot, _ship(attitude_noise=1e-3)).parts.attitude
    assert now is not None and now.imu is not None


def _held_errors(imu: AttitudeImu) -> dict[str, np.ndarray]:
    keys = sorted(imu.samples)
    out: dict[str, list[float]] = {n: [] for n in ("roll", "pitch", "heave")}
    out.update(roll_rate=[], pitch_rate=[], heave_rate=[], roll_acc=[])
    for k in keys:
        time, measured = imu.samples[k]
        true = imu.attitude.at(time)
        for name in out:
            out[name].append(getattr(measured, name) - getattr(true, name))
    return {name: np.array(values) for name, values in out.items()}


def test_the_held_noise_has_the_stated_statistics():
    scenario = _ship(attitude_noise=2e-3, heave_noise=0.01, gyro_noise=5e-3)
    attitude = scenario.platform_attitude()
    assert attitude is not None
    imu = attitude_imu(attitude, scenario.sensors, RATE)
    assert imu is not None
    for t in np.arange(20_000) / RATE:  # the controller's reads at its ticks
        imu.at(float(t))
    errors = _held_errors(imu)
    n = errors["roll"].size
    assert n == 20_000
    for name, sigma in (
        ("roll", 2e-3),
        ("pitch", 2e-3),
        ("heave", 0.01),
        ("roll_rate", 5e-3),
        ("pitch_rate", 5e-3),
    ):
        e = errors[name]
        assert abs(e.mean()) < 4.0 * sigma / math.sqrt(n), name
        assert abs(e.std() / sigma - 1.0) < 0.03, name
    # roll and pitch draw their own normals
    assert abs(np.corrcoef(errors["roll"], errors["pitch"])[0, 1]) < 0.05
    # the heave rate and the accelerations are the sample's true ones
    assert np.all(errors["heave_rate"] == 0.0)
    assert np.all(errors["roll_acc"] == 0.0)


def test_the_run_reads_the_held_noisy_samples(robot):
    """In a run, every tick's measurement; the noise is the key's."""
    run, simulation = _run(robot, _ship(duration=3.0, attitude_noise=1e-3))
    imu = simulation.parts.attitude.imu
    assert imu is not None
    errors = _held_errors(imu)
    assert errors["roll"].size == 3001  # one sample per tick, t = 0 .. 3 s
    assert abs(errors["roll"].std() / 1e-3 - 1.0) < 0.05
    assert abs(errors["roll"].mean()) < 1e-4
    assert np.all(errors["roll_rate"] == 0.0)  # gyro_noise = 0
    assert np.isfinite(run.columns["line_of_sight_error"]).all()


def test_the_imu_samples_and_holds_at_its_rate():
    scenario = _ship(imu_rate=50.0)
    attitude = scenario.platform_attitude()
    assert attitude is not None
    imu = attitude_imu(attitude, scenario.sensors, RATE)
    assert imu is not None
    assert imu.rate == 50.0
    for t in (0.0, 0.001, 0.0199, 0.02, 0.0399, 1.0):
        measured = imu.at(t)
        sample_time = math.floor(t * 50.0 + 1e-9) / 50.0
        assert measured == attitude.at(sample_time)  # no noise: exact, held
    assert sorted(imu.samples) == [0, 1, 50]


def test_the_samples_do_not_depend_on_the_order_of_the_reads():
    scenario = _ship(attitude_noise=1e-3, gyro_noise=1e-3)
    attitude = scenario.platform_attitude()
    assert attitude is not None
    forward = attitude_imu(attitude, scenario.sensors, RATE)
    backward = attitude_imu(attitude, scenario.sensors, RATE)
    assert forward is not None and backward is not None
    times = np.arange(3000) / RATE
    first = [forward.at(float(t)) for t in times]
    second = [backward.at(float(t)) for t in times[::-1]][::-1]
    assert first == second


def test_same_seed_same_run_other_seed_other_run(robot):
    runs = [
        _run(robot, _ship(duration=1.5, attitude_noise=1e-3, seed=seed))[0]
        for seed in (3, 3, 4)
    ]
    for name, values in runs[0].columns.items():
        assert np.array_equal(values, runs[1].columns[name]), name
    assert not np.array_equal(runs[0].columns["pan"], runs[2].columns["pan"])
    assert not np.array_equal(runs[0].columns["tau_tilt"], runs[2].columns["tau_tilt"])


def _rms_after(run: mp.Run, start: float) -> float:
    t = run.columns["t"]
    los = run.columns["line_of_sight_error"][t >= start]
    return float(np.sqrt(np.mean(los**2)))


def test_the_pointing_error_grows_with_the_attitude_noise(robot):
    """The line of sight (the rolling base's, true) from 2 t_f on, 1 kHz ticks.

    Measured: 1.86e-5 rad (noise 0: the ticks' hold), 5.7e-5 rad (1 mrad),
    2.8e-4 rad (5 mrad); the noise's share grows linearly with it.
    """
    start = 2.0 * load_scenario(SHIP).gains.horizon
    rms = [
        _rms_after(_run(robot, _ship(attitude_noise=noise))[0], start)
        for noise in (0.0, 1e-3, 5e-3)
    ]
    print("rms line of sight from 2 t_f [rad], noise 0, 1, 5 mrad:", rms)
    assert rms[0] < 3e-5
    assert rms[1] > 2.0 * rms[0]
    excess = [math.sqrt(r**2 - rms[0] ** 2) for r in rms[1:]]
    assert 4.0 < excess[1] / excess[0] < 6.0  # linear in the noise


@pytest.mark.parametrize(
    ("name", "value", "valid"),
    [
        ("attitude_noise", -1e-3, "[0, 1] rad"),
        ("attitude_noise", 2.0, "[0, 1] rad"),
        ("heave_noise", 11.0, "[0, 10] m"),
        ("gyro_noise", -1.0, "[0, 10] rad/s"),
        ("imu_rate", 0.5, "Hz"),
        ("imu_rate", 2e5, "Hz"),
    ],
)
def test_bad_values_are_refused_naming_key_value_and_range(name, value, valid):
    with pytest.raises(mp.ScenarioError) as info:
        load_scenario(
            {
                "platform": {"attitude": {"kind": "waves", "roll_amplitude": 0.1}},
                "controller": {"rate": RATE},
                "sensors": {name: value},
            }
        )
    assert info.value.name == f"sensors.{name}"
    assert info.value.value == value
    assert valid in str(info.value)


@pytest.mark.parametrize("name", ["attitude_noise", "heave_noise", "gyro_noise"])
def test_a_level_base_refuses_the_imu_naming_both_keys(name):
    with pytest.raises(mp.ScenarioError) as info:
        load_scenario({"controller": {"rate": RATE}, "sensors": {name: 1e-3}})
    assert info.value.name == f"sensors.{name}"
    assert "platform.attitude.kind" in str(info.value)


def test_the_imu_rate_needs_an_attitude_too():
    with pytest.raises(mp.ScenarioError) as info:
        load_scenario({"controller": {"rate": RATE}, "sensors": {"imu_rate": 100.0}})
    assert info.value.name == "sensors.imu_rate"
    assert "platform.attitude.kind" in str(info.value)


@pytest.mark.parametrize(
    ("name", "value"), [("attitude_noise", 1e-3), ("imu_rate", 100.0)]
)
def test_continuous_control_refuses_the_imu_as_the_other_sensors(name, value):
    with pytest.raises(mp.ScenarioError) as info:
        load_scenario(
            {
                "platform": {"attitude": {"kind": "waves", "roll_amplitude": 0.1}},
                "sensors": {name: value},
            }
        )
    assert info.value.name == f"sensors.{name}"
    assert "controller.rate" in str(info.value)
