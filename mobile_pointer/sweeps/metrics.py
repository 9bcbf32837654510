"""One row per case: the metrics of a run (or of a gain design), flat.

Columns are fixed (``METRIC_COLUMNS``) so every Parquet chunk has one schema;
a metric a case does not have (a failed case, a gains-only sweep) is null.

What a case's inputs do not change is built once per worker process and
reused: the robot (``scenario.robot_for``), the compiled loop
(:mod:`.warm`), the target's and platform's motion tables (the scenario's
own caches), and a gains-only case's design of its one gain set, keyed on
its ``[gains]`` section (all a design reads). A simulated case runs one gain set, so its
scenario's ``simulation.gains`` is set to it: ``"auto"`` weighs (and
designs) that set alone, not the Riccati gains of a set it never runs. A
batch's rows travel back as one Arrow record batch (:func:`run_arrow`).
"""

from __future__ import annotations

import functools
import math
import os
import socket
import time
from typing import Any

import pyarrow as pa

from ..control import FiniteHorizonGains, GainSchedule, GainSet
from ..results import RunSummary, summarize
from ..scenario import Scenario, design_gains, resolve_scenario, robot_for
from ..simulation import PointingSimulation
from ..values import ARM_JOINTS
from .warm import load_in_worker

__all__ = [
    "BASE_COLUMNS",
    "METRIC_COLUMNS",
    "case_row",
    "run_arrow",
    "run_batch",
    "warm_worker",
]

#: Gain designs a worker keeps (gains-only sweeps), by ``[gains]`` section.
DESIGNS_KEPT = 256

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


def _gains_row(scenario: Scenario, name: GainSet) -> dict[str, Any]:
    """K_p, K_v and e_max of each joint (a gains-only case's row).

    Constant gains as designed; finite-horizon gains at t = 0, sampled as
    ``gain_report`` samples them (on its 11 times), so the same bits.
    """
    schedule = _design(scenario, name)
    horizon = scenario.gains.horizon
    times = [horizon * k / 10 for k in range(11)]
    row: dict[str, Any] = {}
    for joint in ARM_JOINTS:
        gains = getattr(schedule, joint)
        if isinstance(gains, FiniteHorizonGains):
            gains = gains.sample(times)[0]
        row[f"kp.{joint}"] = float(gains.kp)
        row[f"kv.{joint}"] = float(gains.kv)
        row[f"e_max.{joint}"] = scenario.joint_gains(joint).e_max
    return row


_DESIGNS: dict[tuple[Any, str], GainSchedule] = {}


def _design(scenario: Scenario, name: GainSet) -> GainSchedule:
    """The gain set of a scenario, designed once per ``[gains]`` section.

    A design reads the scenario's ``[gains]`` alone (a frozen, hashable
    section), so the cases that share one share its design.
    """
    key = (scenario.gains, name)
    schedule = _DESIGNS.get(key)
    if schedule is None:
        if len(_DESIGNS) >= DESIGNS_KEPT:
            _DESIGNS.clear()
        schedule = _DESIGNS[key] = design_gains(scenario, name)
    return schedule


@functools.cache
def _host() -> str:
    return socket.gethostname()


def _one_gain_set(task: dict[str, Any]) -> dict[str, Any]:
    """The case's scenario with ``simulation.gains`` its one gain set."""
    data = task["scenario"]
    if task["gains_only"]:
        return data
    simulation = {**data.get("simulation", {}), "gains": task["gains"]}
    return {**data, "simulation": simulation}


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
        scenario = resolve_scenario(_one_gain_set(task), task["source"])
        if task["gains_only"]:
            row.update(_gains_row(scenario, task["gains"]))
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
    row["worker"] = f"{_host()}:{os.getpid()}"
    for name, value in list(row.items()):
        if isinstance(value, float) and not math.isfinite(value):
            row[name] = None
    return row


def run_batch(tasks: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows of a batch of cases (the compiled loop loaded first, once)."""
    load_in_worker(tasks)
    return [run_case(task) for task in tasks]


def run_arrow(tasks: list[dict[str, Any]], schema: pa.Schema) -> pa.RecordBatch:
    """The rows of a batch as one Arrow record batch of ``schema`` (a task).

    About half the bytes of the rows as dictionaries, and the store writes
    it as it comes.
    """
    return pa.RecordBatch.from_pylist(run_batch(tasks), schema=schema)


def warm_worker(tasks: list[dict[str, Any]]) -> float:
    """Load, in this worker, what its first case would: a warm-up task.

    The imports (unpickling this function; pyarrow's own at its first
    conversion), the compiled loop if a task may use it, and the first
    task's robot; a task that cannot be resolved loads no robot (its case
    reports why when it runs).

    Returns:
        The seconds it took in the worker [s].
    """
    start = time.perf_counter()
    load_in_worker(tasks)
    # pyarrow imports pandas at its first conversion (0.4 s): here, not in a batch
    pa.RecordBatch.from_pylist([{"case": 0}], schema=pa.schema(BASE_COLUMNS[:1]))
    for task in tasks[:1]:
        try:
            robot_for(resolve_scenario(task["scenario"], task["source"]))
        except Exception:  # the case itself reports it
            pass
    return time.perf_counter() - start
