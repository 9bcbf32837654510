"""The batches of a sweep on a Dask client: sizes, the workers' warm-up, dispatch.

Batches are sized by guided self-scheduling: each takes ``1 / (GUIDED x
workers)`` of the cases left, between ``MIN_BATCH`` and ``MAX_BATCH``
(:func:`batch_sizes`), so the first batches amortise the scheduler's cost
per task (a few ms) over many cases and the last, small ones end the
workers together. At most ``IN_FLIGHT`` batches per worker are out at once,
queued at the scheduler, so no worker waits for the client and the
client's memory does not grow with the sweep. A batch's rows come back as
one Arrow record batch (``metrics.run_arrow``) and are stored as they come.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Iterator
from typing import Any

import pyarrow as pa

from .cases import Case
from .metrics import run_arrow, warm_worker
from .spec import SweepSpec
from .store import ResultStore

__all__ = [
    "GUIDED",
    "IN_FLIGHT",
    "MAX_BATCH",
    "MIN_BATCH",
    "RESUBMITS",
    "batch_size",
    "batch_sizes",
    "dispatch",
    "task_of",
    "warm_workers",
]

#: Most cases per task when the sweep file does not say (about 2 s of 10-s
#: runs on the compiled loop, 10 s on RK45).
MAX_BATCH = 50
#: Fewest cases per task when the sweep file does not say (the last batches).
MIN_BATCH = 4
#: A batch takes ``1 / (GUIDED x workers)`` of the cases left.
GUIDED = 3
#: Batches out at once per worker (queued at the scheduler).
IN_FLIGHT = 3
#: Times a batch is resubmitted after its workers died before it is recorded
#: as failed.
RESUBMITS = 2


def task_of(case: Case, spec: SweepSpec) -> dict[str, Any]:
    """What a worker needs to run one case (plain data, pickled)."""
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


def batch_size(left: int, workers: int, fixed: int | None = None) -> int:
    """Cases in the next batch: ``fixed``, or guided by the cases left.

    Args:
        left: Cases left to dispatch (an estimate is enough: at least 1 counted).
        workers: Workers at the start (at least 1 counted).
        fixed: The sweep file's ``batch`` (None: guided).
    """
    guided = math.ceil(max(left, 1) / (GUIDED * max(workers, 1)))
    return fixed or min(MAX_BATCH, max(MIN_BATCH, guided))


def batch_sizes(count: int, workers: int, fixed: int | None = None) -> list[int]:
    """Cases per batch, in dispatch order, for ``count`` cases (:func:`batch_size`)."""
    sizes: list[int] = []
    left = count
    while left > 0:
        sizes.append(min(left, batch_size(left, workers, fixed)))
        left -= sizes[-1]
    return sizes


def failed_rows(batch: list[Case], reason: str) -> list[dict[str, Any]]:
    """Rows of a batch no worker could run: its cases with ``reason``."""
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


def warm_workers(client: Any, workers: list[str], task: dict[str, Any]) -> float:
    """Each worker loads its imports, robot and compiled code, side by side.

    Returns:
        The seconds it took [s].
    """
    from distributed import wait

    start = time.perf_counter()
    key = f"warm-{task['id'][:16]}-{time.time_ns()}"
    futures = [
        client.submit(
            warm_worker,
            [task],
            key=f"{key}-{k}",
            workers=[address],
            allow_other_workers=True,  # if it dies, another warms instead
            pure=False,
        )
        for k, address in enumerate(workers)
    ]
    wait(futures)
    return time.perf_counter() - start


def counts(rows: pa.RecordBatch | list[dict[str, Any]]) -> tuple[int, int]:
    """Rows of a chunk, and how many of them failed."""
    if isinstance(rows, list):
        return len(rows), sum(1 for r in rows if r.get("error"))
    return rows.num_rows, rows.num_rows - rows.column("error").null_count


def dispatch(
    client: Any,
    spec: SweepSpec,
    todo: Iterator[Case],
    expected: int,
    store: ResultStore,
    workers: int,
    stored: Callable[[int, int], None],
) -> None:
    """Run the cases in batches, ``IN_FLIGHT`` per worker out at once.

    The cases are taken from ``todo`` only as batches go out, so no more
    than ``IN_FLIGHT x workers`` batches of them are held at once.

    Args:
        client: The Dask client.
        spec: The sweep.
        todo: The cases to run, in order (made as they are taken).
        expected: About how many they are (at least), for the batch sizes.
        store: Where each batch's rows go, as it finishes.
        workers: Workers at the start.
        stored: Called with the rows of each chunk written and how many
            of them failed.
    """
    from distributed import as_completed

    batches: dict[str, tuple[list[Case], int]] = {}
    taken = 0

    def submit(batch: list[Case], key: str, tries: int) -> Any:
        tasks = [task_of(c, spec) for c in batch]
        future = client.submit(run_arrow, tasks, store.schema, key=key, pure=False)
        batches[future.key] = (batch, tries)
        return future

    def submit_next() -> Any | None:
        nonlocal taken
        size = batch_size(expected - taken, workers, spec.batch)
        batch = list(itertools.islice(todo, size))
        if not batch:
            return None
        taken += len(batch)
        return submit(batch, f"sweep-{batch[0].id[:16]}-{batch[0].index}", 0)

    first = [submit_next() for _ in range(IN_FLIGHT * max(workers, 1))]
    pending = as_completed([f for f in first if f is not None])
    for future in pending:
        batch, tries = batches.pop(future.key)
        if future.status == "finished":
            rows: pa.RecordBatch | list[dict[str, Any]] = future.result()
        elif tries < RESUBMITS:  # its workers died too often
            pending.add(submit(batch, f"{future.key}-r{tries + 1}", tries + 1))
            continue
        else:
            rows = failed_rows(batch, f"engine: {future.exception()!r}")
        following = submit_next()
        if following is not None:
            pending.add(following)
        store.write(rows)
        stored(*counts(rows))
