"""The loopback meshcat server: its ports, the Hosts and origins it answers,
its private ZMQ socket, its quiet terminal and what each page is sent (raw
sockets and a raw websocket client, no browser)."""

from __future__ import annotations

import base64
import contextlib
import gc
import io
import os
import socket
import stat
import struct
import tempfile
import threading
import warnings
from pathlib import Path
from urllib.parse import urlsplit

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.views._meshcat import meshcat, umsgpack
from mobile_pointer.views.server import LOOPBACK, PORT_ATTEMPTS, MeshcatServer


def _status(port: int, request: str) -> int:
    """The status code of a raw HTTP request to the server."""
    with socket.create_connection((LOOPBACK, port), timeout=10) as connection:
        connection.sendall(request.encode("latin-1"))
        reply = b""
        while b"\r\n" not in reply:
            chunk = connection.recv(4096)
            if not chunk:
                break
            reply += chunk
    return int(reply.split(b" ", 2)[1])


def _get(port: int, host: str, path: str = "/static/") -> int:
    return _status(port, f"GET {path} HTTP/1.1\r\nHost: {host}\r\n\r\n")


def _upgrade(port: int, host: str, origin: str) -> int:
    key = base64.b64encode(os.urandom(16)).decode()
    return _status(
        port,
        f"GET / HTTP/1.1\r\nHost: {host}\r\nUpgrade: websocket\r\n"
        f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
        f"Sec-WebSocket-Version: 13\r\nOrigin: {origin}\r\n\r\n",
    )


@pytest.fixture(scope="module")
def server():
    with tempfile.TemporaryFile() as stderr, MeshcatServer(7700, stderr=stderr) as s:
        yield s, stderr


def test_only_the_loopback_hosts_are_answered(server):
    running, _ = server
    port = running.port
    assert _get(port, f"127.0.0.1:{port}") == 200
    assert _get(port, f"localhost:{port}") == 200
    for host in ("evil.com", f"evil.com:{port}", "127.0.0.1", f"127.0.0.1:{port + 1}"):
        assert _get(port, host) == 403, host


def test_the_websocket_takes_only_a_loopback_page(server):
    running, _ = server
    port = running.port
    local = f"127.0.0.1:{port}"
    assert _upgrade(port, local, f"http://{local}") == 101
    assert _upgrade(port, local, "http://evil.com") == 403
    # A rebinding page: its own name in both the Host and the Origin.
    assert _upgrade(port, f"evil.com:{port}", f"http://evil.com:{port}") == 403


def test_nothing_a_request_carries_reaches_the_terminal(server):
    running, stderr = server
    port = running.port
    crafted = "/static/%1b%5b31m%1b%5d0;pwned%07x"
    assert _get(port, f"127.0.0.1:{port}", crafted) == 404
    assert _get(port, "evil.com", crafted) == 403
    # Out of the static root: tornado's own warning would quote it, decoded.
    escaping = "/static/..%2f..%2f%1b%5b2J%1b%5b31mroot"
    assert _get(port, f"127.0.0.1:{port}", escaping) in (403, 404)
    stderr.seek(0)
    assert stderr.read() == b""


def test_zmq_commands_come_through_a_private_socket_file(server):
    running, _ = server
    parts = urlsplit(running.zmq_url)
    assert parts.scheme == "ipc"
    folder = Path(parts.path).parent
    assert stat.S_IMODE(folder.stat().st_mode) == 0o700
    assert folder.stat().st_uid == os.getuid()


def test_two_servers_started_together_take_two_ports():
    with MeshcatServer(7800) as first, MeshcatServer(7800) as second:
        assert first.port >= 7800 and second.port >= 7800
        assert first.port != second.port


def test_no_free_port_is_a_clear_error():
    taken = []
    try:
        for port in range(7900, 7900 + PORT_ATTEMPTS):
            listener = socket.socket()
            listener.bind((LOOPBACK, port))
            listener.listen()
            taken.append(listener)
        with pytest.raises(mp.InvalidInputError, match="--port = 7900"):
            MeshcatServer(7900).__enter__()
    finally:
        for listener in taken:
            listener.close()


def test_two_servers_started_at_once_take_two_ports_quietly():
    """Both processes start before either has bound: each gets its own port
    and neither prints anything (no traceback, no "port in use")."""
    with tempfile.TemporaryFile() as one, tempfile.TemporaryFile() as two:
        servers = [MeshcatServer(7820, stderr=one), MeshcatServer(7820, stderr=two)]
        errors: list[BaseException] = []

        def start(server: MeshcatServer) -> None:
            try:
                server.__enter__()
            except BaseException as exc:  # reported below
                errors.append(exc)

        threads = [threading.Thread(target=start, args=(s,)) for s in servers]
        try:
            for thread in threads:
                thread.start()
            for thread in threads:
                thread.join(60)
            assert errors == []
            ports = sorted(s.port for s in servers)
            assert ports[0] >= 7820 and ports[0] != ports[1]
        finally:
            for server in servers:
                server.stop()
        for stderr in (one, two):
            stderr.seek(0)
            assert stderr.read() == b""


