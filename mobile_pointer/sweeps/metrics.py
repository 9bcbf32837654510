"""One row per case: the metrics of a run (or of a gain design), flat.

Columns are fixed (``METRIC_COLUMNS``) so every Parquet chunk has one schema;
a metric a case does not have (a failed case, a gains-only sweep) is null.
"""

from __future__ import annotations

import math
import os
import socket
import time
from functools import lru_cache
from typing import Any

import pyarrow as pa

from ..robot import Robot, load_robot
from ..simulation import PointingSimulation, gain_report, resolve_scenario

__all__ = ["BASE_COLUMNS", "METRIC_COLUMNS", "case_row", "run_batch"]

_JOINTS = ("pan", "tilt")
_PER_JOINT = (
    "error_at_tf",
    "max_error_after_tf",
    "rms_error_after_tf",
    "peak_torque",
    "applied_peak_torque",
    "saturated_fraction",
    "settling_time",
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
    *((f"{m}.{j}", pa.float64()) for m in _PER_JOINT for j in _JOINTS),
    ("max_error_after_tf", pa.float64()),
    ("worst_error_ratio", pa.float64()),
    ("unreachable_time", pa.float64()),
    ("tolerance_met_at_tf", pa.bool_()),
    ("tolerance_met", pa.bool_()),
    ("rhs_evaluations", pa.int64()),
    ("wall_time_s", pa.float64()),
    ("worker", pa.string()),
    ("error", pa.string()),
)


def _first(value: Any) -> float:
    """A gain at t = 0 (time-varying gains are lists over time)."""
    return float(value[0] if isinstance(value, list) else value)


def case_row(summary: dict[str, Any]) -> dict[str, Any]:
    """The metric columns of one run, from ``Run.summary()``."""
    row: dict[str, Any] = {}
    for joint in _JOINTS:
        for name, source in (
            ("error_at_tf", "error_at_tf"),
            ("max_error_after_tf", "max_abs_error_after_tf"),
            ("rms_error_after_tf", "rms_error_after_tf"),
            ("peak_torque", "peak_torque"),
            ("applied_peak_torque", "applied_peak_torque"),
            ("saturated_fraction", "saturated_fraction"),
            ("settling_time", "settling_time"),
            ("e_max", "e_max"),
        ):
            row[f"{name}.{joint}"] = summary[source][joint]
        row[f"kp.{joint}"] = summary["gains"][joint]["kp"]
        row[f"kv.{joint}"] = summary["gains"][joint]["kv"]
    late = [row[f"max_error_after_tf.{j}"] for j in _JOINTS]
    if None not in late:
        row["max_error_after_tf"] = max(late)
        row["worst_error_ratio"] = max(
            row[f"max_error_after_tf.{j}"] / row[f"e_max.{j}"] for j in _JOINTS
        )
    for name in (
        "unreachable_time",
        "tolerance_met_at_tf",
        "tolerance_met",
        "rhs_evaluations",
    ):
        row[name] = summary[name]
    return row


def _gains_row(report: dict[str, Any], name: str, scenario: Any) -> dict[str, Any]:
    row: dict[str, Any] = {}
    for joint in _JOINTS:
        row[f"kp.{joint}"] = _first(report[name][joint]["kp"])
        row[f"kv.{joint}"] = _first(report[name][joint]["kv"])
        row[f"e_max.{joint}"] = scenario.joint_gains(joint).e_max
    return row


@lru_cache(maxsize=4)
def _robot(config: str) -> Robot:
    """The scenario's robot (``robot.config``), loaded once per worker."""
    return load_robot(config)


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
            row.update(
                case_row(
                    PointingSimulation(_robot(scenario.robot.config), scenario)
                    .run(task["gains"])
                    .summary()
                )
            )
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
