"""Writing a simulation's results: the folder is always one whole run.

The new set is written into a staging folder beside the output folder
(``.<name>.partial-<pid>-XXXX``); once complete, the two are swapped in one
step, so at every instant a reader sees either the complete old set or the
complete new one (:mod:`~mobile_pointer.results.folder`). The output
folder is checked before any work starts (:func:`check_output_folder`).
"""

from __future__ import annotations

import csv
import json
import shutil
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from ..simulation import CSV_COLUMNS, Run
from ..simulation.attitude_loop import ATTITUDE_COLUMNS
from ..simulation.perceived_rows import PERCEPTION_COLUMNS
from .folder import (
    check_output_folder,
    inject_fault,
    new_staging,
    swap_into_place,
    write_manifest,
)

__all__ = ["check_output_folder", "write_csv", "write_results"]


def write_csv(run: Run, path: Path) -> None:
    """Write a run's sampled trajectory (header line, one row per sample).

    The columns are ``CSV_COLUMNS``, and ``PERCEPTION_COLUMNS`` after them
    when the camera is on; on a rolling base (``[platform.attitude]``)
    ``ATTITUDE_COLUMNS`` last (the line of sight is then that base's).
    """
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        names = CSV_COLUMNS
        if run.perception is not None:
            names = (*CSV_COLUMNS, *PERCEPTION_COLUMNS)
        if ATTITUDE_COLUMNS[0] in run.columns:
            names = (*names, *ATTITUDE_COLUMNS)
        writer.writerow(names)
        columns = [run.columns[name] for name in names]
        for row in zip(*columns, strict=True):
            writer.writerow([repr(float(v)) for v in row])


def write_results(
    out_dir: Path,
    document: dict[str, Any],
    runs: Mapping[str, Run],
    views: Mapping[str, Callable[[Path], object]] | None = None,
) -> tuple[list[Path], dict[str, str]]:
    """Write summary, CSVs and the views; replace ``out_dir`` as a whole.

    The previous content of ``out_dir`` (the results of an earlier run, see
    :func:`check_output_folder`) is replaced by the new set in one atomic
    step; staging folders left by killed runs are removed first. The set
    carries its manifest (``folder.MANIFEST``), the proof that the next run
    may replace it. A view that fails (a figure, the recording) does not
    take the numbers with it: the CSVs and the summary are written, and the
    summary's ``view_errors`` names what failed and why.

    Args:
        out_dir: Output directory (created if missing).
        document: The summary document.
        runs: Runs by gain-set name.
        views: Functions, by name, that write more files into the folder
            they are given (figures, animation).

    Returns:
        The final paths of the files written, and each failed view's error.
    """
    out = check_output_folder(Path(out_dir))
    staging = new_staging(out)
    failed: dict[str, str] = {}
    try:
        for name, run in runs.items():
            write_csv(run, staging / f"trajectory_{name}.csv")
            inject_fault("writing")
        for view, writer in (views or {}).items():
            try:
                writer(staging)
            except Exception as exc:
                failed[view] = f"{type(exc).__name__}: {exc}"
        if failed:
            document = {**document, "view_errors": failed}
        (staging / "summary.json").write_text(
            json.dumps(document, indent=2, allow_nan=False) + "\n", encoding="utf-8"
        )
        inject_fault("writing")
        names = sorted(item.name for item in staging.iterdir())
        write_manifest(staging, "results", names)
        swap_into_place(staging, out)
        return [out / name for name in names], failed
    finally:  # after the swap the staging path holds the old set
        shutil.rmtree(staging, ignore_errors=True)
