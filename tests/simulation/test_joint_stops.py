"""The URDF's limits as inelastic stops of the plant (derivations Section 16).

Checked independently of the code under test: the limits read from the URDF
XML by hand, the impact law from the plant's mass matrix (CRBA), the time of
contact from a free flight integrated without any stop, and the paper's run
against the same run with the stops off.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import mobile_pointer as mp
from mobile_pointer.results import summarize, summary_document
from mobile_pointer.results.files import write_csv
from mobile_pointer.robot.spec import load_spec
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.simulation.closed_loop import ClosedLoop
from mobile_pointer.simulation.hybrid import HybridPlant
from mobile_pointer.simulation.methods import with_method
from mobile_pointer.simulation.reference_path import ReferencePath
from mobile_pointer.simulation.run import uniform_times
from mobile_pointer.simulation.stops import RELEASE_TOLERANCE, JointStops, holding

ROOT = Path(__file__).resolve().parents[2]
DRONE = ROOT / "examples" / "drone_overhead.toml"


def _urdf_limits(name: str) -> list[tuple[float, float]]:
    """(lower, upper) of the pan and tilt joints, read from the URDF's XML."""
    spec = load_spec(name)
    tree = ET.parse(spec.urdf)
    out = []
    for joint in (spec.pan_joint, spec.tilt_joint):
        (limit,) = tree.getroot().findall(f"joint[@name='{joint}']/limit")
        out.append((float(limit.get("lower")), float(limit.get("upper"))))
    return out


def _without_stops(scenario: mp.Scenario) -> mp.Scenario:
    return dataclasses.replace(
        scenario, arm=dataclasses.replace(scenario.arm, joint_stops=False)
    )


@pytest.fixture(scope="module")
def drone():
    scenario = mp.load_scenario(DRONE)
    simulation = PointingSimulation(mp.load_robot(scenario.robot.config), scenario)
    return simulation, simulation.run("optimal")


def test_the_drone_never_passes_its_urdf_limits(drone, tmp_path):
    simulation, run = drone
    write_csv(run, tmp_path / "trajectory.csv")
    document = summary_document({}, {"optimal": summarize(run)})
    (tmp_path / "summary.json").write_text(json.dumps(document))
    with (tmp_path / "trajectory.csv").open() as f:
        rows = list(csv.DictReader(f))
    entry = json.loads((tmp_path / "summary.json").read_text())["runs"]["optimal"]
    for joint, (lower, upper) in zip(
        ("pan", "tilt"), _urdf_limits("tiago"), strict=True
    ):
        angles = np.array([float(r[joint]) for r in rows])
        assert angles.max() <= upper + 1e-9 and angles.min() >= lower - 1e-9
        # between the rows too: the dense output at 20 points per row
        fine = np.linspace(0.0, run.columns["t"][-1], 20 * len(rows))
        k = ("pan", "tilt").index(joint)
        dense = np.array([run.configuration(t)[3 + k] for t in fine[::7]])
        assert dense.max() <= upper + 1e-9 and dense.min() >= lower - 1e-9
        held = np.array([float(r[f"{joint}_at_stop"]) for r in rows])
        assert set(held) == {0.0, 1.0}
        assert np.all(np.abs(angles[held == 1.0] - upper) < 1e-12)
        assert entry["time_at_stop"][joint] > 0.0
        assert entry["stop_impacts"][joint] == 1
        assert entry["max_impact_speed"][joint] > 0.1
        # the rows at a stop are the time held, to a row
        step = float(rows[1]["t"])
        assert abs(held.sum() * step - entry["time_at_stop"][joint]) <= 2 * step
    # without the stops the same scenario overshoots both limits
    free = mp.simulate(simulation.robot, _without_stops(simulation.scenario), "optimal")
    (_, pan_upper), (_, tilt_upper) = _urdf_limits("tiago")
    assert free.columns["pan"].max() > pan_upper + 0.05
    assert free.columns["tilt"].max() > tilt_upper + 0.01


def _mass(plant, pan: float, tilt: float) -> np.ndarray:
    """The arm block of CRBA's mass matrix, symmetrised by hand."""
    q = plant.configuration(
        np.array([0.0, 0.0, 0.0, pan, tilt]), np.zeros(plant.model.nq)
    )
    data = plant.model.createData()
    mass = pin.crba(plant.model, data, q)
    block = np.array([[mass[3, 3], mass[3, 4]], [mass[3, 4], mass[4, 4]]])
    return block


@pytest.fixture(scope="module")
def segmented(drone):
    """The drone on the reference path: its parts, gains, sampled segments."""
    simulation, _ = drone
    parts = with_method(simulation.parts, "RK45")  # the scenario's: "auto"
    schedule = simulation._schedule("optimal")
    times = uniform_times(simulation.scenario.simulation.duration, 100.0)
    sampled = ReferencePath().run(parts, schedule, times)
    return parts, schedule, sampled


