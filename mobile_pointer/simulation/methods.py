"""The integrator of each run: ``simulation.method``, or what ``"auto"`` picks.

``"auto"`` (:func:`auto_method`) takes, in this order: Radau where RK45
would be refused (:mod:`.stiffness`); RK45 where the compiled path would
cost more to import and load (or, on a cold cache, compile) in this process
than it saves; RK45 where it does not cover the run (``fast.coverage``);
else RK45-fast. The saving is RK45's estimated evaluations times the
difference of the two paths' costs per evaluation; the load is paid once a
process, so a process that has loaded the compiled path (a sweep's worker, a
notebook: :func:`~mobile_pointer.simulation.runner.load_compiled`) takes
RK45-fast wherever it covers. The load is timed apart from the integration
(:func:`warm_up`): ``Run.cache_load_s``.
"""

from __future__ import annotations

import dataclasses
import importlib
import sys
import time
from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np

from ..control import GainSchedule, GainSet
from ..scenario import MAX_RHS_EVALUATIONS, Integrator
from .parts import IntegrationPath, LoopParts
from .reference_path import ReferencePath
from .stiffness import rk45_estimate, rk45_evaluations

__all__ = [
    "COMPILED_EVALUATION_S",
    "COMPILED_IMPORT_S",
    "COMPILED_LOAD_S",
    "REFERENCE_EVALUATION_S",
    "Choice",
    "Integrators",
    "MethodChoice",
    "auto_method",
    "import_compiled",
    "integration_path",
    "warm_up",
    "with_method",
]

# What auto weighs, measured together on 2026-12-18 on this project's 2-core
# machine (Python 3.11, numba 0.68, Pinocchio 4.1; load average 1-2; the
# paper's scenario, warm cache), twice, before and after the compiled path
# took the joint stops: per evaluation, the integration's wall time over its
# evaluations in a warm process, the median of 10 optimal and Riccati runs
# (121-157 us reference, 8.9-19 us compiled); import and load, the median of
# 5 new processes (0.34-0.42 s; 0.43-0.46 s, then 0.47-0.51 s). The machine
# runs up to 2.5 times slower on some days than on others
# (benchmarks/README.md has 50 us reference, 5 us compiled, 0.6 s to load):
# the ratios, which decide, hold.
#: One right-hand side on the reference path (``solve_ivp`` RK45) [s].
REFERENCE_EVALUATION_S = 130e-6
#: One on the compiled path (RK45-fast), all included [s].
COMPILED_EVALUATION_S = 10e-6
#: Importing the compiled path in a new process (numba, its modules) [s].
COMPILED_IMPORT_S = 0.35
# The load, measured again at 17:41-17:47 with benchmarks/load.py (5 new
# processes per scenario kind, the tree before and after the light load
# side by side, load average 2-3): 0.68-0.88 s before, 0.30-0.42 s after,
# after / before 0.41-0.59 (median 0.45) for the paper run, the paper robot
# at 100 Hz and TIAGo alike; the 0.5 s above scaled by it. (numba no longer
# sets up its compiler to load: ``fast.cache.LoadingCache``.)
#: Loading numba's cache of it: the warm-up run's first calls [s].
COMPILED_LOAD_S = 0.25
#: Simulated time of the warm-up run that loads the compiled code [s].
WARM_UP_S = 0.01
_FAST = f"{__package__}.fast"


class MethodChoice(NamedTuple):
    """The integrator auto took, and why.

    Attributes:
        method: The integrator.
        reason: Why, in a few words (``summary.json``'s ``method_reason``).
        load_s: Seconds spent importing the compiled path to decide [s].
    """

    method: Integrator
    reason: str
    load_s: float = 0.0


def integration_path(method: Integrator) -> IntegrationPath:
    """The path that integrates ``method`` (``"auto"`` resolved)."""
    if method == "RK45-fast":
        from .fast import FastPath  # numba loads only for it

        return FastPath()
    return ReferencePath()


def import_compiled() -> float:
    """Import the compiled path: the seconds it took [s] (0 if it was)."""
    if _FAST in sys.modules:
        return 0.0
    start = time.perf_counter()
    importlib.import_module(_FAST)  # numba and the compiled modules
    return time.perf_counter() - start


