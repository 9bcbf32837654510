"""Simulation: scenario schema and loading, closed loop, runs and their files."""

from .closed_loop import ClosedLoop
from .gain_design import design_gains, gain_report, gain_weights
from .parts import IntegrationPath, LoopParts, loop_parts
from .results import check_output_folder, summary_document, write_csv, write_results
from .run import JointPair, Run, uniform_times
from .runner import PointingSimulation, simulate
from .samples import COLUMN, CSV_COLUMNS, LoopSample
from .scenario import load_scenario, require_output_limits, resolve_scenario
from .schema import GAIN_CHOICES, MAX_FRAMES, MAX_SAMPLES, Scenario

__all__ = [
    "COLUMN",
    "CSV_COLUMNS",
    "GAIN_CHOICES",
    "MAX_FRAMES",
    "MAX_SAMPLES",
    "ClosedLoop",
    "IntegrationPath",
    "JointPair",
    "LoopParts",
    "LoopSample",
    "PointingSimulation",
    "Run",
    "Scenario",
    "check_output_folder",
    "design_gains",
    "gain_report",
    "gain_weights",
    "load_scenario",
    "loop_parts",
    "require_output_limits",
    "resolve_scenario",
    "simulate",
    "summary_document",
    "uniform_times",
    "write_csv",
    "write_results",
]