def test_an_impact_keeps_the_other_joints_momentum(segmented):
    parts, _, sampled = segmented
    segments = sampled.dense
    impacts = [e for e in sampled.stops.events if e.kind == "impact"]
    assert len(impacts) == 2
    for event in impacts:
        k = segments.starts.index(event.time)
        before = segments.solutions[k - 1](event.time)
        after = segments.solutions[k](event.time)
        i, j = event.joint, 1 - event.joint
        mass = _mass(parts.plant, after[0], after[1])
        assert after[2 + i] == 0.0
        assert abs(before[2 + i]) == pytest.approx(event.speed, rel=1e-12)
        assert before[i] == pytest.approx(after[i], abs=1e-9)  # on the stop
        if j not in segments.modes[k - 1]:  # the other joint free: (M v)_j kept
            momentum_before = mass[j] @ before[2:]
            momentum_after = mass[j] @ after[2:]
            assert momentum_after == pytest.approx(momentum_before, rel=1e-12)
            assert after[2 + j] != before[2 + j]  # and so its rate changed
        # the kinetic energy lost: 1/2 (M_ii - M_ij^2 / M_jj) v_i^2
        lost = 0.5 * (before[2:] @ mass @ before[2:] - after[2:] @ mass @ after[2:])
        schur = mass[i, i] - mass[i, j] ** 2 / mass[j, j]
        expected = (
            0.5 * schur * before[2 + i] ** 2 if j not in segments.modes[k - 1] else None
        )
        if expected is not None:
            assert lost == pytest.approx(expected, rel=1e-9)


def test_a_held_joint_is_pushed_not_pulled(drone, segmented):
    simulation, _ = drone
    parts, schedule, sampled = segmented
    from mobile_pointer.control import controller_for_law

    law = controller_for_law("computed_torque", parts.controller_dynamics, schedule)
    loop = ClosedLoop(
        parts.platform,
        parts.pointing,
        law,
        parts.plant,
        parts.limits,
        parts.torque_limits,
        parts.disturbance,
    )
    segments = sampled.dense
    parts.pointing.reset()  # a head's IK follows its branch: in time order
    checked = 0
    bounds = [*segments.starts[1:], simulation.scenario.simulation.duration]
    for start, end, solution, mode in zip(
        segments.starts, bounds, segments.solutions, segments.modes, strict=True
    ):
        if not mode:
            continue
        for t in np.linspace(start, end, 50):
            state = solution(t)
            loop.locked = dict(mode)
            loop.rhs(float(t), state)
            mass = _mass(parts.plant, state[0], state[1])
            diag = (mass[0, 0], 0.0, mass[1, 1])
            holds = holding(diag, loop.reaction, mode)
            for joint, side in mode.items():
                assert holds[joint] >= -RELEASE_TOLERANCE * 1.01
                # the reaction's sign: an upper stop pushes down
                assert (
                    side * loop.reaction[joint]
                    <= RELEASE_TOLERANCE * mass[joint, joint]
                )
            checked += 1
    assert checked >= 100


def test_the_papers_run_is_unchanged_by_the_stops(robot):
    scenario = mp.Scenario()
    for gains in ("optimal", "riccati"):
        on = mp.simulate(robot, scenario, gains)
        off = mp.simulate(robot, _without_stops(scenario), gains)
        assert on.stops.events == () and on.stops.time_at_stop == (0.0, 0.0)
        for name, column in on.columns.items():
            assert np.array_equal(column, off.columns[name]), name
        assert on.rhs_evaluations == off.rhs_evaluations
        lower, upper = robot.arm_limits.tilt.lower, robot.arm_limits.tilt.upper
        assert lower < on.columns["tilt"].min() and on.columns["tilt"].max() < upper
        assert math.isinf(robot.arm_limits.pan.upper)


def test_a_constant_torque_reaches_the_stop_when_free_flight_does(robot):
    """Tilt pushed up by a constant torque: contact at the free flight's time."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    simulation = PointingSimulation(robot, mp.Scenario())
    parts = simulation.parts
    loop = ClosedLoop(
        parts.platform,
        parts.pointing,
        None,
        parts.plant,
        parts.limits,  # type: ignore[arg-type]
    )
    torque = (0.0, 20.0)
    y0 = np.array([0.0, 1.0, 0.0, 0.0])
    upper = robot.arm_limits.tilt.upper
    free = solve_ivp(
        loop.plant_rhs,
        (0.0, 1.0),
        y0,
        args=(torque,),
        rtol=1e-12,
        atol=1e-14,
        dense_output=True,
    )
    crossing = brentq(lambda t: free.sol(t)[1] - upper, 0.0, 1.0, xtol=1e-15)
    assert 0.05 < crossing < 1.0
    hybrid = HybridPlant(loop, JointStops.of(parts.limits))
    hybrid.start(0.0, y0, loop.plant_rhs, (torque,))
    end = hybrid.integrate(
        loop.plant_rhs,
        (0.0, 1.0),
        y0,
        (torque,),
        method="RK45",
        rtol=1e-9,
        atol=1e-12,
    )
    (impact,) = hybrid.events
    assert impact.joint == 1 and impact.kind == "impact"
    assert impact.time == pytest.approx(crossing, abs=1e-7)
    assert impact.speed == pytest.approx(free.sol(crossing)[3], rel=1e-6)
    assert end[1] == upper and end[3] == 0.0  # held to the end
    assert hybrid.record(1.0).time_at_stop.tilt == pytest.approx(1.0 - crossing)


def test_the_paper_run_with_stops_is_the_same_on_the_compiled_path(robot):
    """The paper's tilt has stops, which never bind: the events never fire."""
    paper = mp.load_scenario({"simulation": {"duration": 2.0, "method": "RK45-fast"}})
    fast = mp.simulate(robot, paper)
    free = mp.simulate(robot, _without_stops(paper))
    assert fast.stops.events == ()
    for name, column in fast.columns.items():
        assert np.array_equal(column, free.columns[name]), name
