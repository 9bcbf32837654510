"""The fast path (``simulation.method = "RK45-fast"``): the loop compiled.

:mod:`.jit` registers the package's formulas with numba (they are compiled,
not re-typed); :mod:`.tables` packs a run's motion, target, gains and a
real head's chain into arrays; :mod:`.motion` and :mod:`.kernels` evaluate
the loop from them;
:mod:`.dp5` runs scipy's Dormand-Prince 5(4) around it and :mod:`.rows`
samples the output; :mod:`.layout` names the arrays shared with Pinocchio
and the codes; :mod:`.driver` makes the Pinocchio calls in between;
:mod:`.path` says what is covered and runs it; :mod:`.cache` keeps the
compiled code per version of the sources.
"""

from .cache import compiled_here, load_lightly

with compiled_here():
    from . import jit  # noqa: F401  (before any compiled module: the formulas)
    from .driver import FastLoop, FastSolution
    from .path import FastPath
    from .tables import LoopTable, loop_table

load_lightly(__name__)  # the compiled modules, imported by now

__all__ = ["FastLoop", "FastPath", "FastSolution", "LoopTable", "loop_table"]
