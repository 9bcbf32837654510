"""Loading the compiled path in a new process (issue 25): only what it needs.

numba sets up its whole compiler before it loads cached code; the fast
path's functions load without it (``fast.cache.LoadingCache``), and a run in
which no joint is held does not load the stops' look-up (``rows.modes``).
The loaded code is the code numba compiled: a new process's run is this
process's, bit for bit, and numba still compiles afterwards.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

import mobile_pointer as mp
from mobile_pointer.simulation.fast import cache, dp5, events, kernels, layout, motion
from mobile_pointer.simulation.fast import rows as fast_rows

SCENARIO = {"simulation": {"method": "RK45-fast", "duration": 1.0}}

_CHILD = """
import json, sys
import numpy as np
import mobile_pointer as mp
from mobile_pointer.simulation.fast import rows

scenario = mp.load_scenario(json.loads(sys.argv[1]))
run = mp.simulate(mp.load_robot(), scenario)
refreshed = "numba.cpython.setobj" in sys.modules  # numba's refresh imports it
modes_loaded = len(rows.modes.overloads)
import numba
total = numba.njit(lambda a: np.sort(a)[-1] + len({1, 2}))(np.array([3.0, 1.0]))
print(json.dumps({
    "columns": {k: v.tolist() for k, v in run.columns.items()},
    "refreshed": refreshed,
    "modes_loaded": modes_loaded,
    "compiled_after": float(total),
    "cache_load_s": run.cache_load_s,
}))
"""


def _child(scenario: dict) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", _CHILD, json.dumps(scenario)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(out.splitlines()[-1])


def test_every_compiled_function_loads_lightly():
    for module in (layout, motion, kernels, events, dp5, fast_rows):
        compiled = [
            value
            for value in vars(module).values()
            if hasattr(value, "py_func") and value.py_func.__module__ == module.__name__
        ]
        assert compiled, module.__name__
        for function in compiled:
            assert isinstance(function._cache, cache.LoadingCache), function


def test_a_new_process_loads_without_numbas_compiler_and_runs_the_same(robot):
    here = mp.simulate(robot, mp.load_scenario(SCENARIO))  # the cache warm
    child = _child(SCENARIO)
    assert not child["refreshed"]
    assert child["modes_loaded"] == 0  # no joint held: no stops' look-up
    assert child["cache_load_s"] > 0.0
    assert child["compiled_after"] == 5.0  # numba compiles as ever after it
    assert child["columns"].keys() == here.columns.keys()
    for name, values in child["columns"].items():
        assert np.array_equal(np.array(values), here.columns[name]), name


def test_a_numba_without_the_private_load_steps_loads_its_own_way(monkeypatch):
    """If numba renames the steps LoadingCache calls, its own load runs."""
    from numba.core.caching import Cache

    from mobile_pointer.simulation.fast.cache import LoadingCache

    calls: list[str] = []
    monkeypatch.delattr(Cache, "_load_overload")
    monkeypatch.setattr(
        Cache, "load_overload", lambda self, sig, context: calls.append(sig) or "own"
    )
    cache = object.__new__(LoadingCache)
    assert cache.load_overload("(float64,)", None) == "own"
    assert calls == ["(float64,)"]
