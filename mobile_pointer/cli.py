"""Command line: ``mobile-pointer`` (also ``python -m mobile_pointer``).

Exit codes: 0 success, 2 bad input (the message names the key or value and
the valid range), 1 internal failure. With ``--json`` stdout carries only the
JSON document; messages go to stderr.
"""

from __future__ import annotations

import argparse
import itertools
import json
import logging
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from .cli_parser import build_parser
from .errors import (
    MAX_VALUE_TEXT,
    InvalidInputError,
    MobilePointerError,
    OutputFolderError,
    ScenarioFileError,
)

__all__ = ["main"]

LOG = logging.getLogger("mobile_pointer")
EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2


def _emit(document: dict[str, Any], as_json: bool, text: Callable[[], str]) -> None:
    if as_json:
        json.dump(document, sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
    else:
        print(text())


def _cmd_check(args: argparse.Namespace) -> int:
    from .robot import PaperRobot, load_robot

    robot = load_robot() if args.urdf is None else PaperRobot(Path(args.urdf))
    from .paper import cross_check, format_report

    report = cross_check(robot, samples=args.samples, seed=args.seed)
    _emit(report, args.json, lambda: format_report(report))
    return EXIT_OK


def _scenario(args: argparse.Namespace, override_gains: bool = True) -> Any:
    from .scenario import load_scenario, resolve_scenario

    scenario = load_scenario(args.config)
    if override_gains and getattr(args, "gains", None):
        data = scenario.as_dict()
        data["simulation"]["gains"] = args.gains
        scenario = resolve_scenario(data, scenario.source)
    return scenario


def _is_scenario(path: str) -> bool:
    """Whether a file's top-level tables are a scenario's sections."""
    import dataclasses
    import tomllib

    from .scenario import Scenario

    sections = {f.name for f in dataclasses.fields(Scenario)} - {"robot"}
    try:
        if Path(path).stat().st_size > 1_000_000:  # no scenario is this big
            return False
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeError, tomllib.TOMLDecodeError):
        return False
    return bool(sections & set(data))


def _robot(args: argparse.Namespace, scenario: Any) -> Any:
    """``--robot``, else ``--urdf``, else the scenario's ``robot.config``.

    ``--urdf`` is always a URDF laid out as the paper's; ``--robot`` a name
    or a robot config.
    """
    from .robot import PaperRobot, load_robot
    from .scenario import robot_for

    if getattr(args, "robot", None):
        try:
            return load_robot(args.robot)
        except MobilePointerError:
            if _is_scenario(args.robot):
                raise InvalidInputError(
                    "--robot",
                    args.robot,
                    "a robot name or a robot config",
                    f"it is a scenario: pass it as --config {args.robot}",
                ) from None
            raise
    if getattr(args, "urdf", None):
        return PaperRobot(Path(args.urdf))
    return robot_for(scenario)


def _cmd_simulate(args: argparse.Namespace) -> int:
    from .results import check_output_folder
    from .scenario import require_output_limits

    out = Path(args.out)
    check_output_folder(out)
    scenario = _scenario(args)
    require_output_limits(scenario)
    from .api import save
    from .results import simulate_text, summarize
    from .simulation import PointingSimulation

    robot = _robot(args, scenario)
    simulation = PointingSimulation(robot, scenario)
    simulation.require_affordable(scenario.gain_sets())
    runs = {}
    for name in scenario.gain_sets():
        LOG.info("simulating with the %s gains ...", name)
        runs[name] = simulation.run(name)
    document = save(runs, out)
    for path in document.pop("written"):
        print(f"wrote {path}", file=sys.stderr)
    for view, error in document.get("view_errors", {}).items():
        LOG.warning(
            "warning: could not make %s (%s); the numbers are written", view, error
        )
    summaries = {name: summarize(run) for name, run in runs.items()}
    _emit(document, args.json, lambda: simulate_text(summaries, out))
    return EXIT_OK


def _cmd_view(args: argparse.Namespace) -> int:
    from .scenario import require_output_limits

    scenario = _scenario(args, override_gains=False)
    require_output_limits(scenario)
    from .simulation import PointingSimulation
    from .views.live import live_view

    name = args.gains or scenario.animation.gains
    robot = _robot(args, scenario)
    print(f"simulating with the {name} gains ...", file=sys.stderr)
    run = PointingSimulation(robot, scenario).run(name)
    return live_view(
        robot,
        scenario.target.position,
        run,
        scenario.animation.frame_rate,
        port=args.port,
    )


def _cmd_gains(args: argparse.Namespace) -> int:
    from .scenario import gain_report

    scenario = _scenario(args)
    from .results import gains_text

    report = gain_report(scenario, _robot(args, scenario).name)
    _emit(report.to_json(), args.json, lambda: gains_text(report))
    return EXIT_OK


def _cmd_sweep(args: argparse.Namespace) -> int:
    from .sweeps import iter_cases, load_sweep
    from .sweeps.cluster import check_scheduler, check_workers

    spec = load_sweep(args.config)  # all checked before any cluster starts
    if args.scheduler:
        check_scheduler(args.scheduler)
    else:
        check_workers(args.workers)

    cases = iter_cases(spec)  # each made as it is dispatched
    first = next(cases, None)
    from .sweeps import EngineOptions, run_sweep
    from .sweeps.engine import open_store
    from .sweeps.summary import sweep_summary, sweep_text
    from .views.sweep_plots import save_sweep_figures

    options = EngineOptions(args.scheduler, args.workers)
    store = open_store(spec, first, args.out)  # the folder's, checked and held
    try:
        every = cases if first is None else itertools.chain([first], cases)
        outcome = run_sweep(spec, every, store, options)
        table = store.read(set(outcome.cases.index))
        document = sweep_summary(spec, outcome, table)
        figures = save_sweep_figures(spec, table, store.root)
        store.add_files(figures)
    finally:
        store.close()
    document["figures"] = [str(p) for p in figures]
    _emit(document, args.json, lambda: sweep_text(document))
    return EXIT_OK


def _message(exc: MobilePointerError) -> str:
    """The error in the command line's terms: files and folders by option."""
    options = {ScenarioFileError: "--config", OutputFolderError: "--out"}
    for kind, option in options.items():
        if isinstance(exc, kind) and isinstance(exc, InvalidInputError):
            value = str(exc.value)
            if len(value) > MAX_VALUE_TEXT:  # a path of thousands of bytes
                value = f"{value[: MAX_VALUE_TEXT - 20]}... ({len(value)} characters)"
            text = f"{option} {value} is invalid; expected {exc.valid}"
            return f"{text} ({exc.detail})" if exc.detail else text
    return str(exc)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return its exit code."""
    args = build_parser(
        {
            "simulate": _cmd_simulate,
            "view": _cmd_view,
            "gains": _cmd_gains,
            "check": _cmd_check,
            "sweep": _cmd_sweep,
        }
    ).parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING,
        format="%(message)s",
        stream=sys.stderr,
    )
    try:
        return args.handler(args)
    except MobilePointerError as exc:  # raised on purpose: the user can fix it
        print(f"mobile-pointer: error: {_message(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # e.g. piped into `head`: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except Exception:  # a bug: say so, with the traceback
        LOG.exception("mobile-pointer: internal failure")
        return EXIT_FAILURE


if __name__ == "__main__":
    sys.exit(main())
