"""The cluster a sweep asks for is checked in seconds, before anything starts:
its size, the scheduler's address, the peer's answer, its frames."""

from __future__ import annotations

import asyncio
import socket
import struct
import threading
import time
from pathlib import Path

import pytest

import mobile_pointer as mp
from mobile_pointer.cli import main
from mobile_pointer.sweeps import cluster, load_sweep
from mobile_pointer.sweeps.spec import MAX_CASES
from tests.support.sweeps import write

SMALL = """
[base.simulation]
duration = 1.0
[[axis]]
key = "arm.initial_position"
values = [[0.0, 0.0], [1.0, 0.2]]
"""


def _sweep(capsys, tmp_path: Path, *options: str) -> tuple[int, str, float]:
    config = write(tmp_path / "s.toml", SMALL)
    start = time.monotonic()
    code = main(
        ["sweep", "--config", str(config), "--out", str(tmp_path / "o"), *options]
    )
    elapsed = time.monotonic() - start
    return code, capsys.readouterr().err, elapsed


def test_a_million_samples_are_refused_before_any_expansion(tmp_path):
    text = SMALL.replace(
        "values = [[0.0, 0.0], [1.0, 0.2]]", "uniform = [[0, 0], [1, 1]]"
    )
    start = time.monotonic()
    with pytest.raises(mp.SweepFileError) as info:
        load_sweep(write(tmp_path / "s.toml", "samples = 1000000\n" + text))
    assert time.monotonic() - start < 5.0
    assert info.value.name == "samples"
    assert f"[1, {MAX_CASES}]" in str(info.value)


def test_workers_beyond_the_machine_are_refused_naming_why(capsys, tmp_path):
    most, reason = cluster.max_workers()
    code, err, elapsed = _sweep(capsys, tmp_path, "--workers", str(most + 1))
    assert code == 2 and elapsed < 5.0
    assert f"--workers = {most + 1} is invalid" in err and reason in err
    assert not (tmp_path / "o").exists()  # nothing created


@pytest.mark.parametrize(
    ("address", "why"),
    [
        ("not-an-address", "not tcp://HOST:PORT"),
        ("tcp://127.0.0.1", "not tcp://HOST:PORT"),
        ("http://127.0.0.1:8786", "not tcp://HOST:PORT"),
        ("tcp://127.0.0.1:1", "no Dask scheduler answers"),
    ],
)
def test_a_bad_scheduler_is_refused_in_seconds(capsys, tmp_path, address, why):
    code, err, elapsed = _sweep(capsys, tmp_path, "--scheduler", address)
    assert code == 2 and elapsed < 5.0, err
    assert "--scheduler" in err and why in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


class _Peer:
    """A TCP server on loopback that says ``greeting`` and then holds on."""

    def __init__(self, greeting: bytes) -> None:
        self.listener = socket.socket()
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen()
        self.address = f"tcp://127.0.0.1:{self.listener.getsockname()[1]}"
        self.greeting = greeting
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self) -> None:
        try:
            connection, _ = self.listener.accept()
        except OSError:
            return
        with connection:
            connection.sendall(self.greeting)
            time.sleep(3.0)

    def close(self) -> None:
        self.listener.close()


@pytest.mark.parametrize(
    "greeting",
    [
        b"",  # an endpoint that never speaks
        struct.pack("<Q", 3 << 60),  # a 3 EiB frame announced
        b"HTTP/1.1 400 Bad Request\r\n\r\n",  # another protocol
        struct.pack("<Q", 64) + b"\0" * 64,  # a small message, not Dask's
    ],
)
def test_a_peer_that_is_no_dask_scheduler_is_refused(
    capsys, tmp_path, monkeypatch, greeting
):
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 0.5)
    peer = _Peer(greeting)
    try:
        code, err, elapsed = _sweep(capsys, tmp_path, "--scheduler", peer.address)
    finally:
        peer.close()
    assert code == 2 and elapsed < 5.0, err
    assert "--scheduler" in err and "Traceback" not in err


def test_a_frame_longer_than_the_bound_is_never_allocated():
    cluster._bound_frames()
    from distributed.comm import tcp

    with pytest.raises(OSError, match="frame of"):
        asyncio.run(tcp.read_bytes_rw(None, 3 << 60))
    assert tcp.read_bytes_rw.bounded
