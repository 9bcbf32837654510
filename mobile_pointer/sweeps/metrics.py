"""One row per case: the metrics of a run (or of a gain design), flat.

Columns are fixed (``METRIC_COLUMNS``) so every Parquet chunk has one schema;
a metric a case does not have (a failed case, a gains-only sweep) is null.
"""

from __future__ import annotations

import math
import os
import socket
import time
from typing import Any

import pyarrow as pa

from ..control import GainSet
from ..results import RunSummary, summarize
from ..scenario import GainReport, Scenario, gain_report, resolve_scenario, robot_for
from ..simulation import PointingSimulation
from ..values import ARM_JOINTS

__all__ = ["BASE_COLUMNS", "METRIC_COLUMNS", "case_row", "run_batch"]

_PER_JOINT = (
    "error_at_tf",
    "max_error_after_tf",
    "rms_error_after_tf",
    "peak_torque",
    "applied_peak_torque",
    "saturated_fraction",
    "settling_time",
    "time_at_stop",
    "max_impact_speed",
    "e_max",
    "kp",
    "kv",
)
#: Identity columns of a row, then the inputs, then these metrics.
BASE_COLUMNS: tuple[tuple[str, pa.DataType], ...] = (
    ("case", pa.int64()),
    ("case_id", pa.string()),
    ("gains", pa.string()),
)
#: Metric columns and their types; ``worst_error_ratio`` is the largest
#: ``max |e| after t_f / e_max`` of the two joints (<= 1: tolerance met).
METRIC_COLUMNS: tuple[tuple[str, pa.DataType], ...] = (
    *((f"{m}.{j}", pa.float64()) for m in _PER_JOINT for j in ARM_JOINTS),
    *((f"stop_impacts.{j}", pa.int64()) for j in ARM_JOINTS),
    ("max_error_after_tf", pa.float64()),
    ("worst_error_ratio", pa.float64()),
    ("unreachable_time", pa.float64()),
    ("max_line_of_sight_error_after_tf", pa.float64()),
    ("rms_line_of_sight_error_after_tf", pa.float64()),
    ("tolerance_met_at_tf", pa.bool_()),
    ("tolerance_met", pa.bool_()),
    ("rhs_evaluations", pa.int64()),
    ("wall_time_s", pa.float64()),
    ("worker", pa.string()),
    ("error", pa.string()),
)


def case_row(summary: RunSummary) -> dict[str, Any]:
    """The metric columns of one run, from its summary."""
    row: dict[str, Any] = {}
    for k, joint in enumerate(ARM_JOINTS):
        for name, values in (
            ("error_at_tf", summary.error_at_tf),
            ("max_error_after_tf", summary.max_abs_error_after_tf),
            ("rms_error_after_tf", summary.rms_error_after_tf),
            ("peak_torque", summary.peak_torque),
            ("applied_peak_torque", summary.applied_peak_torque),
            ("saturated_fraction", summary.saturated_fraction),
            ("settling_time", summary.settling_time),
            ("time_at_stop", summary.time_at_stop),
            ("max_impact_speed", summary.max_impact_speed),
            ("stop_impacts", summary.stop_impacts),
            ("e_max", summary.e_max),
        ):
            row[f"{name}.{joint}"] = values[k]
        row[f"kp.{joint}"] = summary.gains[k].kp
        row[f"kv.{joint}"] = summary.gains[k].kv
    late = summary.max_abs_error_after_tf
    if late.pan is not None and late.tilt is not None:
        row["max_error_after_tf"] = max(late.pan, late.tilt)
        row["worst_error_ratio"] = max(
            late.pan / summary.e_max.pan, late.tilt / summary.e_max.tilt
        )
    row["unreachable_time"] = summary.unreachable_time
    row["max_line_of_sight_error_after_tf"] = summary.max_line_of_sight_error_after_tf
    row["rms_line_of_sight_error_after_tf"] = summary.rms_line_of_sight_error_after_tf
    row["tolerance_met_at_tf"] = summary.tolerance_met_at_tf
    row["tolerance_met"] = summary.tolerance_met
    row["rhs_evaluations"] = summary.rhs_evaluations
    return row


def _gains_row(report: GainReport, name: GainSet, scenario: Scenario) -> dict[str, Any]:
    row: dict[str, Any] = {}
    for joint in ARM_JOINTS:
        if name == "riccati_finite":
            series = getattr(report.riccati_finite, joint)
            kp, kv = series.kp[0], series.kv[0]
        else:
            gains = getattr(getattr(report, name), joint)
            kp, kv = gains.kp, gains.kv
        row[f"kp.{joint}"] = float(kp)
        row[f"kv.{joint}"] = float(kv)
        row[f"e_max.{joint}"] = scenario.joint_gains(joint).e_max
    return row


def run_case(task: dict[str, Any]) -> dict[str, Any]:
    """One case's row (its error text instead of metrics if it fails)."""
    start = time.perf_counter()
    row: dict[str, Any] = {
        "case": task["case"],
        "case_id": task["id"],
        "gains": task["gains"],
        **task["inputs"],
        "error": None,
    }
    try:
        if task["error"]:
            raise ValueError(task["error"])
        scenario = resolve_scenario(task["scenario"], task["source"])
        if task["gains_only"]:
            row.update(_gains_row(gain_report(scenario), task["gains"], scenario))
        else:
            simulation = PointingSimulation(robot_for(scenario), scenario)
            row.update(case_row(summarize(simulation.run(task["gains"]))))
    except Exception as exc:  # a failing case is a row, never a failed sweep
        row["error"] = (
            str(exc)
            if isinstance(exc, ValueError) and task["error"]
            else f"{type(exc).__name__}: {exc}"
        )
    row["wall_time_s"] = time.perf_counter() - start
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    for name, value in list(row.items()):
        if isinstance(value, float) and not math.isfinite(value):
            row[name] = None
    return row


def run_batch(tasks: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows of a batch of cases (one engine task)."""
    return [run_case(task) for task in tasks]
