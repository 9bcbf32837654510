"""A cluster of separate processes on loopback, as on a real cluster by hand.

``dask scheduler --host 127.0.0.1`` and ``dask worker`` processes started
here (each with ``--dashboard-address 127.0.0.1:0``: ``--no-dashboard``
alone leaves their HTTP servers on 0.0.0.0), the sweep run against them by
address: a worker killed (SIGKILL) mid-sweep and a new one started, and the
client killed mid-sweep and run again into the same folder. The stored rows
are compared with the rows of the same cases run here in this process.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pyarrow as pa
import pytest

from mobile_pointer.sweeps import expand_cases, load_sweep
from mobile_pointer.sweeps.engine import _task, row_schema
from mobile_pointer.sweeps.metrics import run_batch
from tests.support.sweeps import LONG, VOLATILE, environment, rows, run, start, write

SMALL = """
[base.simulation]
duration = 1.0
[[axis]]
key = "arm.initial_position"
values = [[0.0, 0.0], [1.0, 0.2], [-1.0, 0.4], [2.0, -0.3]]
"""
DASK = [sys.executable, "-m", "dask"]


class HandCluster:
    """``dask scheduler`` and ``dask worker`` processes on 127.0.0.1."""

    def __init__(self, folder: Path) -> None:
        self.env = environment()
        file = folder / "scheduler.json"
        self.scheduler = self._start(
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--dashboard-address",  # its HTTP server: else 0.0.0.0:8787
            "127.0.0.1:0",
            "--scheduler-file",
            str(file),
        )
        self.workers: list[subprocess.Popen] = []
        deadline = time.monotonic() + 60
        while not file.exists() or not file.read_text():
            assert self.scheduler.poll() is None, "the scheduler exited"
            assert time.monotonic() < deadline, "no scheduler file"
            time.sleep(0.1)
        time.sleep(0.2)  # written whole
        self.address = json.loads(file.read_text())["address"]

    def _start(self, *args: str) -> subprocess.Popen:
        return subprocess.Popen(
            [*DASK, *args],
            env=self.env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )

    def add_worker(self) -> subprocess.Popen:
        worker = self._start(
            "worker",
            self.address,
            "--host",
            "127.0.0.1",
            "--nthreads",
            "1",
            "--dashboard-address",  # else on every interface
            "127.0.0.1:0",
            "--no-nanny",
        )
        self.workers.append(worker)
        return worker

    def live(self) -> list[subprocess.Popen]:
        return [w for w in self.workers if w.poll() is None]

    def wait_for_workers(self, count: int) -> None:
        from distributed import Client

        with Client(self.address, timeout="10s") as client:
            client.wait_for_workers(count, timeout=60)

    def listening(self) -> set[str]:
        """The addresses its processes listen on."""
        found = set()
        for process in [self.scheduler, *self.live()]:
            for conn in psutil.Process(process.pid).net_connections(kind="inet"):
                if conn.status == psutil.CONN_LISTEN:
                    found.add(conn.laddr.ip)
        return found

    def close(self) -> None:
        for process in [*reversed(self.workers), self.scheduler]:
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        for process in [*self.workers, self.scheduler]:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait(timeout=10)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory: pytest.TempPathFactory):
    hand = HandCluster(tmp_path_factory.mktemp("cluster"))
    try:
        yield hand
    finally:
        hand.close()


def _two_workers(cluster: HandCluster) -> None:
    while len(cluster.live()) < 2:
        cluster.add_worker()
    cluster.wait_for_workers(2)


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    """LONG's rows, each case run here (as Parquet gives them back)."""
    config = write(tmp_path_factory.mktemp("reference") / "s.toml", LONG)
    spec = load_sweep(config)
    cases = expand_cases(spec)
    found = run_batch([_task(c, spec) for c in cases])
    table = pa.Table.from_pylist(found, schema=row_schema(cases[0])).to_pylist()
    kept = [{k: v for k, v in r.items() if k not in VOLATILE} for r in table]
    return sorted(kept, key=lambda r: r["case_id"])


def _sweep(config: Path, cluster: HandCluster, folder: Path) -> subprocess.Popen:
    return start(
        "--config", str(config), "--out", "out", "--scheduler", cluster.address,
        "--json", cwd=folder,
    )  # fmt: skip


def _wait_for_parts(out: Path, count: int, process: subprocess.Popen) -> int:
    deadline = time.monotonic() + 90
    while (found := len(list((out / "cases").glob("part-*.parquet")))) < count:
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "no chunk written in time"
        time.sleep(0.02)
    return found


