"""Sweep throughput: in-process, on 1 and 2 local workers, back to back.

    PYTHONPATH=. python benchmarks/sweeps.py [CASES] [METHOD] [--write]

With ``SWEEP_ROBOT=tiago`` in the environment, TIAGo's (issue 23). Paper-length
(10 s) cases with the optimal gains, initial arm states drawn at
random, integrated with ``simulation.method`` = METHOD (RK45-fast by
default). Measured in one run, in this order, each on warm caches:

* ``in_process``: the cases through ``metrics.run_batch`` in this process
  (the engine's own per-case work included), itemised per case: scenario
  resolution, the bare run (``PointingSimulation`` built and run), the
  summary and the row.
* ``workers_1``, ``workers_2``: ``run_sweep`` on a LocalCluster. The
  cluster's start (``startup_s``) and the workers' one-off load of imports,
  robot and compiled code (``warmup_s``) are reported apart from the
  dispatch (``compute_s``, first batch out to last chunk stored);
  ``cases_per_s`` is over ``compute_s``, ``cases_per_s_with_warmup`` over
  both. The engine's overhead is itemised per case, from each batch timed
  in its worker: the cases' own time in the workers against in-process
  (the machine's contention), a batch's time outside its cases, the
  workers' idle time (``workers x compute - busy``), and the client's CPU
  (client, scheduler and nannies: one process) while it dispatches.
* ``two_processes``: the in-process loop in two processes at once, half the
  cases each, no Dask: what two cores of this machine give this workload.
* with METHOD ``auto``, ``in_process_gains_as_in_the_file``: the rate before
  each case's ``simulation.gains`` was set to its one gain set.

``target`` is issue 25's: ``workers_2`` at >= 0.8 x 2 x ``in_process``.
Print ``uptime`` before and after; compare figures of one run only.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SWEEP = """
samples = {cases}
seed = 7
[base.simulation]
method = "{method}"
{robot}
[[axis]]
key = "arm.initial_position"
uniform = {initial}
"""
#: The robot (``SWEEP_ROBOT=tiago``): its base scenario lines and the initial
#: angles drawn, inside its URDF range [rad].
ROBOTS = {
    "paper": ("", "[[-3.0, -0.4], [3.0, 1.0]]"),
    "tiago": (
        '[base.robot]\nconfig = "tiago"\n[base.target]\nposition = [6.0, 3.0, 1.5]',
        "[[-1.2, -0.9], [1.2, 0.7]]",
    ),
}
ROBOT = os.environ.get("SWEEP_ROBOT", "paper")
HERE = Path(__file__).resolve()


def _spec(cases: int, method: str):
    from mobile_pointer.sweeps import load_sweep

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "sweep.toml"
        robot, initial = ROBOTS[ROBOT]
        text = SWEEP.format(cases=cases, method=method, robot=robot, initial=initial)
        path.write_text(text, encoding="utf-8")
        return load_sweep(path)


def _tasks(cases: int, method: str) -> tuple[object, list, list[dict]]:
    from mobile_pointer.sweeps import expand_cases
    from mobile_pointer.sweeps.engine import _task

    spec = _spec(cases, method)
    todo = expand_cases(spec)
    return spec, todo, [_task(c, spec) for c in todo]


def in_process(tasks: list[dict]) -> dict:
    """The cases through run_batch here, then itemised (warm caches)."""
    from mobile_pointer.results import summarize
    from mobile_pointer.scenario import resolve_scenario, robot_for
    from mobile_pointer.simulation import PointingSimulation
    from mobile_pointer.sweeps.metrics import _one_gain_set, case_row, run_batch

    run_batch(tasks[:2])  # imports, robot, compiled code
    start = time.perf_counter()
    run_batch(tasks)
    elapsed = time.perf_counter() - start
    spent = dict.fromkeys(("resolve", "bare_run", "summary_and_row"), 0.0)
    for task in tasks:
        a = time.perf_counter()
        scenario = resolve_scenario(_one_gain_set(task), task["source"])
        b = time.perf_counter()
        run = PointingSimulation(robot_for(scenario), scenario).run(task["gains"])
        c = time.perf_counter()
        case_row(summarize(run))
        d = time.perf_counter()
        for name, seconds in zip(spent, (b - a, c - b, d - c), strict=True):
            spent[name] += seconds
    return {
        "case_ms": 1e3 * elapsed / len(tasks),
        "cases_per_s": len(tasks) / elapsed,
        "itemised_ms": {k: 1e3 * v / len(tasks) for k, v in spent.items()},
    }


def as_in_the_file(tasks: list[dict]) -> float:
    """Cases/s in process with ``simulation.gains`` as the file has it ("both").

    What the engine did before it set each case's ``simulation.gains`` to the
    one gain set it runs: ``"auto"`` then designed and weighed the Riccati
    gains too, per case.
    """
    from mobile_pointer.results import summarize
    from mobile_pointer.scenario import resolve_scenario, robot_for
    from mobile_pointer.simulation import PointingSimulation
    from mobile_pointer.sweeps.metrics import case_row

    start = time.perf_counter()
    for task in tasks:
        scenario = resolve_scenario(task["scenario"], task["source"])
        run = PointingSimulation(robot_for(scenario), scenario).run(task["gains"])
        case_row(summarize(run))
    return len(tasks) / (time.perf_counter() - start)


def two_processes(cases: int, method: str) -> dict:
    """Half the cases in each of two processes at once (no Dask)."""
    go = time.time() + 6.0  # both warm before it
    children = [
        subprocess.Popen(
            [sys.executable, str(HERE), str(cases), method, "--half", str(k), str(go)],
            stdout=subprocess.PIPE,
            text=True,
        )
        for k in range(2)
    ]
    halves = [json.loads(p.communicate()[0]) for p in children]
    elapsed = max(h["end"] for h in halves) - go
    return {
        "cases_per_s": cases / elapsed,
        "per_process_cases_per_s": [h["cases"] / (h["end"] - go) for h in halves],
    }


def _half(cases: int, method: str, part: int, go: float) -> None:
    from mobile_pointer.sweeps.metrics import run_batch

    _, _, tasks = _tasks(cases, method)
    mine = tasks[part::2]
    run_batch(mine[:2])
    while time.time() < go:
        time.sleep(0.001)
    run_batch(mine)
    print(json.dumps({"cases": len(mine), "end": time.time()}))


def _spans(folder: str):
    """``run_arrow`` timed in the worker: each batch's start, end, pid to a file."""

    def timed(tasks: list, schema):
        from mobile_pointer.sweeps.metrics import run_arrow

        start = time.time()
        batch = run_arrow(tasks, schema)
        with open(Path(folder) / f"{os.getpid()}.txt", "a", encoding="utf-8") as out:
            out.write(f"{start} {time.time()}\n")
        return batch

    return timed