def auto_method(
    parts: LoopParts, schedules: Mapping[str, GainSchedule]
) -> MethodChoice:
    """The integrator of ``"auto"``: one for all these gain sets.

    Args:
        parts: The loop's parts (the scenario, for coverage).
        schedules: The gains of each gain set to run, by name.

    Returns:
        The choice (the module's rule). The compiled path is imported only
        if it could pay its load back.
    """
    sim = parts.scenario.simulation
    estimates = {name: rk45_estimate(s, sim.duration) for name, s in schedules.items()}
    name, (pole, most) = max(estimates.items(), key=lambda item: item[1][1])
    if most > MAX_RHS_EVALUATIONS:
        return MethodChoice(
            "Radau",
            f"stiff: RK45 would need ~{most:.2g} right-hand sides "
            f"({name} gains, pole {pole:.3g} 1/s)",
        )
    evaluations = sum(
        rk45_evaluations(s, sim.duration, sim.rtol) for s in schedules.values()
    )
    saving = evaluations * (REFERENCE_EVALUATION_S - COMPILED_EVALUATION_S)
    if _FAST not in sys.modules and saving <= COMPILED_IMPORT_S + COMPILED_LOAD_S:
        return _short(saving, COMPILED_IMPORT_S + COMPILED_LOAD_S, "load")
    load_s = import_compiled()
    from .fast.cache import COMPILE_SECONDS, cache_folder, is_cold, is_loaded
    from .fast.coverage import uncovered

    for schedule in schedules.values():
        lacking = uncovered(parts, schedule)
        if lacking is not None:
            return MethodChoice("RK45", f"not compiled: {lacking}", load_s)
    if is_loaded():
        return MethodChoice("RK45-fast", "compiled, loaded in this process", load_s)
    cost, what = float(COMPILED_LOAD_S), "load"
    if is_cold(cache_folder()):
        cost, what = float(COMPILE_SECONDS), "compile (cold cache)"
    if saving <= cost:
        return _short(saving, cost, what, load_s)
    reason = f"compiled: ~{saving:.2g} s saved > {what} ~{cost:.2g} s"
    return MethodChoice("RK45-fast", reason, load_s)


def _short(saving: float, cost: float, what: str, load_s: float = 0.0) -> MethodChoice:
    """RK45: the compiled path would cost ``cost`` [s] to save ``saving``."""
    return MethodChoice(
        "RK45", f"short: {what} ~{cost:.2g} s > ~{saving:.2g} s saved", load_s
    )


def warm_up(path: IntegrationPath, parts: LoopParts, schedule: GainSchedule) -> float:
    """Load the compiled code, once a process, before a run is timed.

    A tiny run of the same loop (``WARM_UP_S`` long, the stops off: the same
    compiled code, no events) makes the first calls, which load numba's
    cache (``fast.cache.load_once``), or compile on a cold one.

    Returns:
        Its seconds [s] (0 if loaded, or not the compiled path).
    """
    sc = parts.scenario
    if sc.simulation.method != "RK45-fast":
        return 0.0
    from .fast.cache import load_once

    short = min(sc.simulation.duration, WARM_UP_S)
    tiny = dataclasses.replace(
        sc,
        simulation=dataclasses.replace(sc.simulation, duration=short),
        gains=dataclasses.replace(sc.gains, horizon=short),
        arm=dataclasses.replace(sc.arm, joint_stops=False),
    )
    tiny_parts = dataclasses.replace(parts, scenario=tiny)
    seconds = load_once(lambda: path.run(tiny_parts, schedule, np.zeros(1)))
    if seconds > 0.0:  # a real head's IK (at ticks) starts from t = 0 again
        parts.pointing.reset()
    return seconds


def with_method(parts: LoopParts, method: Integrator) -> LoopParts:
    """The parts with ``method`` as their ``simulation.method``.

    The paths read the integrator there; explicit methods keep their parts.
    """
    sc = parts.scenario
    if sc.simulation.method == method:
        return parts
    simulation = dataclasses.replace(sc.simulation, method=method)
    return dataclasses.replace(
        parts, scenario=dataclasses.replace(sc, simulation=simulation)
    )


class Choice(NamedTuple):
    """How a gain set runs: the integrator, why, and its path."""

    method: Integrator
    reason: str
    path: IntegrationPath


class Integrators:
    """The integrator of each gain set of one simulation.

    Args:
        parts: The loop's parts, as the simulation has them (read at each
            call: a simulation's parts may be replaced).
        design: ``name -> gains`` (the simulation's, designed once).
    """

    def __init__(
        self,
        parts: Callable[[], LoopParts],
        design: Callable[[GainSet], GainSchedule],
    ) -> None:
        self._parts = parts
        self._design = design
        self._choices: dict[str, Choice] = {}
        self._load_s = 0.0  # the compiled path's import and load, unreported

    def resolve(self, names: tuple[GainSet, ...]) -> Choice:
        """Choose once for these gain sets: the scenario's method, or auto's."""
        parts = self._parts()
        requested = parts.scenario.simulation.method
        if requested == "auto":
            picked = auto_method(parts, {n: self._design(n) for n in names})
        else:
            picked = MethodChoice(requested, "simulation.method")
        self._load_s += picked.load_s
        if picked.method == "RK45-fast":
            self._load_s += import_compiled()
        choice = Choice(picked.method, picked.reason, integration_path(picked.method))
        self._choices.update(dict.fromkeys(names, choice))
        return choice

    def of(self, name: GainSet) -> Choice:
        """The gain set's choice (a set not resolved yet: by itself)."""
        return self._choices.get(name) or self.resolve((name,))

    def load(self, choice: Choice, schedule: GainSchedule) -> float:
        """The compiled path's import and load before this run [s] (once)."""
        parts = with_method(self._parts(), choice.method)
        load_s = self._load_s + warm_up(choice.path, parts, schedule)
        self._load_s = 0.0
        return load_s