def test_a_sweep_runs_on_a_hand_started_cluster_by_its_address(cluster, tmp_path):
    _two_workers(cluster)
    assert cluster.address.startswith("tcp://127.0.0.1:")
    assert cluster.listening() == {"127.0.0.1"}
    config = write(tmp_path / "s.toml", SMALL)
    done = run(
        "--config", str(config), "--out", "out", "--scheduler", cluster.address,
        "--json", cwd=tmp_path,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["scheduler"] == cluster.address and summary["workers"] == 2
    assert summary["stored"] == 4 and summary["failed"] == 0
    assert {r["case_id"] for r in rows(tmp_path / "out")} == {
        c.id for c in expand_cases(load_sweep(config))
    }


@pytest.mark.slow  # about 30 s with the reference rows on a busy machine
def test_a_worker_killed_mid_sweep_and_a_new_one_lose_and_repeat_nothing(
    cluster, reference, tmp_path
):
    _two_workers(cluster)
    config = write(tmp_path / "s.toml", LONG)
    process = _sweep(config, cluster, tmp_path)
    _wait_for_parts(tmp_path / "out", 1, process)
    victim = cluster.live()[0]
    victim.send_signal(signal.SIGKILL)
    victim.wait(timeout=10)
    newcomer = cluster.add_worker()
    out, err = process.communicate(timeout=120)
    assert process.returncode == 0, err
    summary = json.loads(out)
    assert summary["failed"] == 0 and summary["stored"] == 40
    stored = rows(tmp_path / "out")
    ids = [r["case_id"] for r in stored]
    assert len(ids) == len(set(ids)) == 40  # each case once
    assert sorted(stored, key=lambda r: r["case_id"]) == reference
    workers = {r["worker"].rsplit(":", 1)[1] for r in _raw_rows(tmp_path / "out")}
    assert str(newcomer.pid) in workers  # the new worker took cases


def _raw_rows(out: Path) -> list[dict]:
    import pyarrow.parquet as pq

    return pq.read_table(out / "cases").to_pylist()


@pytest.mark.slow  # about 30 s with the reference rows on a busy machine
def test_the_client_killed_mid_sweep_resumes_to_the_same_rows(
    cluster, reference, tmp_path
):
    _two_workers(cluster)
    config = write(tmp_path / "s.toml", LONG)
    process = _sweep(config, cluster, tmp_path)
    _wait_for_parts(tmp_path / "out", 2, process)
    os.kill(process.pid, signal.SIGKILL)  # no handler runs, nothing is closed
    process.communicate(timeout=30)
    partial = rows(tmp_path / "out")
    assert 2 <= len(partial) < 40
    again = run(
        "--config", str(config), "--out", "out", "--scheduler", cluster.address,
        "--json", cwd=tmp_path,
    )  # fmt: skip
    assert again.returncode == 0, again.stderr  # the lock went with the client
    summary = json.loads(again.stdout)
    assert summary["stored_before"] == len(partial)
    assert summary["ran"] == 40 - len(partial) and summary["stored"] == 40
    final = sorted(rows(tmp_path / "out"), key=lambda r: r["case_id"])
    assert final == reference
    assert not list((tmp_path / "out" / "cases").glob(".part-*.tmp"))


@pytest.mark.slow
def test_a_killed_client_takes_its_local_cluster_along(reference, tmp_path):
    """SIGKILL on the command: its LocalCluster's workers exit; a rerun resumes."""
    config = write(tmp_path / "s.toml", LONG)
    args = ("--config", str(config), "--out", "out", "--workers", "2")
    process = start(*args, cwd=tmp_path)
    _wait_for_parts(tmp_path / "out", 2, process)
    family = [process.pid, *(p.pid for p in psutil.Process(process.pid).children())]
    os.kill(process.pid, signal.SIGKILL)
    process.communicate(timeout=30)
    deadline = time.monotonic() + 20
    while alive := [p for p in family if _running(p)]:
        assert time.monotonic() < deadline, f"left running: {alive}"
        time.sleep(0.1)
    partial = len(rows(tmp_path / "out"))
    again = run(*args, "--json", cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert json.loads(again.stdout)["stored_before"] == partial
    assert sorted(rows(tmp_path / "out"), key=lambda r: r["case_id"]) == reference


def _running(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False
