"""Writing a simulation's results: all files, or none.

Every file is first written into a staging directory beside the output
directory; only when all of them are complete are they moved into place
(``os.replace``, atomic per file). A failure on the way leaves the output
directory as it was.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from .configuration import ARM_JOINTS
from .simulation import CSV_COLUMNS, Run

__all__ = ["summary_document", "write_csv", "write_results"]


def summary_document(
    scenario_dict: dict[str, Any], runs: Mapping[str, Run]
) -> dict[str, Any]:
    """The ``summary.json`` document (see the design notes, section 3)."""
    document: dict[str, Any] = {
        "scenario": scenario_dict,
        "runs": {name: run.summary() for name, run in runs.items()},
    }
    if "optimal" in runs and "riccati" in runs:
        optimal, riccati = runs["optimal"].summary(), runs["riccati"].summary()
        document["comparison"] = {
            "initial_torque_ratio_riccati_to_optimal": {
                joint: abs(riccati["initial_torque"][joint])
                / abs(optimal["initial_torque"][joint])
                for joint in ARM_JOINTS
            },
            "peak_torque_ratio_riccati_to_optimal": {
                joint: riccati["peak_torque"][joint] / optimal["peak_torque"][joint]
                for joint in ARM_JOINTS
            },
        }
    return document


def write_csv(run: Run, path: Path) -> None:
    """Write a run's sampled trajectory (header line, one row per sample)."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_COLUMNS)
        columns = [run.columns[name] for name in CSV_COLUMNS]
        for row in zip(*columns, strict=True):
            writer.writerow([repr(float(v)) for v in row])


def write_results(
    out_dir: Path,
    document: dict[str, Any],
    runs: Mapping[str, Run],
    extra_writers: Sequence[Callable[[Path], object]] = (),
) -> list[Path]:
    """Write summary, CSVs and the extra files, atomically into ``out_dir``.

    Trajectory CSVs left in ``out_dir`` by an earlier run with other gain sets
    are removed, so the folder always matches its ``summary.json``.

    Args:
        out_dir: Output directory (created if missing).
        document: The summary document.
        runs: Runs by gain-set name.
        extra_writers: Functions that write more files into the directory
            they are given (figures, animation).

    Returns:
        The final paths of the files written.
    """
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(
        tempfile.mkdtemp(prefix=f".{out_dir.name}.partial-", dir=out_dir.parent)
    )
    try:
        (staging / "summary.json").write_text(
            json.dumps(document, indent=2, allow_nan=False) + "\n", encoding="utf-8"
        )
        for name, run in runs.items():
            write_csv(run, staging / f"trajectory_{name}.csv")
        for writer in extra_writers:
            writer(staging)
        out_dir.mkdir(exist_ok=True)
        written = []
        for item in sorted(staging.iterdir()):
            target = out_dir / item.name
            os.replace(item, target)
            written.append(target)
        # A trajectory of a gain set not run this time would contradict the
        # new summary: remove it (only files of this pattern, never others).
        for stale in out_dir.glob("trajectory_*.csv"):
            if stale not in written:
                stale.unlink()
        return written
    finally:
        shutil.rmtree(staging, ignore_errors=True)
