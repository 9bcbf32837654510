"""A meshcat server for this user's browser only, and its process control.

meshcat 0.3.2's web server listens on every interface and answers any Host;
its ZMQ port takes commands (``url``, ``delete``) from any local client. This
server binds the web port to 127.0.0.1 (trying successive ports until a bind
succeeds: two views started together never share one), answers only the
Hosts ``127.0.0.1:PORT`` and ``localhost:PORT`` (403 otherwise: a page on a
rebinding domain cannot read the scene), accepts a websocket only from a
page of those origins, and takes its ZMQ commands on a socket file in a
folder only this user can open (``ipc://``), not on a TCP port. Nothing a
request carries is printed. Each page has its own queue
(:class:`~._meshcat.Outbox`): one that stalls gets each node's latest pose
when it reads again, and none holds up another. :class:`MeshcatServer`
runs it (``python -m mobile_pointer.views.server``) for a ``with`` block; it
stops on SIGTERM, SIGINT or its parent's death.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import logging
import os
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import IO, Any
from urllib.parse import urlsplit

__all__ = ["FIRST_PORT", "LOOPBACK", "MeshcatServer", "allowed_hosts"]

LOOPBACK = "127.0.0.1"
#: Where the web port search starts by default (meshcat's own default).
FIRST_PORT = 7000
#: Ports tried after the first before giving up.
PORT_ATTEMPTS = 100
#: SO_SNDBUF of a page's connection [bytes] (the kernel doubles it).
SEND_BUFFER = 128 * 1024
LOG = logging.getLogger(__name__)


def allowed_hosts(port: int) -> frozenset[str]:
    """The Host headers (and origins' host:port) the server answers."""
    return frozenset({f"{LOOPBACK}:{port}", f"localhost:{port}"})


def _serve(first_port: int, parent: int | None) -> int:  # pragma: no cover
    import tornado.httpserver
    import tornado.ioloop
    import tornado.web
    import tornado.websocket

    from ._meshcat import Outbox, scene_commands, zmqserver

    for name in ("tornado", "tornado.access", "tornado.application", "tornado.general"):
        logger = logging.getLogger(name)
        logger.handlers[:] = [logging.NullHandler()]
        logger.propagate = False

    def guard(handler: tornado.web.RequestHandler) -> None:
        if handler.request.host not in handler.application.settings["hosts"]:
            raise tornado.web.HTTPError(403)

    class GuardedStatic(zmqserver.StaticFileHandlerNoCache):
        """meshcat's page, for the loopback Hosts only."""

        def prepare(self) -> None:
            guard(self)

    class GuardedSocket(zmqserver.WebSocketHandler):
        """meshcat's websocket: loopback Host and origin, no prints."""

        def prepare(self) -> None:
            guard(self)

        def check_origin(self, origin: str) -> bool:
            parts = urlsplit(origin)
            hosts = self.application.settings["hosts"]
            return parts.scheme == "http" and parts.netloc in hosts

        def open(self) -> None:
            self.outbox, self.sending = Outbox(), False
            # A stalled page's stale poses coalesce in its outbox, not in
            # a kernel buffer of up to tcp_wmem's 4 MiB.
            stream = self.ws_connection.stream
            stream.socket.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, SEND_BUFFER)
            self.bridge.websocket_pool.add(self)
            self.bridge.send_scene(self)

        def post(self, command: str, path: tuple[str, ...], data: bytes) -> None:
            """Queue a command; start sending unless already sending."""
            self.outbox.put(command, path, data)
            if not self.sending:
                self.sending = True
                tornado.ioloop.IOLoop.current().add_callback(self.send_queued)

        async def send_queued(self) -> None:
            """Send the queue, each message once the previous one is written."""
            try:
                while (data := self.outbox.pop()) is not None:
                    await self.write_message(data, binary=True)
            except tornado.websocket.WebSocketClosedError:
                self.outbox.clear()
            finally:
                self.sending = False

        def on_close(self) -> None:
            self.bridge.websocket_pool.discard(self)
            self.outbox.clear()

    class LoopbackApplication(tornado.web.Application):
        def listen(self, port: int, address: str | None = None, **kwargs: Any) -> Any:
            """Listen on 127.0.0.1 only; OSError if taken (meshcat tries the next).

            SO_REUSEADDR: a port left in TIME-WAIT by a page still open when
            its server stopped can be listened on again.
            """
            if port >= first_port + PORT_ATTEMPTS or port > 65535:
                raise RuntimeError(
                    f"no free port in {first_port}..{first_port + PORT_ATTEMPTS - 1}"
                )
            listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            try:
                listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
                listener.setblocking(False)
                listener.bind((LOOPBACK, port))
                listener.listen(128)
            except OSError:
                listener.close()
                raise
            server = tornado.httpserver.HTTPServer(self, **kwargs)
            server.add_sockets([listener])
            return server

    class LoopbackBridge(zmqserver.ZMQWebSocketBridge):
        def make_app(self) -> LoopbackApplication:
            return LoopbackApplication(
                [
                    (
                        r"/static/(.*)",
                        GuardedStatic,
                        {
                            "path": zmqserver.VIEWER_ROOT,
                            "default_filename": zmqserver.VIEWER_HTML,
                        },
                    ),
                    (r"/", GuardedSocket, {"bridge": self}),
                ],
                hosts=frozenset(),  # set once the port is known
                # No access log ("404 GET /favicon.ico ..."), never decoded.
                log_function=lambda handler: LOG.debug(
                    "%d %r", handler.get_status(), handler.request.uri
                ),
            )

        def forward_to_websockets(self, frames: list[bytes]) -> None:
            command, path, data = frames
            parts = tuple(part for part in path.decode("utf-8").split("/") if part)
            for websocket in list(self.websocket_pool):
                websocket.post(command.decode("utf-8"), parts, data)

        def send_scene(self, websocket: GuardedSocket) -> None:
            for command, path, data in scene_commands(self.tree):
                websocket.post(command, path, data)

    private = Path(tempfile.mkdtemp(prefix="mobile-pointer-view-"))  # mode 0700
    zmqserver.DEFAULT_FILESERVER_PORT = first_port
    try:
        with contextlib.redirect_stderr(io.StringIO()):  # "Port 7000 in use ..."
            bridge = LoopbackBridge(host=LOOPBACK, zmq_url=f"ipc://{private}/zmq")
    except RuntimeError as exc:
        print(f"error={exc}", flush=True)
        shutil.rmtree(private, ignore_errors=True)
        return 2
    bridge.app.settings["hosts"] = allowed_hosts(bridge.fileserver_port)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    loop = bridge.ioloop.asyncio_loop
    for sig in (signal.SIGTERM, signal.SIGINT):
        loop.add_signal_handler(sig, bridge.ioloop.stop)
    if parent is not None:  # stop if the process that started us is gone

        def orphaned() -> None:
            if os.getppid() != parent:
                bridge.ioloop.stop()

        tornado.ioloop.PeriodicCallback(orphaned, 500).start()
    try:
        bridge.run()
    finally:
        bridge.zmq_stream.close()
        bridge.zmq_socket.close(linger=0)
        bridge.context.term()
        shutil.rmtree(private, ignore_errors=True)
    return 0


