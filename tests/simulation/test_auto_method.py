"""simulation.method = "auto": the integrator it picks, checked against the
explicit methods' own runs, and what summary.json says of it."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.results import summary_document
from mobile_pointer.scenario import METHODS, Scenario, design_gains
from mobile_pointer.simulation import PointingSimulation, loop_parts
from mobile_pointer.simulation import methods as auto
from mobile_pointer.simulation.fast import cache
from mobile_pointer.simulation.runner import load_compiled

STIFF = {  # e_rate_max at its documented minimum: the Riccati pole at 1e6 1/s
    "gains": {"pan": {"e_rate_max": 1e-6}},
    "simulation": {"gains": "riccati", "duration": 1.0},
}
#: Without a controller rate the compiled path has only computed torque.
UNCOVERED = {
    "controller": {"law": "pd_gravity"},
    "simulation": {"gains": "optimal", "duration": 2.0},
}


def _scenario(changes, method=None):
    data = {**changes, "simulation": dict(changes.get("simulation", {}))}
    if method is not None:
        data["simulation"]["method"] = method
    return mp.load_scenario(data)


def _same_bits(a, b):
    return all(np.array_equal(a.columns[k], b.columns[k]) for k in a.columns)


@pytest.fixture(scope="module")
def loaded(robot):
    """This process has the compiled path loaded (a warm process)."""
    load_compiled(robot)
    assert cache.is_loaded()


def test_auto_is_the_default_and_a_method_of_its_own():
    assert Scenario().simulation.method == "auto"
    assert METHODS == ("auto", "RK45", "RK45-fast", "Radau", "LSODA")
    with pytest.raises(mp.ScenarioError) as info:
        mp.load_scenario({"simulation": {"method": "fast"}})
    assert info.value.name == "simulation.method" and "'auto'" in str(info.value)


def test_the_paper_runs_compiled_in_a_warm_process_and_is_the_rk45_run(robot, loaded):
    simulation = PointingSimulation(robot, Scenario())
    assert simulation.method == "RK45-fast"
    assert "loaded in this process" in simulation.method_reason
    runs = {name: simulation.run(name) for name in ("optimal", "riccati")}
    for name, run in runs.items():
        assert run.method == "RK45-fast"
        assert run.cache_load_s == 0.0  # loaded by the fixture, not here
        fast = mp.simulate(robot, _scenario({}, "RK45-fast"), name)
        assert _same_bits(run, fast)  # what ran is the compiled path
        reference = mp.simulate(robot, _scenario({}, "RK45"), name)
        assert not _same_bits(run, reference)
        for column in ("pan", "tilt", "pan_error", "tilt_error"):
            gap = np.max(np.abs(run.columns[column] - reference.columns[column]))
            assert gap < 1e-8, (name, column, gap)


def test_a_loop_too_stiff_for_rk45_runs_on_radau(robot, loaded):
    for method in ("RK45", "RK45-fast"):
        with pytest.raises(mp.ScenarioError) as info:
            mp.simulate(robot, _scenario(STIFF, method), "riccati")
        assert info.value.name == "simulation.method"
        assert "'Radau' or 'LSODA'" in str(info.value)
    run = mp.simulate(robot, _scenario(STIFF), "riccati")
    assert run.method == "Radau"
    assert run.method_reason.startswith("stiff: RK45 would need ~1.8e+06")
    assert _same_bits(run, mp.simulate(robot, _scenario(STIFF, "Radau"), "riccati"))
    assert run.rhs_evaluations < 20_000


def test_what_the_compiled_path_does_not_cover_runs_on_rk45(robot, loaded):
    with pytest.raises(mp.ScenarioError) as info:  # the compiled path's refusal
        mp.simulate(robot, _scenario(UNCOVERED, "RK45-fast"))
    assert info.value.name == "simulation.method"
    run = mp.simulate(robot, _scenario(UNCOVERED))
    assert run.method == "RK45"
    assert run.method_reason == (
        "not compiled: controller.law = 'pd_gravity' with no controller.rate"
    )
    assert _same_bits(run, mp.simulate(robot, _scenario(UNCOVERED, "RK45")))


def test_a_gain_set_besides_the_scenarios_is_chosen_for_by_itself(robot, loaded):
    """Finite-horizon gains are not compiled: the other sets still are."""
    simulation = PointingSimulation(robot, _scenario({"simulation": {"duration": 2}}))
    assert simulation.method == "RK45-fast"
    finite = simulation.run("riccati_finite")
    assert finite.method == "RK45"
    assert "finite-horizon gains" in finite.method_reason
    assert simulation.run("optimal").method == "RK45-fast"


def test_a_run_where_a_stop_binds_runs_compiled_and_is_the_rk45_run(robot, loaded):
    """The tilt thrown down onto its stop: the compiled path models it."""
    changes = {
        "target": {"position": [6.0, 0.0, -4.0]},
        "arm": {"initial_velocity": [0.0, -6.0]},
        "simulation": {"duration": 1.5, "gains": "optimal"},
    }
    run = mp.simulate(robot, _scenario(changes))
    assert run.method == "RK45-fast" and run.stops.stop_impacts.tilt >= 1
    reference = mp.simulate(robot, _scenario(changes, "RK45"))
    assert run.stops.stop_impacts == reference.stops.stop_impacts
    for column in ("pan", "tilt", "tilt_at_stop"):
        gap = np.max(np.abs(run.columns[column] - reference.columns[column]))
        assert gap < 1e-8, (column, gap)


def _choice(robot, duration, gains="both"):
    scenario = mp.load_scenario({"simulation": {"duration": duration, "gains": gains}})
    parts = loop_parts(robot, scenario)
    schedules = {name: design_gains(scenario, name) for name in scenario.gain_sets()}
    return auto.auto_method(parts, schedules)


def _saving(evaluations):
    return evaluations * (auto.REFERENCE_EVALUATION_S - auto.COMPILED_EVALUATION_S)


def test_a_new_process_keeps_a_short_run_on_rk45_without_importing(
    robot, loaded, monkeypatch
):
    monkeypatch.delitem(sys.modules, "mobile_pointer.simulation.fast")
    # The paper's 10-s pair: accuracy's floor, 190 evaluations a second each.
    assert _saving(2 * 1900) < auto.COMPILED_IMPORT_S + auto.COMPILED_LOAD_S
    choice = _choice(robot, 10.0)
    assert choice.method == "RK45" and choice.reason.startswith("short: load")
    assert "mobile_pointer.simulation.fast" not in sys.modules  # not imported
    assert choice.load_s == 0.0


def test_an_imported_unloaded_path_is_taken_where_it_pays_its_load(
    robot, loaded, monkeypatch
):
    monkeypatch.setattr(cache, "_loaded", False)
    monkeypatch.setattr(cache, "is_cold", lambda folder: False)
    assert _saving(2 * 380) < auto.COMPILED_LOAD_S < _saving(2 * 19_000)
    assert _choice(robot, 2.0).method == "RK45"
    choice = _choice(robot, 100.0)
    assert choice.method == "RK45-fast" and choice.reason.startswith("compiled: ~")


def test_a_cold_cache_compiles_only_for_a_long_study(robot, loaded, monkeypatch):
    monkeypatch.setattr(cache, "_loaded", False)
    monkeypatch.setattr(cache, "is_cold", lambda folder: True)
    assert _saving(190_000) < cache.COMPILE_SECONDS < _saving(2 * 190_000)
    one = _choice(robot, 1000.0, "optimal")
    assert one.method == "RK45" and one.reason.startswith("short: compile (cold cache)")
    both = _choice(robot, 1000.0)
    assert both.method == "RK45-fast", both
    assert both.reason == (
        f"compiled: ~{_saving(380_000):.2g} s saved > "
        f"compile (cold cache) ~{cache.COMPILE_SECONDS:.2g} s"
    )


def test_the_summary_says_what_ran_and_why(robot, loaded):
    run = mp.simulate(robot, _scenario(UNCOVERED))
    entry = json.loads(json.dumps(summary_document({}, {"optimal": mp.summarize(run)})))
    summary = entry["runs"]["optimal"]
    assert summary["method"] == "auto"
    assert summary["method_run"] == "RK45" == run.method
    assert summary["method_reason"] == run.method_reason
    assert summary["cache_load_s"] == 0.0
    explicit = mp.summarize(mp.simulate(robot, _scenario(UNCOVERED, "Radau")))
    assert (explicit.method, explicit.method_run) == ("Radau", "Radau")
    assert explicit.method_reason == "simulation.method"


_NEW_PROCESS = """
import json, time
import mobile_pointer as mp
from mobile_pointer.simulation import PointingSimulation
robot = mp.load_robot()
scenario = mp.load_scenario({"simulation": {"method": "RK45-fast", "duration": 2}})
start = time.perf_counter()
simulation = PointingSimulation(robot, scenario)  # imports the compiled path
out = []
for _ in range(2):
    run = simulation.run("optimal")  # the first loads it
    out.append([time.perf_counter() - start, run.cache_load_s, run.wall_time_s])
    start = time.perf_counter()
print(json.dumps(out))
"""


def test_a_new_process_reports_the_load_apart_from_the_integration():
    done = subprocess.run(
        [sys.executable, "-c", _NEW_PROCESS],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    (first, load, wall), (_, again, second) = json.loads(done.stdout)
    assert load > 0.05 and again == 0.0  # loaded once, by the first run
    assert load + wall <= first  # both inside the first run's time, apart
    assert wall < load  # 2 s of paper run: milliseconds against the load
    assert second < load
