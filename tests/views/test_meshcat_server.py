"""The loopback meshcat server: its ports, the Hosts and origins it answers,
its private ZMQ socket and its quiet terminal (raw sockets, no browser)."""

from __future__ import annotations

import base64
import os
import socket
import stat
import tempfile
from pathlib import Path
from urllib.parse import urlsplit

import pytest

import mobile_pointer as mp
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
