"""Helpers of the sweep tests: sweep files, the command in a subprocess, tables."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq

ROOT = Path(__file__).resolve().parents[2]
#: Columns that differ between two runs of the same case.
VOLATILE = ("wall_time_s", "worker", "case")
#: 40 paper-length cases on RK45 (about 0.2 s each), 2 per task: a few
#: seconds on 2 workers, long enough to kill something in the middle.
LONG = """
batch = 2
samples = 40
seed = 3
[base.simulation]
method = "RK45"
[[axis]]
key = "arm.initial_position"
uniform = [[-3.0, -0.4], [3.0, 1.0]]
"""


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def command(*args: str) -> list[str]:
    return [sys.executable, "-m", "mobile_pointer", "sweep", *args]


def environment() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def start(*args: str, cwd: Path) -> subprocess.Popen:
    """The command in its own session (a Ctrl-C reaches its whole group)."""
    return subprocess.Popen(
        command(*args),
        cwd=cwd,
        env=environment(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def run(*args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        command(*args),
        cwd=cwd,
        env=environment(),
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def rows(out: Path) -> list[dict]:
    """Every stored row, by case id, without the columns that vary per run."""
    parts = sorted((out / "cases").glob("part-*.parquet"))
    found = [r for p in parts for r in pq.read_table(p).to_pylist()]
    return [{k: v for k, v in r.items() if k not in VOLATILE} for r in found]
