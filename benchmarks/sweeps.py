"""Sweep throughput on 1 and 2 local workers, and the engine's cost per case.

    PYTHONPATH=. python benchmarks/sweeps.py [CASES] [METHOD]

Paper-length (10 s) cases with the optimal gains, initial arm states drawn at
random, integrated with ``simulation.method`` = METHOD (RK45 by default;
RK45-fast for the compiled path). The engine's overhead per case is
``(workers x compute wall time - sum of the cases' own times) / cases``, the
cluster's start-up excluded (it is reported on its own).
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

SWEEP = """
samples = {cases}
seed = 7
[base.simulation]
method = "{method}"
[[axis]]
key = "arm.initial_position"
uniform = [[-3.0, -0.4], [3.0, 1.0]]
"""


def main(cases: int, method: str = "RK45") -> dict:
    import pyarrow.parquet as pq

    from mobile_pointer.sweeps import EngineOptions, expand_cases, load_sweep
    from mobile_pointer.sweeps.engine import _task
    from mobile_pointer.sweeps.metrics import run_batch

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "sweep.toml"
        path.write_text(SWEEP.format(cases=cases, method=method), encoding="utf-8")
        spec = load_sweep(path)
    todo = expand_cases(spec)
    run_batch([_task(todo[0], spec)])  # warm up the robot and the imports
    start = time.perf_counter()
    serial = run_batch([_task(c, spec) for c in todo])
    serial_s = time.perf_counter() - start
    result = {
        "cases": cases,
        "method": method,
        "case_s": serial_s / cases,
        "serial_cases_per_s": cases / serial_s,
    }
    del serial
    from mobile_pointer.sweeps import run_sweep

    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as out:
            outcome = run_sweep(
                spec, todo, out, EngineOptions(workers=workers, interval=1e9)
            )
            table = pq.read_table(Path(out) / "cases")
            compute = outcome.wall_time_s - outcome.startup_s
            own = sum(table.column("wall_time_s").to_pylist())
            result[f"workers_{workers}"] = {
                "startup_s": outcome.startup_s,
                "compute_s": compute,
                "cases_per_s": cases / compute,
                "batches": len(outcome.batches),
                "overhead_per_case_s": (workers * compute - own) / cases,
                "overhead_fraction": (workers * compute - own) / own,
            }
    result["scaling_1_to_2"] = (
        result["workers_2"]["cases_per_s"] / result["workers_1"]["cases_per_s"]
    )
    return result


if __name__ == "__main__":  # worker processes import this file again
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 80
    print(
        json.dumps(main(count, sys.argv[2] if len(sys.argv) > 2 else "RK45"), indent=2)
    )
