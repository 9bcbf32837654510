"""Running a sweep on ``dask.distributed``: a LocalCluster or a running one.

The default cluster has one single-threaded worker process per core and
listens on 127.0.0.1 only: scheduler, workers, nannies and the dashboard
(Dask's dashboard would otherwise listen on 0.0.0.0:8787). Before any case
is dispatched the client compiles the compiled loop if its cache is cold
(:mod:`.warm`), and each worker loads its imports, robot and compiled code
once (``warmup_s``). Cases then go in batches, one engine task each
(:mod:`.dispatch`), and each finished batch is one Parquet chunk. A batch
whose worker died is run again by the scheduler (or resubmitted here), so
every case is stored once.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import pyarrow as pa

from .cases import Case
from .cluster import client_for
from .dispatch import dispatch, task_of, warm_workers
from .metrics import BASE_COLUMNS, METRIC_COLUMNS
from .progress import Progress
from .spec import SweepSpec
from .store import ResultStore
from .warm import compile_on_client

__all__ = ["EngineOptions", "SweepOutcome", "open_store", "row_schema", "run_sweep"]

#: A case as a worker's task (kept here for the tests and benchmarks).
_task = task_of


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
        warmup_s: Time for the workers to load their imports, robot and
            compiled code, once each, side by side [s].
        compile_s: Time the client spent compiling the compiled loop on a
            cold cache, before the cluster started [s] (0: none).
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
    warmup_s: float = 0.0
    compile_s: float = 0.0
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
    if not spec.gains_only:
        outcome.compile_s = compile_on_client(todo, spec.source, stream)
    start = time.perf_counter()
    client, cluster = client_for(options.scheduler, options.workers)
    outcome.startup_s = time.perf_counter() - start
    try:
        outcome.scheduler = client.scheduler.address
        outcome.dashboard = client.dashboard_link or ""
        workers = list(client.scheduler_info()["workers"])
        outcome.workers = len(workers)
        print(
            f"scheduler {outcome.scheduler}, {outcome.workers} workers, "
            f"dashboard {outcome.dashboard}",
            file=stream,
        )
        first = next((c for c in todo if not c.error), todo[0])  # one that runs
        outcome.warmup_s = warm_workers(client, workers, task_of(first, spec))
        progress = Progress(len(todo), stream, options.interval)

        def stored(count: int, failed: int) -> None:
            outcome.batches.append(count)
            progress.update(count, failed)

        dispatch(client, spec, todo, store, outcome.workers, stored)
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
