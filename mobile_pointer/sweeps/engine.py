"""Running a sweep on ``dask.distributed``: a LocalCluster or a running one.

The default cluster has one single-threaded worker process per core and
listens on 127.0.0.1 only: scheduler, workers, nannies and the dashboard
(Dask's dashboard would otherwise listen on 0.0.0.0:8787). Before any case
is dispatched the client compiles the compiled loop if its cache is cold
(:mod:`.warm`), and each worker loads its imports, robot and compiled code
once (``warmup_s``). Cases then go in batches, one engine task each
(:mod:`.dispatch`), and each finished batch is one Parquet chunk. A batch
whose worker died is run again by the scheduler (or resubmitted here), so
every case is stored once. The cases are made as they are dispatched
(:func:`~.cases.iter_cases`); the client keeps only their ids
(:class:`~.cases.CaseLedger`), so its memory does not grow with the
number of cases but by their ids.
"""

from __future__ import annotations

import itertools
import sys
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import pyarrow as pa

from .cases import Case, CaseLedger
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
        cases: The ids and places of every case of the sweep (all of them,
            whether stored before or run now).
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
    cases: CaseLedger = field(default_factory=CaseLedger)


def _arrow_type(value: Any) -> pa.DataType:
    if isinstance(value, bool):
        return pa.bool_()
    if isinstance(value, int):
        return pa.int64()
    if isinstance(value, float):
        return pa.float64()
    return pa.string()


def row_schema(first: Case | None) -> pa.Schema:
    """Identity columns, the inputs (typed from the first case), the metrics."""
    inputs = [(k, _arrow_type(v)) for k, v in (first.inputs if first else {}).items()]
    return pa.schema([*BASE_COLUMNS, *inputs, *METRIC_COLUMNS])


def open_store(spec: SweepSpec, first: Case | None, out: str | Path) -> ResultStore:
    """The sweep's store in ``out`` (checked, locked), before any cluster starts.

    Args:
        spec: The sweep.
        first: Its first case (its inputs type the columns), or None.
        out: The output folder.

    Raises:
        OutputFolderError: If ``out`` cannot hold this sweep's rows.
    """
    return ResultStore(out, row_schema(first), spec.identity, spec.description())


def run_sweep(
    spec: SweepSpec,
    cases: Iterable[Case],
    out: str | Path | ResultStore,
    options: EngineOptions,
) -> SweepOutcome:
    """Run the cases not yet stored in ``out``; append their rows as they finish.

    Args:
        spec: The checked sweep file.
        cases: Its cases, in order: made as they are dispatched
            (:func:`~mobile_pointer.sweeps.cases.iter_cases`), or a list.
        out: The output folder, or its store from :func:`open_store` (kept
            open: the caller closes it).
        options: Where and how to run.

    Returns:
        What was run, the ids of every case, and the store.
    """
    cases = iter(cases)
    if not isinstance(out, ResultStore):
        first = next(cases, None)
        store = open_store(spec, first, out)
        try:
            rest = cases if first is None else itertools.chain([first], cases)
            return run_sweep(spec, rest, store, options)
        finally:
            store.close()
    return _run(spec, cases, out, options)


def _run(
    spec: SweepSpec, cases: Iterator[Case], store: ResultStore, options: EngineOptions
) -> SweepOutcome:
    stream = options.stream if options.stream is not None else sys.stderr
    done = store.done_ids()
    outcome = SweepOutcome(store)
    ledger = outcome.cases

    def unstored() -> Iterator[Case]:  # the first case of each id, not stored
        for case in cases:
            if ledger.record(case) and case.id not in done:
                yield case
            elif case.id in done and ledger.index[case.id] == case.index:
                outcome.already += 1

    todo = unstored()
    head = next(todo, None)
    if head is None:
        print(
            f"all {len(ledger.index)} cases already stored in {store.folder}",
            file=stream,
        )
        return outcome
    todo = itertools.chain([head], todo)
    expected = max(spec.count - len(done), 1)
    outcome.compile_s = compile_on_client(spec, stream)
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
        outcome.warmup_s = warm_workers(client, workers, task_of(head, spec))
        progress = Progress(expected, stream, options.interval)

        def stored(count: int, failed: int) -> None:
            outcome.batches.append(count)
            outcome.ran += count
            progress.update(count, failed)

        dispatch(client, spec, todo, expected, store, outcome.workers, stored)
        progress.close()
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
