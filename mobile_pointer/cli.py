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
from typing import Any

from .errors import MobilePointerError

__all__ = ["main"]

LOG = logging.getLogger("mobile_pointer")
EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} is not >= 1")
    return value


def _emit(document: dict[str, Any], as_json: bool, text: Callable[[], str]) -> None:
    if as_json:
        json.dump(document, sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
    else:
        print(text())


def _cmd_check(args: argparse.Namespace) -> int:
    from .check import cross_check, format_report
    from .robot import load_robot

    report = cross_check(load_robot(args.urdf), samples=args.samples, seed=args.seed)
    _emit(report, args.json, lambda: format_report(report))
    return EXIT_OK


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(  # exits with 2 on bad arguments
        prog="mobile-pointer",
        description="Pan/tilt pointing on a mobile robot (Gomes & Ferreira), "
        "checked against Pinocchio.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress")
    sub = parser.add_subparsers(dest="command", required=True)

    check = sub.add_parser(
        "check",
        help="dynamics cross-check: Pinocchio vs the "
        "hand-derived model vs the paper as printed",
    )
    check.add_argument(
        "--samples",
        type=_positive_int,
        default=1000,
        help="number of random states (default 1000)",
    )
    check.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    check.add_argument(
        "--urdf", default=None, help="URDF file (default: the package's)"
    )
    check.add_argument("--json", action="store_true", help="print JSON only")
    check.set_defaults(handler=_cmd_check)
    return parser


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
        print(f"mobile-pointer: error: {exc}", file=sys.stderr)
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
