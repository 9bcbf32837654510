"""Writing a simulation's results: never half-written.

Every file is first written into a staging directory; only when all of them
are complete, and every name is known to be free or a file, are they moved
into place (``os.replace``, atomic per file). A failure before that leaves
the output directory as it was; the output folder is checked before any
work starts (:func:`check_output_folder`).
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

from ..errors import OutputFolderError
from ..robot import ARM_JOINTS
from .run import CSV_COLUMNS, Run

__all__ = ["check_output_folder", "summary_document", "write_csv", "write_results"]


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
            f"{key}_ratio_riccati_to_optimal": {
                joint: _ratio(riccati[key][joint], optimal[key][joint])
                for joint in ARM_JOINTS
            }
            for key in ("initial_torque", "peak_torque")
        }
    return document


def _ratio(numerator: float, denominator: float) -> float | None:
    """|numerator / denominator|, or None (JSON null) for a zero denominator."""
    return abs(numerator / denominator) if denominator != 0.0 else None


def write_csv(run: Run, path: Path) -> None:
    """Write a run's sampled trajectory (header line, one row per sample)."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_COLUMNS)
        columns = [run.columns[name] for name in CSV_COLUMNS]
        for row in zip(*columns, strict=True):
            writer.writerow([repr(float(v)) for v in row])


def check_output_folder(out_dir: Path) -> None:
    """Fail early, before any work, if results could not be written.

    ``out_dir`` must be a writable directory, or not exist under a writable
    directory (it is then created when the results are written). Nothing is
    left behind here (a probe directory is created and removed).

    Raises:
        OutputFolderError: Saying what is wrong.
    """
    out_dir = Path(out_dir)
    existing = out_dir
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    valid = "a writable directory, or a new path under one"
    if not existing.is_dir():
        raise OutputFolderError(
            "output folder", str(out_dir), valid, f"{existing} is a file"
        )
    try:  # the only sure test of writability: write (and remove) something
        shutil.rmtree(tempfile.mkdtemp(prefix=".probe-", dir=existing))
    except OSError as exc:
        raise OutputFolderError(
            "output folder",
            str(out_dir),
            valid,
            f"cannot write in {existing}: {exc.strerror}",
        ) from None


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
    check_output_folder(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    # Stage inside the folder if it exists (same file system, and it is the
    # place we know is writable), else beside it.
    home = out_dir if out_dir.is_dir() else out_dir.parent
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.partial-", dir=home))
    try:
        (staging / "summary.json").write_text(
            json.dumps(document, indent=2, allow_nan=False) + "\n", encoding="utf-8"
        )
        for name, run in runs.items():
            write_csv(run, staging / f"trajectory_{name}.csv")
        for writer in extra_writers:
            writer(staging)
        out_dir.mkdir(exist_ok=True)
        for item in staging.iterdir():  # check every name before moving any
            if (out_dir / item.name).is_dir():
                raise OutputFolderError(
                    "output folder",
                    str(out_dir),
                    "a folder where the result names are free or files",
                    f"{out_dir / item.name} is a directory",
                )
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
