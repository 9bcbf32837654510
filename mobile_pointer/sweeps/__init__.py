"""Sweeps: many scenarios, one row each, run on Dask (grids and Monte Carlo).

A sweep file names a base scenario and axes over its dotted keys
(:mod:`~mobile_pointer.sweeps.spec`); each case is the base with the axes'
values put in (:mod:`~mobile_pointer.sweeps.cases`), named by a hash of its
resolved scenario. Batches of cases run on a ``dask.distributed`` cluster
(:mod:`~mobile_pointer.sweeps.engine`) and their rows are appended to a
Parquet store (:mod:`~mobile_pointer.sweeps.store`), so a sweep that was
stopped resumes where it stopped.
"""

# The run's names load on first use (PEP 562): reading and checking a sweep
# file loads neither pyarrow nor Dask nor the simulation.
from importlib import import_module
from typing import TYPE_CHECKING, Any

from .cases import Case, CaseLedger, case_id, expand_cases, iter_cases
from .spec import Axis, SweepFileError, SweepSpec, load_sweep

_HOMES = {
    "EngineOptions": ".engine",
    "run_sweep": ".engine",
    "METRIC_COLUMNS": ".metrics",
    "case_row": ".metrics",
    "ResultStore": ".store",
}

if TYPE_CHECKING:
    from .engine import EngineOptions as EngineOptions
    from .engine import run_sweep as run_sweep
    from .metrics import METRIC_COLUMNS as METRIC_COLUMNS
    from .metrics import case_row as case_row
    from .store import ResultStore as ResultStore

__all__ = [
    "METRIC_COLUMNS",
    "Axis",
    "Case",
    "CaseLedger",
    "EngineOptions",
    "ResultStore",
    "SweepFileError",
    "SweepSpec",
    "case_id",
    "case_row",
    "expand_cases",
    "iter_cases",
    "load_sweep",
    "run_sweep",
]


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(
            f"module 'mobile_pointer.sweeps' has no attribute {name!r}"
        )
    value = getattr(import_module(home, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
