"""The Python entry points a user calls: simulate a scenario, save its results.

``mp.simulate`` takes the scenario (a file, a table or a loaded one) and
finds its robot; ``mp.save`` writes the same results folder as
``mobile-pointer simulate`` (summary, CSVs, figures, animation), through the
same writer. Both sit on top of the layers (like the command line, which
calls them), so ``import mobile_pointer`` stays light: the views load only
when a folder is saved.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from os import PathLike
from pathlib import Path
from typing import Any, Literal, overload

from .control import GAIN_SETS, GainSet
from .errors import InvalidInputError, ScenarioError
from .robot import Robot
from .scenario import GAIN_CHOICES, Scenario, load_scenario, resolve_scenario, robot_for
from .simulation import PointingSimulation, Run

__all__ = ["save", "simulate"]

LOG = logging.getLogger("mobile_pointer")
ScenarioLike = Scenario | Mapping[str, Any] | str | PathLike[str] | None


def _scenario(scenario: ScenarioLike) -> Scenario:
    if scenario is None:
        return load_scenario({})
    if isinstance(scenario, Scenario):
        return scenario
    return load_scenario(scenario if isinstance(scenario, Mapping) else Path(scenario))


def _robot(robot: Robot | None, scenario: Scenario) -> Robot:
    """The scenario's robot, or the one given if it is that robot."""
    if robot is None:
        return robot_for(scenario)
    config = scenario.robot.config
    default = type(scenario.robot)().config
    if config != default and robot.name != robot_for(scenario).name:
        raise ScenarioError(
            "robot.config",
            config,
            f"the robot passed to simulate ({robot.name!r}), or no robot "
            "(simulate then loads the scenario's)",
            "the scenario was written for another robot",
        )
    return robot


@overload
def simulate(
    robot: Robot | None = None,
    scenario: ScenarioLike = None,
    gains: GainSet = "optimal",
) -> Run: ...


@overload
def simulate(
    robot: Robot | None,
    scenario: ScenarioLike,
    gains: Literal["both", "all", "scenario"],
) -> dict[str, Run]: ...


def simulate(
    robot: Robot | None = None,
    scenario: ScenarioLike = None,
    gains: str = "optimal",
) -> Run | dict[str, Run]:
    """Run a scenario with one gain set, or several.

    Args:
        robot: The robot; None takes the scenario's ``[robot] config``. A
            robot other than the one the scenario names is refused.
        scenario: A loaded scenario, a TOML file, a table, or None (the
            paper's).
        gains: One of ``GAIN_SETS`` (returns one run), or ``"both"``,
            ``"all"`` (several), or ``"scenario"`` (the scenario's
            ``simulation.gains``).

    Returns:
        The run, or runs by gain-set name for a selection of several.

    Raises:
        InvalidInputError: For an unknown ``gains``.
        ScenarioError: If the scenario cannot be run on this robot.

    Example:
        >>> import mobile_pointer as mp
        >>> runs = mp.simulate(scenario="examples/tiago.toml", gains="both")
        >>> mp.save(runs, "results-tiago")  # doctest: +SKIP
    """
    sc = _scenario(scenario)
    chosen = _robot(robot, sc)
    simulation = PointingSimulation(chosen, sc)
    if gains in GAIN_SETS:
        return simulation.run(gains)
    if gains != "scenario":
        if gains not in GAIN_CHOICES:
            raise InvalidInputError(
                "gains", gains, f"one of {[*GAIN_CHOICES, 'scenario']}"
            )
        data = sc.as_dict()
        data["simulation"]["gains"] = gains
        sc = resolve_scenario(data, sc.source)
        simulation = PointingSimulation(chosen, sc)
    simulation.require_affordable(sc.gain_sets())
    return {name: simulation.run(name) for name in sc.gain_sets()}


def save(runs: Run | Mapping[str, Run], folder: str | PathLike[str]) -> dict[str, Any]:
    """Write a results folder: what ``mobile-pointer simulate --out`` writes.

    ``summary.json``, ``trajectory_<gains>.csv`` per run, the four figures
    and ``animation.html``, written beside the folder and swapped in whole
    (an earlier results folder is replaced; any other folder is refused).

    Args:
        runs: One run, or runs by gain-set name (the same scenario).
        folder: The output folder.

    Returns:
        The summary document, with ``written`` (the paths) and, if a view
        could not be made, ``view_errors``.

    Raises:
        OutputFolderError: If ``folder`` may not be written or replaced.
        InvalidInputError: For a run that does not carry its scenario and
            robot (one not made by :func:`simulate`).
    """
    from .results import summarize, summary_document, write_results
    from .views import save_figures, write_recording

    if isinstance(runs, Run):
        runs = {runs.name: runs}
    first = next(iter(runs.values()))
    scenario, robot = first.scenario, first.robot
    if scenario is None or robot is None:
        raise InvalidInputError(
            "runs", first.name, "runs made by mobile_pointer.simulate"
        )
    summaries = {name: summarize(run) for name, run in runs.items()}
    document = summary_document(scenario.as_dict(), summaries)
    for summary in summaries.values():
        for warning in summary.warnings:
            LOG.warning("warning: %s", warning)
    shown = runs.get(scenario.animation.gains)
    if shown is None:
        shown = first
        LOG.warning(
            "animation.gains = %r was not simulated; the animation shows the %s gains",
            scenario.animation.gains,
            shown.name,
        )
    target = scenario.target.position

    def animation(out: Path) -> None:
        write_recording(
            out / "animation.html", robot, target, shown, scenario.animation.frame_rate
        )

    views = {
        "figures": lambda out: save_figures(runs, target, out),
        "animation.html": animation,
    }
    written, failed = write_results(Path(folder), document, runs, views)
    if failed:
        document = {**document, "view_errors": failed}
    return {**document, "written": [str(path) for path in written]}
