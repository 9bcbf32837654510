"""The command line's arguments: sub-commands, options, their ranges."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from ._version import __version__
from .choices import GAIN_CHOICES, GAIN_SETS, MAX_CHECK_SAMPLES

__all__ = ["ROBOT_HELP", "build_parser", "integer"]

#: A sub-command's handler: parsed arguments in, exit code out.
Handler = Callable[[argparse.Namespace], int]
ROBOT_HELP = (
    "paper|tiago|pr2|FILE.toml: the robot (default: the scenario's robot.config, "
    "'paper')"
)


def integer(low: int, high: int | None = None) -> Callable[[str], int]:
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


def build_parser(handlers: dict[str, Handler]) -> argparse.ArgumentParser:
    """The parser; each sub-command calls ``handlers[name](args)``."""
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
    simulate.set_defaults(handler=handlers["simulate"])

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
        type=integer(1024, 65535),
        default=7000,
        help="web port (default 7000; the next free one if taken)",
    )
    view.add_argument("--urdf", default=None, help="URDF file (default: the package's)")
    view.add_argument("--robot", default=None, help=ROBOT_HELP)
    view.set_defaults(handler=handlers["view"])

    gains = sub.add_parser("gains", help="Table 3, computed: optimal and Riccati gains")
    gains.add_argument("--config", default=None, help="scenario TOML file")
    gains.add_argument("--json", action="store_true", help="print JSON only")
    gains.add_argument("--robot", default=None, help=ROBOT_HELP)
    gains.set_defaults(handler=handlers["gains"])

    check = sub.add_parser(
        "check",
        help="dynamics cross-check: Pinocchio vs the "
        "hand-derived model vs the paper as printed",
    )
    check.add_argument(
        "--samples",
        type=integer(1, MAX_CHECK_SAMPLES),
        default=1000,
        help=f"number of random states, 1..{MAX_CHECK_SAMPLES} (default 1000; "
        "the most takes about 10 s)",
    )
    check.add_argument(
        "--seed", type=integer(0), default=0, help="random seed, >= 0 (default 0)"
    )
    check.add_argument(
        "--urdf", default=None, help="URDF file (default: the package's)"
    )
    check.add_argument("--json", action="store_true", help="print JSON only")
    check.set_defaults(handler=handlers["check"])

    sweep = sub.add_parser("sweep", help="many cases on Dask: grids, Monte Carlo")
    sweep.add_argument("--config", required=True, help="sweep TOML file")
    sweep.add_argument("--scheduler", default=None, help="tcp://HOST:PORT of a cluster")
    sweep.add_argument(
        "--workers", type=integer(1, 1024), default=None, help="local workers"
    )
    sweep.add_argument("--out", default="results-sweep", help="output directory")
    sweep.add_argument("--json", action="store_true", help="print the summary JSON")
    sweep.set_defaults(handler=handlers["sweep"])
    return parser
