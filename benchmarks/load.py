"""What the compiled path costs a new process before it integrates (issue 25).

Run: ``.venv/bin/python benchmarks/load.py [--repeats N] [--out FILE]
[--tree DIR ...]``. Each repeat of each scenario kind (the paper robot with
continuous control, the paper robot at a 100 Hz controller rate, TIAGo's
example) runs in its own new process, the cache warm (a first process
compiles it, untimed, if it is cold). In the child, in a run's order:

- ``package_s``: importing ``mobile_pointer`` and the runner, the robot and
  the scenario (what any method pays);
- ``numba_s``: importing numba alone; ``import_s``: importing the compiled
  path, numba included (``methods.import_compiled``);
- ``load_s``: the warm-up run that loads numba's cache (``cache_load_s``),
  of which ``refresh_s`` is numba's set-up of its compiler registries
  (``BaseContext.refresh``), ``nrt_s`` the start of its runtime (NRT),
  ``envs_s`` the rebuilding of the compiled code's environments
  (importing the numba modules whose functions it inlined), and
  ``per_function`` each cached function numba loaded (index read,
  unpickling with those environments, linking);
- ``first_run_s``: the first timed run (``PointingSimulation.run``, the
  gains and the rows included), ``first_wall_s`` its integration, and
  ``second_run_s`` the same run again in the process (everything loaded).

The parent prints the median over the repeats. ``--tree DIR`` (repeatable)
runs the children in other copies of the project (say, the tree before a
change) with the same interpreter, the trees' processes interleaved, for
figures taken back to back. Timings on the shared
2-core machines vary by up to 30 %: compare figures of one invocation.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KINDS = ("paper", "paper at 100 Hz", "tiago")


def _scenario(kind: str, root: Path):
    import mobile_pointer as mp

    if kind == "tiago":
        data = mp.load_scenario(root / "examples" / "tiago.toml").as_dict()
    else:
        data = {}
    data.setdefault("simulation", {})["method"] = "RK45-fast"
    if kind == "paper at 100 Hz":
        data["controller"] = {"rate": 100.0}
    scenario = mp.load_scenario(data)
    return mp.load_robot(scenario.robot.config), scenario


def child(kind: str, root: Path) -> dict:
    """One new process's figures for a scenario kind (see the module)."""
    start = time.perf_counter()
    import mobile_pointer as mp  # noqa: F401
    from mobile_pointer.simulation import PointingSimulation, methods

    robot, scenario = _scenario(kind, root)
    package = time.perf_counter()
    import numba  # noqa: F401

    numba_s = time.perf_counter() - package
    methods.import_compiled()
    imported = time.perf_counter()
    loads, refresh, parts = _instrument()
    simulation = PointingSimulation(robot, scenario)
    begun = time.perf_counter()
    first = simulation.run("optimal")
    first_s = time.perf_counter() - begun
    begun = time.perf_counter()
    simulation.run("optimal")
    second_s = time.perf_counter() - begun
    return {
        "package_s": package - start,
        "numba_s": numba_s,
        "import_s": imported - package,
        "load_s": first.cache_load_s,
        "refresh_s": refresh[0],
        **parts,
        "functions": len(loads),
        "per_function": loads,
        "first_run_s": first_s,
        "first_wall_s": first.wall_time_s,
        "second_run_s": second_s,
    }


