"""The joint stops on the compiled path: the reference path's runs, and a fix.

The compiled integrator splits the run at the stops' events as the reference
path's ``HybridPlant`` does, with its own root search (Brent's method as a
state machine, ``fast/events.py``): checked here against scipy's
``brentq``, and the runs against the reference path's (``assert_same_run``:
the state to the integrator's error, the rows at a stop, the stops' record),
with the joints' URDF range read independently of the run.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq
from support.paths import assert_same_run

import mobile_pointer as mp

DRONE = Path(__file__).resolve().parents[2] / "examples" / "drone_overhead.toml"

#: The paper robot with its tilt thrown down past its lower stop.
THROWN = {
    "target": {"position": [6.0, 0.0, -4.0]},
    "arm": {"initial_velocity": [0.0, -6.0]},
    "simulation": {"duration": 1.5, "gains": "optimal"},
}
#: Case 64 of examples/sweep_monte_carlo.toml: a payload unknown to the
#: controller sags the tilt onto its lower stop under a 200 Hz controller
#: with noisy encoders. Before the contact events' depth
#: (``stop_formulas.contact_depth``) the tilt, released on its stop, found
#: its contact again at the instant it left, 10 000 times, and the run
#: stopped as chattering.
SAGGING = {
    "arm": {
        "initial_position": [-2.5159727205585933, 0.11461142480773179],
        "initial_velocity": [-0.2883621548400921, 0.08475272159601432],
    },
    "controller": {"rate": 200.0},
    "sensors": {"angle_noise": 1.0193977401228672e-05},
    "model_error": {"payload_mass": 1.0373694755929843},
    "simulation": {"gains": "optimal"},
}


def _runs(robot, data: dict) -> tuple[mp.Run, mp.Run]:
    out = []
    for method in ("RK45", "RK45-fast"):
        simulation = {**data.get("simulation", {}), "method": method}
        out.append(
            mp.simulate(robot, mp.load_scenario({**data, "simulation": simulation}))
        )
    return out[0], out[1]


def _assert_same_events(reference: mp.Run, fast: mp.Run) -> None:
    assert [(e.joint, e.kind) for e in fast.stops.events] == [
        (e.joint, e.kind) for e in reference.stops.events
    ]
    for a, b in zip(reference.stops.events, fast.stops.events, strict=True):
        assert b.time == pytest.approx(a.time, abs=1e-9)
        assert b.speed == pytest.approx(a.speed, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("rate", [0.0, 100.0])
def test_a_thrown_tilt_is_stopped_as_on_the_reference_path(robot, rate):
    data = {**THROWN, "controller": {"rate": rate}}
    reference, fast = _runs(robot, data)
    assert fast.stops.stop_impacts.tilt >= 1
    assert_same_run(reference, fast)
    _assert_same_events(reference, fast)
    lower = robot.arm_limits.tilt.lower
    assert fast.columns["tilt"].min() >= lower - 1e-9
    held = fast.columns["tilt_at_stop"] == 1.0
    assert held.any() and np.all(np.abs(fast.columns["tilt"][held] - lower) < 1e-12)
    assert np.all(fast.columns["tilt_rate"][held] == 0.0)


def test_a_sagging_tilt_is_held_not_chattering(robot):
    """Measured: 14 events (7 impacts), 3.19 s held, both paths alike."""
    reference, fast = _runs(robot, SAGGING)
    for run in (reference, fast):
        assert 1 <= run.stops.stop_impacts.tilt and len(run.stops.events) < 100
        assert run.columns["tilt"].min() >= robot.arm_limits.tilt.lower - 1e-9
        assert run.stops.time_at_stop.tilt > 1.0
    assert_same_run(reference, fast)
    _assert_same_events(reference, fast)


def test_the_drone_over_tiago_is_the_reference_run():
    example = mp.load_scenario(DRONE)
    robot = mp.load_robot(example.robot.config)
    reference, fast = (
        mp.simulate(robot, _with_method(example, method), "optimal")
        for method in ("RK45", "RK45-fast")
    )
    assert_same_run(reference, fast)
    _assert_same_events(reference, fast)
    for k, joint in enumerate(("pan", "tilt")):
        limit = robot.arm_limits[k]
        assert fast.columns[joint].max() <= limit.upper + 1e-9
        assert fast.columns[joint].min() >= limit.lower - 1e-9
        assert getattr(fast.stops.stop_impacts, joint) == 1


def _with_method(scenario: mp.Scenario, method: str) -> mp.Scenario:
    simulation = dataclasses.replace(scenario.simulation, method=method)
    return dataclasses.replace(scenario, simulation=simulation)


@pytest.mark.parametrize(
    ("function", "bracket"),
    [
        (lambda x: x**3 - 2.0 * x - 5.0, (2.0, 3.0)),
        (lambda x: math.cos(x) - x, (0.0, 1.0)),
        (lambda x: (x - 0.3) ** 5 + 1e-3 * (x - 0.3), (0.0, 1.0)),
        (lambda x: 1e-9 - 1e-3 * x, (0.0, 1e-3)),  # a release's holding
    ],
)
def test_the_compiled_root_search_is_scipys_brentq(function, bracket):
    from mobile_pointer.simulation.fast.events import brent_next, brent_start

    state = np.zeros(10)
    x, done, calls = brent_start(state, *bracket), False, 0
    while not done:
        x, done = brent_next(state, function(x))
        calls += 1
    eps = float(np.finfo(float).eps)  # scipy solve_event_equation's tolerances
    expected = brentq(function, *bracket, xtol=4 * eps, rtol=4 * eps)
    assert x == pytest.approx(expected, rel=1e-14, abs=1e-300)
    assert calls < 60
