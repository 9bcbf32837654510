"""The compiled loop before a sweep: compiled on the client, loaded once per worker.

A case whose ``simulation.method`` is ``"RK45-fast"`` or ``"auto"`` may run
on numba's compiled loop. On a cold cache (``fast.cache.is_cold``) its
first call compiles it (about 30 s of CPU): the client does that once,
before any case is dispatched (:func:`compile_on_client`), so the workers
only load the cache, never compile it at once. Each worker process then
loads the compiled code once, before its first case
(:func:`load_in_worker`): ``"auto"`` takes RK45-fast only in a process that
has loaded it (``simulation.methods``), so every worker makes the same
choice for the same case whatever it ran before.
"""

from __future__ import annotations

import copy
import time
from typing import Any, TextIO

from ..scenario import resolve_scenario, robot_for
from .cases import Case

__all__ = [
    "COMPILED_METHODS",
    "TINY_S",
    "compile_on_client",
    "load_in_worker",
    "representatives",
    "uses_compiled",
]

#: The methods that may run the compiled loop.
COMPILED_METHODS = ("RK45-fast", "auto")
#: Simulated time of a warm-up run [s] (its compile does not depend on it).
TINY_S = 0.01
_loaded = False


def uses_compiled(scenario: dict[str, Any]) -> bool:
    """Whether a case's scenario (nested tables) may run the compiled loop."""
    return scenario.get("simulation", {}).get("method", "auto") in COMPILED_METHODS


def representatives(cases: list[Case]) -> list[Case]:
    """One case of each kind the compiled loop specialises on.

    The kind is the robot (a real head's IK is compiled apart from the
    paper's) and whether a controller rate is set (the plant alone between
    ticks, or the whole loop).
    """
    found: dict[tuple[Any, bool], Case] = {}
    for case in cases:
        if case.error or not uses_compiled(case.scenario):
            continue
        robot = case.scenario.get("robot", {}).get("config")
        rate = case.scenario.get("controller", {}).get("rate", 0.0) > 0.0
        found.setdefault((robot, rate), case)
    return list(found.values())


def _tiny(scenario: dict[str, Any]) -> dict[str, Any]:
    """The scenario on RK45-fast, ``TINY_S`` long (t_f the same)."""
    data = copy.deepcopy(scenario)
    data.setdefault("simulation", {}).update(method="RK45-fast", duration=TINY_S)
    data.setdefault("gains", {})["horizon"] = TINY_S
    return data


def compile_on_client(
    cases: list[Case], source: str | None, stream: TextIO | None = None
) -> float:
    """Compile the loop here if its cache is cold and some case may use it.

    One tiny run (``TINY_S``) of each kind of case (:func:`representatives`)
    on RK45-fast writes numba's cache, which the workers then load. A tiny
    run that fails is no error here: its case will say why when it runs.

    Args:
        cases: The cases to run.
        source: Where relative paths of the scenarios start.
        stream: Where to say that it compiles (nothing if None).

    Returns:
        The seconds it took [s] (0: nothing to compile).
    """
    kinds = representatives(cases)
    if not kinds:
        return 0.0
    from ..simulation import PointingSimulation
    from ..simulation.fast.cache import cache_folder, is_cold

    if not is_cold(cache_folder()):
        return 0.0
    if stream is not None:
        print(
            f"compiling the fast path here before dispatching ({len(kinds)} kind(s) "
            "of case; the workers will load it) ...",
            file=stream,
            flush=True,
        )
    start = time.perf_counter()
    for case in kinds:
        try:
            scenario = resolve_scenario(_tiny(case.scenario), source)
            simulation = PointingSimulation(robot_for(scenario), scenario)
            simulation.run(case.gains)  # type: ignore[arg-type]
        except Exception:  # the case itself reports it
            continue
    return time.perf_counter() - start


def load_in_worker(tasks: list[dict[str, Any]]) -> float:
    """Load the compiled loop in this process once, if a task may use it.

    Returns:
        The seconds it took [s] (0 once loaded, or if no task needs it).
    """
    global _loaded
    first = next(
        (
            t
            for t in tasks
            if not t["error"] and not t["gains_only"] and uses_compiled(t["scenario"])
        ),
        None,
    )
    if _loaded or first is None:
        return 0.0
    from ..simulation.runner import load_compiled

    start = time.perf_counter()
    _loaded = True
    try:
        load_compiled(robot_for(resolve_scenario(first["scenario"], first["source"])))
    except Exception:  # the case itself reports it
        pass
    return time.perf_counter() - start
