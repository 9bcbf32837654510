"""Running a sweep on ``dask.distributed``: a LocalCluster or a running one.

The default cluster has one single-threaded worker process per core and
listens on 127.0.0.1 only: scheduler, workers, nannies and the dashboard
(Dask's dashboard would otherwise listen on 0.0.0.0:8787). Cases go in
batches, one engine task each, so the engine's cost per case stays small;
each finished batch is one Parquet chunk. A batch whose worker died is run
again by the scheduler (or resubmitted here), so every case is stored once.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import pyarrow as pa

from .cases import Case
from .cluster import client_for
from .metrics import BASE_COLUMNS, METRIC_COLUMNS, run_batch
from .progress import Progress
from .spec import SweepSpec
from .store import ResultStore

__all__ = ["EngineOptions", "SweepOutcome", "open_store", "row_schema", "run_sweep"]

#: Most cases per task when the sweep file does not say (about 7 s of 10-s runs).
MAX_BATCH = 50
#: Times a batch is resubmitted after its workers died before it is recorded
#: as failed.
RESUBMITS = 2


@dataclass
class EngineOptions:
    """Where and how to run.

    Attributes:
        scheduler: Address of a running scheduler (``tcp://HOST:PORT``), or
            None to start a LocalCluster.
        workers: Worker processes of the LocalCluster (default: one per core).
        stream: Where progress goes (stderr by default).
        interval: Seconds between plain progress lines.
    """

    scheduler: str | None = None
    workers: int | None = None
    stream: TextIO | None = None
    interval: float = 10.0


@dataclass
class SweepOutcome:
    """What a sweep did.

    Attributes:
        store: The results.
        already: Cases found stored at the start.
        ran: Cases run now.
        workers: Workers that ran them.
        scheduler: The scheduler's address.
        dashboard: The dashboard's link ("" if none).
        wall_time_s: Time from the cluster's start to the last chunk [s].
        startup_s: Time to start (or reach) the cluster [s].
        batches: Rows of each chunk written.
    """

    store: ResultStore
    already: int = 0
    ran: int = 0
    workers: int = 0
    scheduler: str = ""
    dashboard: str = ""
    wall_time_s: float = 0.0
    startup_s: float = 0.0
    batches: list[int] = field(default_factory=list)


def _arrow_type(value: Any) -> pa.DataType:
    if isinstance(value, bool):
        return pa.bool_()
    if isinstance(value, int):
        return pa.int64()
    if isinstance(value, float):
        return pa.float64()
    return pa.string()


def row_schema(cases: list[Case]) -> pa.Schema:
    """Identity columns, the inputs (typed from the first case), the metrics."""
    inputs = [
        (k, _arrow_type(v)) for k, v in (cases[0].inputs if cases else {}).items()
    ]
    return pa.schema([*BASE_COLUMNS, *inputs, *METRIC_COLUMNS])


def _task(case: Case, spec: SweepSpec) -> dict[str, Any]:
    return {
        "case": case.index,
        "id": case.id,
        "gains": case.gains,
        "scenario": case.scenario,
        "source": spec.source,
        "inputs": case.inputs,
        "error": case.error,
        "gains_only": spec.gains_only,
    }


def _batches(todo: list[Case], size: int) -> list[list[Case]]:
    return [todo[i : i + size] for i in range(0, len(todo), size)]


def _failed_rows(batch: list[Case], reason: str) -> list[dict[str, Any]]:
    return [
        {
            "case": c.index,
            "case_id": c.id,
            "gains": c.gains,
            **c.inputs,
            "error": reason,
        }
        for c in batch
    ]


def open_store(spec: SweepSpec, cases: list[Case], out: str | Path) -> ResultStore:
    """The sweep's store in ``out`` (checked, locked), before any cluster starts.

    Raises:
        OutputFolderError: If ``out`` cannot hold this sweep's rows.
    """
    return ResultStore(out, row_schema(cases), spec.identity, spec.description())


def run_sweep(
    spec: SweepSpec,
    cases: list[Case],
    out: str | Path | ResultStore,
    options: EngineOptions,
) -> SweepOutcome:
    """Run the cases not yet stored in ``out``; append their rows as they finish.

    Args:
        spec: The checked sweep file.
        cases: Its cases (:func:`~mobile_pointer.sweeps.cases.expand_cases`).
        out: The output folder, or its store from :func:`open_store` (kept
            open: the caller closes it).
        options: Where and how to run.

    Returns:
        What was run, and the store.
    """
    if not isinstance(out, ResultStore):
        store = open_store(spec, cases, out)
        try:
            return run_sweep(spec, cases, store, options)
        finally:
            store.close()
    return _run(spec, cases, out, options)


def _run(
    spec: SweepSpec, cases: list[Case], store: ResultStore, options: EngineOptions
) -> SweepOutcome:
    from distributed import as_completed

    stream = options.stream if options.stream is not None else sys.stderr
    done = store.done_ids()
    unique = {c.id: c for c in reversed(cases)}  # the first case of each id
    todo = sorted(
        (c for i, c in unique.items() if i not in done), key=lambda c: c.index
    )
    outcome = SweepOutcome(store, already=len(unique) - len(todo))
    if not todo:
        print(f"all {len(unique)} cases already stored in {store.folder}", file=stream)
        return outcome
    start = time.perf_counter()
    client, cluster = client_for(options.scheduler, options.workers)
    outcome.startup_s = time.perf_counter() - start
    try:
        outcome.scheduler = client.scheduler.address
        outcome.dashboard = client.dashboard_link or ""
        outcome.workers = len(client.scheduler_info()["workers"])
        print(
            f"scheduler {outcome.scheduler}, {outcome.workers} workers, "
            f"dashboard {outcome.dashboard}",
            file=stream,
        )
        size = spec.batch or max(
            1, min(MAX_BATCH, math.ceil(len(todo) / (4 * outcome.workers)))
        )
        progress = Progress(len(todo), stream, options.interval)
        batches: dict[str, tuple[list[Case], int]] = {}

        def submit(batch: list[Case], key: str, tries: int) -> Any:
            tasks = [_task(c, spec) for c in batch]
            future = client.submit(run_batch, tasks, key=key, pure=False)
            batches[future.key] = (batch, tries)
            return future

        pending = as_completed(
            [
                submit(b, f"sweep-{b[0].id[:16]}-{k}", 0)
                for k, b in enumerate(_batches(todo, size))
            ]
        )
        for future in pending:
            batch, tries = batches.pop(future.key)
            if future.status == "finished":
                rows = future.result()
            elif tries < RESUBMITS:  # its workers died too often
                pending.add(submit(batch, f"{future.key}-r{tries + 1}", tries + 1))
                continue
            else:
                rows = _failed_rows(batch, f"engine: {future.exception()!r}")
            store.write(rows)
            outcome.batches.append(len(rows))
            progress.update(len(rows), sum(1 for r in rows if r.get("error")))
        progress.close()
        outcome.ran = len(todo)
    except KeyboardInterrupt:
        print(
            f"\ninterrupted: {len(store.done_ids())} cases are stored in "
            f"{store.folder}; the same command resumes",
            file=stream,
        )
        raise
    finally:
        outcome.wall_time_s = time.perf_counter() - start
        client.close()
        if cluster is not None:
            cluster.close()
    return outcome
