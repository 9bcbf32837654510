"""Simulation: scenario schema and loading, closed loop, runs and their files."""

from .closed_loop import ClosedLoop, LoopSample
from .gain_design import design_gains, gain_report, gain_weights
from .results import check_output_folder, summary_document, write_csv, write_results
from .run import CSV_COLUMNS, JointPair, Run, uniform_times
from .runner import PointingSimulation, simulate
from .scenario import load_scenario, require_output_limits, resolve_scenario
from .schema import GAIN_CHOICES, MAX_FRAMES, MAX_SAMPLES, Scenario

__all__ = [
    "CSV_COLUMNS",
    "GAIN_CHOICES",
    "MAX_FRAMES",
    "MAX_SAMPLES",
    "ClosedLoop",
    "JointPair",
    "LoopSample",
    "PointingSimulation",
    "Run",
    "Scenario",
    "check_output_folder",
    "design_gains",
    "gain_report",
    "gain_weights",
    "load_scenario",
    "require_output_limits",
    "resolve_scenario",
    "simulate",
    "summary_document",
    "uniform_times",
    "write_csv",
    "write_results",
]
