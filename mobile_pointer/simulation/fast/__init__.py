"""The fast path (``simulation.method = "RK45-fast"``): the loop compiled.

:mod:`.tables` packs a run's motion, target and gains into arrays;
:mod:`.motion` and :mod:`.kernels` evaluate the loop from them (numba);
:mod:`.dp5` runs scipy's Dormand-Prince 5(4) around it and :mod:`.rows`
samples the output; :mod:`.driver` makes the Pinocchio calls in between;
:mod:`.path` says what is covered and builds the run's columns;
:mod:`.cache` keeps the compiled code per version of the sources.
"""

from .cache import compiled_here

with compiled_here():
    from .driver import FastLoop, FastSolution, SampleColumns
    from .path import require_covered, run_fast
    from .tables import LoopTable, loop_table

__all__ = [
    "FastLoop",
    "FastSolution",
    "LoopTable",
    "SampleColumns",
    "loop_table",
    "require_covered",
    "run_fast",
]
