"""Command line: ``mobile-pointer`` (also ``python -m mobile_pointer``).

Exit codes: 0 success, 2 bad input (the message names the key or value and
the valid range), 1 internal failure. With ``--json`` stdout carries only the
JSON document; messages go to stderr.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from . import __version__
from .errors import (
    MAX_VALUE_TEXT,
    InvalidInputError,
    MobilePointerError,
    OutputFolderError,
    ScenarioFileError,
)
from .reports import gains_text, simulate_text

__all__ = ["main"]

LOG = logging.getLogger("mobile_pointer")
EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2
#: Robots known by name; any other ``--robot`` is a config TOML file.
ROBOTS = ("paper", "tiago", "pr2")
ROBOT_HELP = (
    "paper|tiago|pr2|FILE.toml: the robot (default: the scenario's robot.config, "
    "'paper')"
)


def _integer(low: int, high: int | None = None) -> Callable[[str], int]:
    """Type for argparse: an integer in low..high (exit code 2 otherwise)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if high is None and value < low:
            raise argparse.ArgumentTypeError(f"{value} is not >= {low}")
        if high is not None and not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value} is not in {low}..{high}")
        return value

    return parse


def _emit(document: dict[str, Any], as_json: bool, text: Callable[[], str]) -> None:
    if as_json:
        json.dump(document, sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
    else:
        print(text())


def _cmd_check(args: argparse.Namespace) -> int:
    from .paper import cross_check, format_report
    from .robot import load_robot

    report = cross_check(load_robot(args.urdf), samples=args.samples, seed=args.seed)
    _emit(report, args.json, lambda: format_report(report))
    return EXIT_OK


def _scenario(args: argparse.Namespace, override_gains: bool = True) -> Any:
    from .simulation import load_scenario, resolve_scenario

    scenario = load_scenario(args.config)
    if override_gains and getattr(args, "gains", None):
        data = scenario.as_dict()
        data["simulation"]["gains"] = args.gains
        scenario = resolve_scenario(data, scenario.source)
    return scenario


def _robot(args: argparse.Namespace, scenario: Any) -> Any:
    """``--robot``, else ``--urdf``, else the scenario's ``robot.config``."""
    from .robot import load_robot

    choice = getattr(args, "robot", None) or getattr(args, "urdf", None)
    if choice is None:
        config = scenario.robot.config
        choice = (
            config
            if config in ROBOTS or Path(config).is_absolute()
            else (str(scenario.base_dir / config))
        )
    return load_robot(choice)


def _cmd_simulate(args: argparse.Namespace) -> int:
    from .simulation import (
        PointingSimulation,
        check_output_folder,
        require_output_limits,
        summary_document,
        write_results,
    )
    from .views import save_figures

    out = Path(args.out)
    check_output_folder(out)
    scenario = _scenario(args)
    require_output_limits(scenario)
    robot = _robot(args, scenario)
    simulation = PointingSimulation(robot, scenario)
    simulation.require_affordable(scenario.gain_sets())
    runs = {}
    for name in scenario.gain_sets():
        LOG.info("simulating with the %s gains ...", name)
        runs[name] = simulation.run(name)
    document = summary_document(scenario.as_dict(), runs)
    for run in document["runs"].values():
        for warning in run["warnings"]:
            LOG.warning("warning: %s", warning)
    target = scenario.target.position
    shown = runs.get(scenario.animation.gains)
    if shown is None:
        shown = next(iter(runs.values()))
        LOG.warning(
            "animation.gains = %r was not simulated; the animation shows the %s gains",
            scenario.animation.gains,
            shown.name,
        )

    def write_animation(folder: Path) -> None:
        from .views import write_recording

        write_recording(
            folder / "animation.html",
            robot,
            target,
            shown,
            scenario.animation.frame_rate,
        )

    writers = [lambda d: save_figures(runs, target, d), write_animation]
    written = write_results(out, document, runs, writers)
    for path in written:
        print(f"wrote {path}", file=sys.stderr)
    _emit(document, args.json, lambda: simulate_text(document, out))
    return EXIT_OK


def _cmd_view(args: argparse.Namespace) -> int:
    from .simulation import PointingSimulation, require_output_limits
    from .views.live import live_view

    scenario = _scenario(args, override_gains=False)
    require_output_limits(scenario)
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
    from .simulation import gain_report

    scenario = _scenario(args)
    report = gain_report(scenario)
    report["assumptions"]["robot"] = _robot(args, scenario).name
    _emit(report, args.json, lambda: gains_text(report))
    return EXIT_OK


def _cmd_sweep(args: argparse.Namespace) -> int:
    from .sweeps import EngineOptions, expand_cases, load_sweep, run_sweep
    from .sweeps.summary import sweep_summary, sweep_text
    from .views.sweep_plots import save_sweep_figures

    spec = load_sweep(args.config)  # all checked before any cluster starts
    cases = expand_cases(spec)
    options = EngineOptions(args.scheduler, args.workers)
    outcome = run_sweep(spec, cases, args.out, options)
    table = outcome.store.read({c.id for c in cases})
    document = sweep_summary(spec, cases, outcome, table)
    document["figures"] = [str(p) for p in save_sweep_figures(spec, table, args.out)]
    _emit(document, args.json, lambda: sweep_text(document))
    return EXIT_OK


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(  # exits with 2 on bad arguments
        prog="mobile-pointer",
        description="Pan/tilt pointing on a mobile robot (Gomes & Ferreira), "
        "checked against Pinocchio.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress")
    parser.add_argument(
        "--version", action="version", version=f"mobile-pointer {__version__}"
    )
    sub = parser.add_subparsers(dest="command", required=True)

    from .simulation import GAIN_CHOICES

    simulate = sub.add_parser(
        "simulate",
        help="run a scenario (default: the "
        "paper's) and write results, figures, animation",
    )
    simulate.add_argument("--config", default=None, help="scenario TOML file")
    simulate.add_argument(
        "--gains",
        choices=GAIN_CHOICES,
        default=None,
        help="gain sets to simulate (default: the scenario's, "
        "'both' = optimal and riccati)",
    )
    simulate.add_argument(
        "--out", default="results", help="output directory (default: results/)"
    )
    simulate.add_argument(
        "--urdf", default=None, help="URDF file (default: the package's)"
    )
    simulate.add_argument("--robot", default=None, help=ROBOT_HELP)
    simulate.add_argument(
        "--json", action="store_true", help="print the summary JSON on stdout"
    )
    simulate.set_defaults(handler=_cmd_simulate)

    from .control import GAIN_SETS

    view = sub.add_parser(
        "view", help="live meshcat view in a browser (server on 127.0.0.1 only)"
    )
    view.add_argument("--config", default=None, help="scenario TOML file")
    view.add_argument(
        "--gains",
        choices=GAIN_SETS,
        default=None,
        help="gain set to show (default: the scenario's animation.gains)",
    )
    view.add_argument(
        "--port",
        type=_integer(1024, 65535),
        default=7000,
        help="web port (default 7000; the next free one if taken)",
    )
    view.add_argument("--urdf", default=None, help="URDF file (default: the package's)")
    view.add_argument("--robot", default=None, help=ROBOT_HELP)
    view.set_defaults(handler=_cmd_view)

    gains = sub.add_parser("gains", help="Table 3, computed: optimal and Riccati gains")
    gains.add_argument("--config", default=None, help="scenario TOML file")
    gains.add_argument("--json", action="store_true", help="print JSON only")
    gains.add_argument("--robot", default=None, help=ROBOT_HELP)
    gains.set_defaults(handler=_cmd_gains)

    check = sub.add_parser(
        "check",
        help="dynamics cross-check: Pinocchio vs the "
        "hand-derived model vs the paper as printed",
    )
    from .paper.check import MAX_SAMPLES

    check.add_argument(
        "--samples",
        type=_integer(1, MAX_SAMPLES),
        default=1000,
        help=f"number of random states, 1..{MAX_SAMPLES} (default 1000; "
        "the most takes about 10 s)",
    )
    check.add_argument(
        "--seed", type=_integer(0), default=0, help="random seed, >= 0 (default 0)"
    )
    check.add_argument(
        "--urdf", default=None, help="URDF file (default: the package's)"
    )
    check.add_argument("--json", action="store_true", help="print JSON only")
    check.set_defaults(handler=_cmd_check)

    sweep = sub.add_parser("sweep", help="many cases on Dask: grids, Monte Carlo")
    sweep.add_argument("--config", required=True, help="sweep TOML file")
    sweep.add_argument("--scheduler", default=None, help="tcp://HOST:PORT of a cluster")
    sweep.add_argument(
        "--workers", type=_integer(1, 1024), default=None, help="local workers"
    )
    sweep.add_argument("--out", default="sweep_results", help="output directory")
    sweep.add_argument("--json", action="store_true", help="print the summary JSON")
    sweep.set_defaults(handler=_cmd_sweep)
    return parser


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
    args = _parser().parse_args(argv)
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
