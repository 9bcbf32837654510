"""Running a study script of ``examples/`` in its quick mode, as a user would."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def quick_tables(name: str, out: Path) -> tuple[list[str], str]:
    """Run ``examples/NAME --quick --out OUT``; its table lines and its stdout.

    Args:
        name: The script's file name, e.g. ``"perception.py"``.
        out: Its output folder.

    Returns:
        The printed lines that are markdown table rows (``|`` first), and
        the whole standard output.
    """
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / name), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    lines = [line for line in result.stdout.splitlines() if line.startswith("|")]
    return lines, result.stdout