class _Page:
    """A raw websocket client of the server, reading only when asked to."""

    def __init__(self, port: int, receive_buffer: int | None = None) -> None:
        self.socket = socket.socket()
        if receive_buffer is not None:
            self.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, receive_buffer)
        self.socket.connect((LOOPBACK, port))
        self.socket.settimeout(30)
        key = base64.b64encode(os.urandom(16)).decode()
        host = f"{LOOPBACK}:{port}"
        self.socket.sendall(
            f"GET / HTTP/1.1\r\nHost: {host}\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
            f"Sec-WebSocket-Version: 13\r\nOrigin: http://{host}\r\n\r\n".encode()
        )
        self.buffer = b""
        while b"\r\n\r\n" not in self.buffer:
            self.buffer += self.socket.recv(4096)
        head, self.buffer = self.buffer.split(b"\r\n\r\n", 1)
        assert head.split(b" ")[1] == b"101", head

    def _take(self, size: int) -> bytes:
        while len(self.buffer) < size:
            chunk = self.socket.recv(65536)
            if not chunk:
                raise EOFError("the server closed the connection")
            self.buffer += chunk
        out, self.buffer = self.buffer[:size], self.buffer[size:]
        return out

    def message(self) -> dict:
        """The next command (a server frame: unmasked, binary, unfragmented)."""
        _, size = self._take(2)
        size &= 0x7F
        if size == 126:
            (size,) = struct.unpack(">H", self._take(2))
        elif size == 127:
            (size,) = struct.unpack(">Q", self._take(8))
        return umsgpack.unpackb(self._take(size))

    def read_until(self, path: str) -> tuple[dict[str, np.ndarray], int]:
        """Read up to the command about ``path``: each path's last transform
        (meshcat's world) and how many commands came."""
        latest, count = {}, 0
        while (message := self.message())["path"] != path:
            count += 1
            if message["type"] == "set_transform":
                latest[message["path"]] = np.reshape(message["matrix"], (4, 4)).T
        return latest, count

    def close(self) -> None:
        self.socket.close()


@pytest.fixture()
def visualizer(server):
    running, _ = server
    # meshcat's window connects twice and drops its first socket unclosed.
    with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        vis = meshcat.Visualizer(zmq_url=running.zmq_url)
        gc.collect()
    yield running, vis
    vis["/meshcat"].delete()
    vis.window.zmq_socket.close(linger=0)


def _send_poses(vis, rounds: int, nodes: int = 4) -> dict[str, np.ndarray]:
    """Move ``nodes`` nodes ``rounds`` times; each node's last pose, from the
    list of everything sent."""
    sent = []
    for k in range(rounds):
        for n in range(nodes):
            pose = np.eye(4)
            pose[:3, 3] = (k, n, 0.1 * k + n)
            pose[:3, :3] = np.linalg.qr(np.arange(9.0).reshape(3, 3) + k + n)[0]
            vis[f"node_{n}"].set_transform(pose)
            sent.append((f"/meshcat/node_{n}", pose))
    return {path: pose for path, pose in sent}


def test_a_stalled_page_ends_with_every_latest_pose(visualizer):
    """A page that stops reading while 6000 poses are sent gets, once it reads
    again, each node's last pose (and not a backlog of every stale one)."""
    running, vis = visualizer
    stalled = _Page(running.port, receive_buffer=4096)
    reading = _Page(running.port)
    vis["ready"].set_property("visible", True)
    reading.read_until("/meshcat/ready")
    latest = _send_poses(vis, 1500)
    vis["done"].set_property("visible", True)  # after every pose
    for page in (reading, stalled):
        got, count = page.read_until("/meshcat/done")
        assert got.keys() == latest.keys()
        for path, pose in latest.items():
            np.testing.assert_allclose(got[path], pose, atol=1e-12, err_msg=path)
    assert count < 6000 / 2  # the stalled page skipped stale poses
    for page in (reading, stalled):
        page.close()


def test_a_page_that_connects_later_gets_the_latest_poses(visualizer):
    running, vis = visualizer
    latest = _send_poses(vis, 50)
    late = _Page(running.port)
    vis["done"].set_property("visible", True)
    got, _ = late.read_until("/meshcat/done")
    late.close()
    assert got.keys() == latest.keys()
    for path, pose in latest.items():
        np.testing.assert_allclose(got[path], pose, atol=1e-12, err_msg=path)


def test_a_closed_page_holds_up_no_other(visualizer):
    running, vis = visualizer
    gone, page = _Page(running.port), _Page(running.port)
    gone.socket.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
    gone.close()  # a reset, as from a killed browser
    latest = _send_poses(vis, 200)
    vis["done"].set_property("visible", True)
    got, _ = page.read_until("/meshcat/done")
    page.close()
    for path, pose in latest.items():
        np.testing.assert_allclose(got[path], pose, atol=1e-12, err_msg=path)
