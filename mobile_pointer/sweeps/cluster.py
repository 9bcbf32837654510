"""Where a sweep runs: a local cluster on 127.0.0.1, or a running scheduler.

Everything about the cluster is checked before it starts, in seconds:
``--workers`` against this machine's cores and memory, ``--scheduler``
against the form ``tcp://HOST:PORT``, and the peer itself: it must answer
as a Dask scheduler does (its handshake, a few hundred bytes, within
``CONNECT_TIMEOUT``) before a client connects. A peer's frame lengths are
never trusted: a frame over ``MAX_FRAME_BYTES`` closes the connection
instead of being allocated.
"""

from __future__ import annotations

import logging
import os
import socket
import struct
from typing import Any
from urllib.parse import urlsplit

from ..errors import InvalidInputError

__all__ = [
    "CONNECT_TIMEOUT",
    "MAX_FRAME_BYTES",
    "SCHEDULER_CONFIG",
    "WORKER_BYTES",
    "WORKER_CONFIG",
    "check_scheduler",
    "client_for",
    "max_workers",
]

#: Seconds a scheduler has to answer (the probe, then the client's connect).
CONNECT_TIMEOUT = 5.0
#: Largest frame a peer may send [bytes]: a batch's rows are kilobytes.
MAX_FRAME_BYTES = 1 << 30
#: Memory one local worker takes with its robot and compiled loop [bytes].
WORKER_BYTES = 250 * 2**20
#: Most workers per core (more only wait for the same cores).
WORKERS_PER_CORE = 2
_HANDSHAKE_BYTES = 1 << 16
#: Dask settings of the local workers (passed on by their nannies).
WORKER_CONFIG = {"distributed.worker.profile.enabled": False}
#: Dask settings of the local scheduler, which runs in the client's process.
#: Its debugging log of task transitions keeps the last 1000 by default, and
#: each holds on to its task's cases: 0.5 MB a 50-case batch, up to 250 MB
#: (measured on 2026-12-18: the client grew 75 kB a 4-case batch until 500
#: batches, and not at all with 10 entries).
SCHEDULER_CONFIG = {"distributed.admin.low-level-log-length": 10}


def _available_memory() -> int:
    """Memory available to new processes [bytes] (Linux's MemAvailable)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_AVPHYS_PAGES")


def max_workers() -> tuple[int, str]:
    """The most local workers this machine holds, and why."""
    cores = os.cpu_count() or 1
    memory = _available_memory()
    by_memory = max(1, memory // WORKER_BYTES)
    most = min(WORKERS_PER_CORE * cores, by_memory)
    reason = (
        f"{cores} cores ({WORKERS_PER_CORE} workers each) and "
        f"{memory / 2**30:.1f} GiB available ({WORKER_BYTES // 2**20} MB a worker)"
    )
    return int(most), reason


def check_workers(workers: int | None) -> int:
    """``--workers``, or one per core, within :func:`max_workers`.

    Raises:
        InvalidInputError: Naming ``--workers`` and the limit's reason.
    """
    most, reason = max_workers()
    chosen = workers if workers is not None else min(os.cpu_count() or 1, most)
    if not 1 <= chosen <= most:
        raise InvalidInputError("--workers", chosen, f"1..{most} here: {reason}")
    return chosen


def check_scheduler(address: str) -> str:
    """A running Dask scheduler at ``address``, answering within seconds.

    Raises:
        InvalidInputError: Naming ``--scheduler``: a malformed address, no
            answer, or a peer that does not speak as a Dask scheduler.
    """
    valid = "tcp://HOST:PORT of a running Dask scheduler"
    parts = urlsplit(address)
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme != "tcp" or not parts.hostname or port is None or parts.path:
        raise InvalidInputError("--scheduler", address, valid, "not tcp://HOST:PORT")
    try:
        with socket.create_connection(
            (parts.hostname, port), timeout=CONNECT_TIMEOUT
        ) as peer:
            header = _read(peer, 8)
            (length,) = struct.unpack("<Q", header)
            if not 16 <= length <= _HANDSHAKE_BYTES:
                raise ValueError(f"a first message of {length} bytes")
            body = _read(peer, length)
    except (OSError, ValueError) as exc:
        raise InvalidInputError(
            "--scheduler", address, valid, f"no Dask scheduler answers: {exc}"
        ) from None
    if b"pickle-protocol" not in body:
        raise InvalidInputError(
            "--scheduler", address, valid, "the peer does not speak as Dask does"
        )
    return address


def _read(peer: socket.socket, count: int) -> bytes:
    data = b""
    while len(data) < count:
        chunk = peer.recv(count - len(data))
        if not chunk:
            raise ValueError("the peer closed the connection")
        data += chunk
    return data


def _bound_frames() -> None:
    """Refuse, rather than allocate, a frame longer than ``MAX_FRAME_BYTES``."""
    from distributed.comm import tcp

    if getattr(tcp.read_bytes_rw, "bounded", False):
        return
    unbounded = tcp.read_bytes_rw

    async def read_bytes_rw(stream: Any, n: int) -> Any:
        if not 0 <= n <= MAX_FRAME_BYTES:
            raise OSError(f"a peer announced a frame of {n} bytes")
        return await unbounded(stream, n)

    read_bytes_rw.bounded = True  # type: ignore[attr-defined]
    tcp.read_bytes_rw = read_bytes_rw


def client_for(scheduler: str | None, workers: int | None) -> tuple[Any, Any]:
    """A client, and the LocalCluster it started (or None).

    Args:
        scheduler: A checked ``tcp://HOST:PORT``, or None for a local cluster.
        workers: Local worker processes (checked by :func:`check_workers`).
    """
    from distributed import Client, LocalCluster

    _bound_frames()
    if not logging.getLogger("mobile_pointer").isEnabledFor(logging.INFO):
        for name in ("distributed", "bokeh", "tornado"):  # progress is ours
            logging.getLogger(name).setLevel(logging.ERROR)
    if scheduler:
        client = Client(scheduler, timeout=f"{CONNECT_TIMEOUT}s")
        client.wait_for_workers(1, timeout=60)
        return client, None
    import dask

    # The workers' statistical profiler samples the running case's stack
    # every 10 ms (for the dashboard's profile page): a few % of each case.
    with dask.config.set({**WORKER_CONFIG, **SCHEDULER_CONFIG}):
        cluster = LocalCluster(
            n_workers=check_workers(workers),
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",
            silence_logs=logging.ERROR,
        )
    return Client(cluster), cluster
