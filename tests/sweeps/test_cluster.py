"""Sweeps on LocalClusters: loopback only, nothing left, kills and Ctrl-C.

A hand-started cluster of separate processes: ``test_cluster_processes.py``.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import psutil
import pytest

from tests.support.sweeps import LONG, rows, run, start, write

SMALL = """
batch = 1
[base.simulation]
duration = 1.0
[[axis]]
key = "arm.initial_position"
values = [[0.0, 0.0], [1.0, 0.2], [-1.0, 0.4], [2.0, -0.3], [0.5, 0.1], [-2.5, 0.0]]
"""


def _listening(pids: set[int]) -> set[tuple[str, int]]:
    found = set()
    for pid in pids:
        try:
            for conn in psutil.Process(pid).net_connections(kind="inet"):
                if conn.status == psutil.CONN_LISTEN:
                    found.add((conn.laddr.ip, conn.laddr.port))
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            pass
    return found


def _wait_for_parts(out: Path, count: int, process: subprocess.Popen) -> None:
    deadline = time.monotonic() + 90
    while len(list((out / "cases").glob("part-*.parquet"))) < count:
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "no chunk written in time"
        time.sleep(0.05)


def _start_two_workers(folder: Path, config: Path) -> subprocess.Popen:
    """``sweep --config CONFIG --out out --workers 2 --json`` in ``folder``."""
    return start(
        "--config", str(config), "--out", "out", "--workers", "2", "--json", cwd=folder
    )


def test_default_cluster_is_on_loopback_and_leaves_nothing(tmp_path: Path) -> None:
    config = write(tmp_path / "s.toml", SMALL)
    process = _start_two_workers(tmp_path, config)
    pids: set[int] = set()
    sockets: set[tuple[str, int]] = set()
    while process.poll() is None:
        try:
            family = psutil.Process(process.pid)
            pids |= {process.pid, *(c.pid for c in family.children(recursive=True))}
        except psutil.NoSuchProcess:
            break
        sockets |= _listening(pids)
        time.sleep(0.05)
    out, err = process.communicate(timeout=60)
    assert process.returncode == 0, err
    summary = json.loads(out)  # stdout holds the summary only
    assert summary["cases"] == summary["ran"] == summary["stored"] == 6
    assert summary["workers"] == 2 and summary["failed"] == 0
    # scheduler, 2 nannies, 2 workers, the dashboard: each listens, all on loopback
    assert len(sockets) >= 6
    assert {ip for ip, _ in sockets} == {"127.0.0.1"}, sockets
    assert summary["dashboard"].startswith("http://127.0.0.1:")
    assert len(pids) >= 3  # the command and its two workers at least
    time.sleep(0.5)
    assert not [
        p
        for p in pids
        if psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE
    ]
    busy = {
        (c.laddr.ip, c.laddr.port)
        for c in psutil.net_connections("inet")
        if c.status == psutil.CONN_LISTEN
    }
    assert not sockets & busy
    # the same command again finds every case stored and runs none
    again = run("--config", str(config), "--out", "out", "--json", cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert json.loads(again.stdout)["ran"] == 0
    assert len(rows(tmp_path / "out")) == 6


def _uninterrupted(tmp_path: Path, config: Path) -> list[dict]:
    done = run(
        "--config", str(config), "--out", "reference", "--workers", "2", cwd=tmp_path
    )
    assert done.returncode == 0, done.stderr
    return sorted(rows(tmp_path / "reference"), key=lambda r: r["case_id"])


@pytest.mark.slow
def test_ctrl_c_keeps_the_rows_done_and_the_same_command_resumes(
    tmp_path: Path,
) -> None:
    config = write(tmp_path / "s.toml", LONG)
    args = ("--config", str(config), "--out", "out", "--workers", "2")
    process = start(*args, cwd=tmp_path)
    _wait_for_parts(tmp_path / "out", 2, process)
    os.killpg(process.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    partial = rows(tmp_path / "out")
    assert 2 <= len(partial) < 40
    resumed = run(*args, "--json", cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads(resumed.stdout)
    assert summary["stored_before"] == len(partial) and summary["cases"] == 40
    final = sorted(rows(tmp_path / "out"), key=lambda r: r["case_id"])
    assert final == _uninterrupted(tmp_path, config)


@pytest.mark.slow
def test_a_killed_worker_loses_no_case_and_duplicates_none(tmp_path: Path) -> None:
    config = write(tmp_path / "s.toml", LONG)
    process = _start_two_workers(tmp_path, config)
    _wait_for_parts(tmp_path / "out", 1, process)
    workers = [
        p
        for p in psutil.Process(process.pid).children(recursive=True)
        if "spawn_main" in " ".join(p.cmdline())
    ]
    assert workers
    workers[0].kill()
    out, err = process.communicate(timeout=120)
    assert process.returncode == 0, err
    assert json.loads(out)["failed"] == 0
    stored = rows(tmp_path / "out")
    ids = [r["case_id"] for r in stored]
    assert len(ids) == len(set(ids)) == 40
    assert sorted(stored, key=lambda r: r["case_id"]) == _uninterrupted(
        tmp_path, config
    )
