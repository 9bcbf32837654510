"""The Python API a user meets first: the scenario's robot, several gain sets,
figures in one call, and a results folder equal to the command line's."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mobile_pointer as mp

ROOT = Path(__file__).resolve().parents[1]
SHORT = {"simulation": {"duration": 1.0}}


def test_a_scenario_runs_on_its_own_robot_when_none_is_given():
    path = ROOT / "examples" / "tiago.toml"
    scenario = mp.load_scenario(path)
    run = mp.simulate(scenario=path)
    assert run.robot_name == "tiago"
    by_hand = mp.simulate(mp.load_robot("tiago"), scenario)
    np.testing.assert_array_equal(run.columns["pan"], by_hand.columns["pan"])


def test_a_robot_the_scenario_was_not_written_for_is_refused(robot):
    scenario = mp.load_scenario(ROOT / "examples" / "tiago.toml")
    with pytest.raises(mp.ScenarioError, match=r"robot\.config"):
        mp.simulate(robot, scenario)
    # A custom robot on a scenario that names none is the user's choice.
    assert mp.simulate(robot, mp.load_scenario(SHORT)).robot_name == "paper"


def test_both_gain_sets_at_once_equal_each_alone(robot):
    runs = mp.simulate(robot, SHORT, gains="both")
    assert sorted(runs) == ["optimal", "riccati"]
    for name, run in runs.items():
        alone = mp.simulate(robot, SHORT, gains=name)
        np.testing.assert_array_equal(run.columns["tilt"], alone.columns["tilt"])
    scenario_choice = mp.simulate(
        robot, {"simulation": {"duration": 1.0, "gains": "all"}}, gains="scenario"
    )
    assert sorted(scenario_choice) == ["optimal", "riccati", "riccati_finite"]
    with pytest.raises(mp.InvalidInputError, match="gains"):
        mp.simulate(robot, SHORT, gains="bothh")


def test_figures_from_a_run_alone(robot):
    run = mp.simulate(robot, SHORT)
    figures = mp.draw_figures(run)
    assert sorted(figures) == sorted(
        ["path.png", "states.png", "torques.png", "errors.png"]
    )
    (ax,) = figures["path.png"].axes
    (arrow,) = [line for line in ax.get_lines() if "target" in line.get_label()]
    target = mp.load_scenario(SHORT).target.position  # found from the run alone
    assert f"({', '.join(f'{v:g}' for v in target)}) m" in arrow.get_label()


def test_save_writes_what_the_command_line_writes(tmp_path):
    config = tmp_path / "short.toml"
    # The integrator named: "auto" may choose apart in two processes.
    config.write_text("[simulation]\nduration = 1.0\nmethod = 'RK45'\n")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "mobile_pointer",
            "simulate",
            "--config",
            str(config),
            "--out",
            str(tmp_path / "cli"),
        ],
        check=True,
        capture_output=True,
    )
    runs = mp.simulate(scenario=config, gains="scenario")
    document = mp.save(runs, tmp_path / "api")
    cli, api = tmp_path / "cli", tmp_path / "api"
    assert sorted(p.name for p in api.iterdir()) == sorted(
        p.name for p in cli.iterdir()
    )
    for name in ("trajectory_optimal.csv", "trajectory_riccati.csv"):
        assert (api / name).read_text() == (cli / name).read_text()
    ours, theirs = (json.loads((d / "summary.json").read_text()) for d in (api, cli))
    for gains in ("optimal", "riccati"):
        ours["runs"][gains].pop("wall_time_s")
        theirs["runs"][gains].pop("wall_time_s")
    assert ours == theirs
    written = {Path(p).name for p in document["written"]}
    assert written == {p.name for p in api.iterdir()} - {".mobile-pointer.json"}
    # Saving again replaces the folder (it carries the manifest) ...
    mp.save(runs, api)
    # ... but a folder of the user's own is refused.
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    with pytest.raises(mp.OutputFolderError):
        mp.save(runs, mine)
    assert (mine / "notes.txt").read_text() == "keep me"


def test_a_hand_made_run_cannot_be_saved_without_its_scenario(robot, tmp_path):
    import dataclasses

    run = dataclasses.replace(mp.simulate(robot, SHORT), scenario=None)
    with pytest.raises(mp.InvalidInputError, match="runs"):
        mp.save(run, tmp_path / "out")
    assert not (tmp_path / "out").exists()