class MeshcatServer:
    """Run the loopback meshcat server for the duration of a ``with`` block.

    Args:
        web_port: Where the web port search starts (the first free one from
            it is taken; a warning says when it is not this one).
        timeout: Seconds to wait for the server to report its URLs.
        stderr: Where the server's own error output goes (None: ours).

    Attributes:
        zmq_url: Where a ``meshcat.Visualizer`` connects (a private socket).
        web_url: What a browser opens.
        port: The web port.

    Raises:
        InvalidInputError: If no port from ``web_port`` on is free.
    """

    def __init__(
        self,
        web_port: int | None = None,
        timeout: float = 30.0,
        stderr: int | IO[Any] | None = None,
    ) -> None:
        self.web_port = FIRST_PORT if web_port is None else web_port
        self.timeout = timeout
        self.stderr = stderr
        self.process: subprocess.Popen[bytes] | None = None
        self.zmq_url = ""
        self.web_url = ""
        self.port = 0

    def __enter__(self) -> MeshcatServer:
        command = [
            sys.executable,
            "-u",
            "-m",
            "mobile_pointer.views.server",
            "--parent",
            str(os.getpid()),
            "--web-port",
            str(self.web_port),
        ]
        self.process = subprocess.Popen(
            command,
            stdout=subprocess.PIPE,
            stderr=self.stderr,
            bufsize=0,
            start_new_session=True,
        )
        assert self.process.stdout is not None  # stdout=PIPE
        try:
            urls = self._read_urls(self.process.stdout.fileno())
        except BaseException:
            self.stop()
            raise
        self.zmq_url, self.web_url = urls["zmq_url"], urls["web_url"]
        self.port = int(urlsplit(self.web_url).port or 0)
        if self.port != self.web_port:
            LOG.warning("port %d is in use; serving on %d", self.web_port, self.port)
        return self

    def _read_urls(self, fd: int) -> dict[str, str]:
        from ..errors import InvalidInputError

        deadline = time.monotonic() + self.timeout
        buffer, urls = b"", dict[str, str]()
        while len(urls) < 2:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([fd], [], [], remaining)[0]:
                raise TimeoutError(f"meshcat server did not start in {self.timeout} s")
            chunk = os.read(fd, 4096)
            if not chunk:
                code = self.process.wait() if self.process else None
                raise RuntimeError(f"meshcat server exited with code {code}")
            buffer += chunk
            *lines, buffer = buffer.split(b"\n")
            for line in lines:
                key, _, value = line.decode().strip().partition("=")
                if key == "error":
                    raise InvalidInputError(
                        "--port",
                        self.web_port,
                        f"a port with a free one up to {PORT_ATTEMPTS - 1} above it "
                        f"on {LOOPBACK}",
                        value,
                    )
                if key in ("zmq_url", "web_url"):
                    urls[key] = value
        return urls

    def __exit__(self, *exc_info: object) -> None:
        self.stop()

    def stop(self, timeout: float = 5.0) -> None:
        """Stop the server's process group; escalate to SIGKILL if needed."""
        process = self.process
        if process is None:
            return
        if process.poll() is None:
            try:
                os.killpg(process.pid, signal.SIGTERM)
                process.wait(timeout)
            except ProcessLookupError:
                pass
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
        if process.stdout is not None:
            process.stdout.close()
        self.process = None


if __name__ == "__main__":  # pragma: no cover
    parser = argparse.ArgumentParser(description="meshcat server on 127.0.0.1 only")
    parser.add_argument("--web-port", type=int, default=FIRST_PORT)
    parser.add_argument("--parent", type=int, help="exit when no longer our parent")
    arguments = parser.parse_args()
    sys.exit(_serve(arguments.web_port, arguments.parent))
