"""Simulation: the closed loop and its integration paths.

The loop's parts for a scenario (:mod:`.parts`), the loop at one instant
(:mod:`.closed_loop`, the reference; :mod:`.fast`, compiled), the samples
both give (:mod:`.samples`), the reference integration (:mod:`.reference_path`,
:mod:`.piecewise` for discrete control) and the runs (:mod:`.runner`). See
``docs/derivations.md`` (the closed loop, the fast path) and
``docs/robustness.md`` (real-world conditions).
"""

from .closed_loop import ClosedLoop
from .parts import IntegrationPath, LoopParts, loop_parts
from .run import PanAxisCrossingError, Run, uniform_times
from .runner import PointingSimulation, integration_path, simulate
from .samples import COLUMN, CSV_COLUMNS, HeldCommand, LoopSample, Sampled

__all__ = [
    "COLUMN",
    "CSV_COLUMNS",
    "ClosedLoop",
    "HeldCommand",
    "IntegrationPath",
    "LoopParts",
    "LoopSample",
    "PanAxisCrossingError",
    "PointingSimulation",
    "Run",
    "Sampled",
    "integration_path",
    "loop_parts",
    "simulate",
    "uniform_times",
]