def on_workers(spec, todo: list, workers: int, own_ms: float) -> dict:
    import pyarrow.parquet as pq

    from mobile_pointer.sweeps import EngineOptions, dispatch, engine, run_sweep

    marks: dict = {}
    real_dispatch, real_task = engine.dispatch, dispatch.run_arrow

    def timed(*args, **kwargs):
        marks["start"], cpu = time.time(), time.process_time()
        real_dispatch(*args, **kwargs)
        marks["end"], marks["cpu"] = time.time(), time.process_time() - cpu

    with tempfile.TemporaryDirectory() as spans, tempfile.TemporaryDirectory() as out:
        engine.dispatch, dispatch.run_arrow = timed, _spans(spans)
        try:
            outcome = run_sweep(
                spec, todo, out, EngineOptions(workers=workers, interval=1e9)
            )
        finally:
            engine.dispatch, dispatch.run_arrow = real_dispatch, real_task
        table = pq.read_table(Path(out) / "cases")
        batches = [
            [float(x) for x in line.split()]
            for f in Path(spans).iterdir()
            for line in f.read_text().splitlines()
        ]
    cases = len(todo)
    compute = marks["end"] - marks["start"]
    own = sum(table.column("wall_time_s").to_pylist())
    busy = sum(end - start for start, end in batches)
    return {
        "startup_s": outcome.startup_s,
        "warmup_s": outcome.warmup_s,
        "compute_s": compute,
        "cases_per_s": cases / compute,
        "cases_per_s_with_warmup": cases / (compute + outcome.warmup_s),
        "batches": outcome.batches,
        "overhead_ms_per_case": {
            # the cases themselves, slower in a worker than here
            "case_in_worker_minus_in_process": own / cases * 1e3 - own_ms,
            # in a batch, outside its cases (the rows to Arrow, the load check)
            "batch_outside_cases": 1e3 * (busy - own) / cases,
            # workers waiting: tasks in flight, the first and the last batches
            "workers_idle": 1e3 * (workers * compute - busy) / cases,
            # this process (client, scheduler, nannies) while it dispatches
            "client_cpu": 1e3 * marks["cpu"] / cases,
        },
        "overhead_fraction": (workers * compute - own) / own,
    }


def main(cases: int, method: str = "RK45-fast") -> dict:
    spec, todo, tasks = _tasks(cases, method)
    result: dict = {"cases": cases, "method": method}
    result["in_process"] = here = in_process(tasks)
    if method == "auto":
        result["in_process_gains_as_in_the_file"] = as_in_the_file(tasks)
    for workers in (1, 2):
        result[f"workers_{workers}"] = on_workers(spec, todo, workers, here["case_ms"])
    result["two_processes"] = two_processes(cases, method)
    result["in_process_again"] = in_process(tasks)["cases_per_s"]
    bound = 0.8 * 2 * here["cases_per_s"]
    result["target"] = {
        "workers_2_cases_per_s": result["workers_2"]["cases_per_s"],
        "0.8 x 2 x in_process": bound,
        "met": result["workers_2"]["cases_per_s"] >= bound,
        "workers_2 / two_processes": result["workers_2"]["cases_per_s"]
        / result["two_processes"]["cases_per_s"],
    }
    return result


if __name__ == "__main__":  # worker processes import this file again
    args = [a for a in sys.argv[1:] if a != "--write"]
    count = int(args[0]) if args else 200
    chosen = args[1] if len(args) > 1 else "RK45-fast"
    if "--half" in args:
        _half(count, chosen, int(args[3]), float(args[4]))
        sys.exit(0)
    before = os.getloadavg()
    found = main(count, chosen)
    found["load_average"] = {"before": before, "after": os.getloadavg()}
    found["measured"] = time.strftime("%Y-%m-%d %H:%M")
    found["robot"] = ROBOT
    print(json.dumps(found, indent=2))
    if "--write" in sys.argv:
        path = HERE.with_name("sweeps.json")
        previous = json.loads(path.read_text()) if path.exists() else {}
        previous[chosen if ROBOT == "paper" else f"{chosen} {ROBOT}"] = found
        path.write_text(json.dumps(previous, indent=2) + "\n", encoding="utf-8")