def _instrument() -> tuple[list, list, dict]:
    """Time numba's loads from its cache, its registry refreshes, its runtime's
    start and the environments it rebuilds (importing their modules)."""
    from numba.core import environment
    from numba.core.base import BaseContext
    from numba.core.caching import Cache
    from numba.core.runtime import rtsys

    loads: list = []
    refresh = [0.0]
    depth = [0]
    parts = {"nrt_s": 0.0, "envs_s": 0.0}
    load, base_refresh = Cache._load_overload, BaseContext.refresh
    runtime, initialize = type(rtsys), type(rtsys).initialize
    rebuild_env = environment._rebuild_env

    def timed_initialize(self, ctx):
        begun = time.perf_counter()
        initialize(self, ctx)
        parts["nrt_s"] += time.perf_counter() - begun

    def timed_rebuild_env(*args):  # unpickling looks it up by name
        begun = time.perf_counter()
        env = rebuild_env(*args)
        parts["envs_s"] += time.perf_counter() - begun
        return env

    def timed_load(self, sig, target_context):
        begun = time.perf_counter()
        result = load(self, sig, target_context)
        if result is not None:
            name = getattr(self, "_name", "?").split(" at ")[0]
            loads.append([name.removeprefix("<function "), time.perf_counter() - begun])
        return result

    def timed_refresh(self):
        begun = time.perf_counter()
        depth[0] += 1
        try:
            base_refresh(self)
        finally:
            depth[0] -= 1
        if not depth[0]:
            refresh[0] += time.perf_counter() - begun

    Cache._load_overload = timed_load
    BaseContext.refresh = timed_refresh
    runtime.initialize = timed_initialize
    environment._rebuild_env = timed_rebuild_env
    return loads, refresh, parts


def _spawn(kind: str, tree: Path) -> dict:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    out = subprocess.run(
        [sys.executable, str(Path(__file__).resolve()), "--child", kind],
        check=True,
        capture_output=True,
        text=True,
        cwd=tree,
        env=env,
    ).stdout
    return json.loads(out.splitlines()[-1])


def _median(rows: list[dict], key: str) -> float:
    return statistics.median(row[key] for row in rows)


KEYS = (
    "package_s",
    "numba_s",
    "import_s",
    "load_s",
    "refresh_s",
    "nrt_s",
    "envs_s",
    "functions",
    "first_run_s",
    "first_wall_s",
    "second_run_s",
)


def _summary(rows: list[dict]) -> dict:
    """The medians of a kind's repeats, per figure and per function loaded."""
    medians: dict = {key: _median(rows, key) for key in KEYS}
    functions: dict[str, list[float]] = {}
    for row in rows:
        for name, seconds in row["per_function"]:
            functions.setdefault(name, []).append(seconds)
    medians["per_function"] = {n: statistics.median(v) for n, v in functions.items()}
    return medians


def _print(tree: str, summaries: dict) -> None:
    print(f"\n{tree}: medians [s]")
    names = (k.removesuffix("_s") for k in KEYS)
    print(f"{'':16}" + "".join(f"{name:>11}" for name in names))
    for kind, medians in summaries.items():
        cells = (
            f"{medians[k]:11.0f}" if k == "functions" else f"{medians[k]:11.3f}"
            for k in KEYS
        )
        print(f"{kind:16}" + "".join(cells))
        loaded = medians["per_function"].items()
        print(" " * 16 + ", ".join(f"{n} {s * 1e3:.0f} ms" for n, s in loaded))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument(
        "--tree", type=Path, action="append", help="a project copy (repeatable)"
    )
    parser.add_argument("--child", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(child(args.child, Path.cwd())))
        return
    trees = [tree.resolve() for tree in args.tree or [ROOT]]
    for tree in trees:
        _spawn("tiago", tree)  # compiles a cold cache, untimed
    rows = {tree: {kind: [] for kind in KINDS} for tree in trees}
    for _ in range(args.repeats):  # interleaved: the machine's load alike
        for kind in KINDS:
            for tree in trees:
                rows[tree][kind].append(_spawn(kind, tree))
    results: dict = {"repeats": args.repeats, "trees": {}}
    for tree in trees:
        summaries = {kind: _summary(rows[tree][kind]) for kind in KINDS}
        results["trees"][str(tree)] = {
            kind: {"median": summaries[kind], "runs": rows[tree][kind]}
            for kind in KINDS
        }
        _print(str(tree), summaries)
    if args.out:
        args.out.write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    main()
