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

from ..scenario import get_dotted, resolve_scenario, robot_for
from .cases import case_scenario, case_settings
from .spec import SweepSpec

__all__ = [
    "COMPILED_METHODS",
    "KIND_KEYS",
    "TINY_S",
    "compile_on_client",
    "load_in_worker",
    "representatives",
    "uses_compiled",
]

#: The methods that may run the compiled loop.
COMPILED_METHODS = ("RK45-fast", "auto")
#: The scenario keys that decide which compiled specialisation a case needs.
KIND_KEYS = ("robot.config", "controller.rate", "simulation.method")
#: Simulated time of a warm-up run [s] (its compile does not depend on it).
TINY_S = 0.01
_loaded = False


def uses_compiled(scenario: dict[str, Any]) -> bool:
    """Whether a case's scenario (nested tables) may run the compiled loop."""
    return scenario.get("simulation", {}).get("method", "auto") in COMPILED_METHODS


def _kind(scenario: dict[str, Any]) -> tuple[Any, ...]:
    """A scenario's values of :data:`KIND_KEYS` (nested tables)."""
    return tuple(get_dotted(scenario, k)[1] for k in KIND_KEYS)


def representatives(spec: SweepSpec) -> list[dict[str, Any]]:
    """One resolved scenario of each kind the compiled loop specialises on.

    The kind is the robot (a real head's IK is compiled apart from the
    paper's) and whether a controller rate is set (the plant alone between
    ticks, or the whole loop), among the cases that may use the compiled
    loop. It is read from the axes' values and the (resolved) base, so only
    one case of each kind is resolved here, not the whole sweep.
    """
    varying = [a.key for a in spec.axes if a.key in KIND_KEYS]
    base = _kind(spec.base)
    found: dict[tuple[Any, bool], dict[str, Any]] = {}
    for settings in case_settings(spec):
        values = dict(zip(KIND_KEYS, base, strict=True))
        values.update((k, settings[k]) for k in varying if k in settings)
        robot, rate, method = values.values()
        kind = (robot, (rate or 0.0) > 0.0)
        if kind in found or method not in COMPILED_METHODS:
            continue
        scenario, error = case_scenario(spec, settings)
        if not error:
            found[kind] = scenario
            if not varying:  # one kind in all
                break
    return list(found.values())


def _tiny(scenario: dict[str, Any]) -> dict[str, Any]:
    """The scenario on RK45-fast, ``TINY_S`` long (t_f the same)."""
    data = copy.deepcopy(scenario)
    data.setdefault("simulation", {}).update(method="RK45-fast", duration=TINY_S)
    data.setdefault("gains", {})["horizon"] = TINY_S
    return data


def compile_on_client(spec: SweepSpec, stream: TextIO | None = None) -> float:
    """Compile the loop here if its cache is cold and some case may use it.

    One tiny run (``TINY_S``) of each kind of case (:func:`representatives`)
    on RK45-fast writes numba's cache, which the workers then load. A tiny
    run that fails is no error here: its case will say why when it runs.

    Args:
        spec: The sweep.
        stream: Where to say that it compiles (nothing if None).

    Returns:
        The seconds it took [s] (0: nothing to compile).
    """
    from ..simulation.fast.cache import cache_folder, is_cold

    if spec.gains_only or not is_cold(cache_folder()):
        return 0.0
    kinds = representatives(spec)
    if not kinds:
        return 0.0
    from ..simulation import PointingSimulation

    if stream is not None:
        print(
            f"compiling the fast path here before dispatching ({len(kinds)} kind(s) "
            "of case; the workers will load it) ...",
            file=stream,
            flush=True,
        )
    start = time.perf_counter()
    for data in kinds:
        try:
            scenario = resolve_scenario(_tiny(data), spec.source)
            simulation = PointingSimulation(robot_for(scenario), scenario)
            simulation.run(spec.gains[0])  # type: ignore[arg-type]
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
