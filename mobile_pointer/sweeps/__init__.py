"""Sweeps: many scenarios, one row each, run on Dask (grids and Monte Carlo).

A sweep file names a base scenario and axes over its dotted keys
(:mod:`~mobile_pointer.sweeps.spec`); each case is the base with the axes'
values put in (:mod:`~mobile_pointer.sweeps.cases`), named by a hash of its
resolved scenario. Batches of cases run on a ``dask.distributed`` cluster
(:mod:`~mobile_pointer.sweeps.engine`) and their rows are appended to a
Parquet store (:mod:`~mobile_pointer.sweeps.store`), so a sweep that was
stopped resumes where it stopped.
"""

from .cases import Case, case_id, expand_cases
from .engine import EngineOptions, run_sweep
from .metrics import METRIC_COLUMNS, case_row
from .spec import Axis, SweepFileError, SweepSpec, load_sweep
from .store import ResultStore

__all__ = [
    "METRIC_COLUMNS",
    "Axis",
    "Case",
    "EngineOptions",
    "ResultStore",
    "SweepFileError",
    "SweepSpec",
    "case_id",
    "case_row",
    "expand_cases",
    "load_sweep",
    "run_sweep",
]
