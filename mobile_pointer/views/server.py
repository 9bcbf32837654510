"""A meshcat server on 127.0.0.1 only, and its process control.

meshcat 0.3.2's web server listens on every interface; ``LoopbackBridge``
binds it to 127.0.0.1 (with SO_REUSEADDR, so a restarted server gets its
port back) and keeps meshcat's and tornado's logs off the terminal. Run as
``python -m mobile_pointer.views.server [--web-port P]``: it prints
``zmq_url=...`` and ``web_url=...`` and stops on SIGTERM or SIGINT.
:class:`MeshcatServer` runs it for a ``with`` block (SIGTERM, then SIGKILL);
the server also stops within 0.5 s if its parent dies.
"""

from __future__ import annotations

import argparse
import logging
import os
import select
import signal
import socket
import subprocess
import sys
import time
from typing import Any

from ..errors import InvalidInputError

__all__ = ["LOOPBACK", "MeshcatServer", "free_port"]

LOOPBACK = "127.0.0.1"
LOG = logging.getLogger(__name__)


def free_port(start: int, attempts: int = 100) -> int:
    """First port >= start that is free on 127.0.0.1.

    Raises:
        InvalidInputError: If none of ``attempts`` consecutive ports (nor any
            up to 65535) is free.
    """
    last = min(start + attempts - 1, 65535)
    for port in range(start, last + 1):
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
            # As the server's own listening socket: a port whose last
            # connections are only in TIME-WAIT (a page was loaded from the
            # previous server) is free to listen on again.
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                probe.bind((LOOPBACK, port))
            except OSError:
                continue
            return port
    raise InvalidInputError(
        "--port",
        start,
        f"a port with a free one in {start}..{last} on {LOOPBACK}",
        "all are in use",
    )


def _serve(web_port: int | None, parent: int | None) -> int:  # pragma: no cover
    import tornado.httpserver
    import tornado.ioloop
    import tornado.web

    from ._meshcat import zmqserver

    class QuietHandler(zmqserver.WebSocketHandler):
        """meshcat's handler without its ``opened: <object at 0x...>`` prints."""

        def open(self) -> None:
            self.bridge.websocket_pool.add(self)
            self.bridge.send_scene(self)

        def on_close(self) -> None:
            self.bridge.websocket_pool.discard(self)

    class LoopbackApplication(tornado.web.Application):
        def listen(self, port: int, address: str | None = None, **kwargs: Any) -> Any:
            """Listen on 127.0.0.1 only, with SO_REUSEADDR.

            Without SO_REUSEADDR a port whose previous server was stopped
            with a page open (its side of the connection in TIME-WAIT for a
            minute) could not be listened on again.
            """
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
                        zmqserver.StaticFileHandlerNoCache,
                        {
                            "path": zmqserver.VIEWER_ROOT,
                            "default_filename": zmqserver.VIEWER_HTML,
                        },
                    ),
                    (r"/", QuietHandler, {"bridge": self}),
                ],
                # No access log ("404 GET /favicon.ico ..."): debug only.
                log_function=lambda handler: LOG.debug(
                    "%d %s", handler.get_status(), handler._request_summary()
                ),
            )

    bridge = LoopbackBridge(host=LOOPBACK, port=web_port)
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
    bridge.run()
    bridge.zmq_stream.close()
    bridge.zmq_socket.close(linger=0)
    bridge.context.term()
    return 0


class MeshcatServer:
    """Run the loopback meshcat server for the duration of a ``with`` block.

    Args:
        web_port: Preferred web port; if it is in use the next free one is
            taken (a warning says so). None: meshcat's own search from 7000.
        timeout: Seconds to wait for the server to report its URLs.

    Attributes:
        zmq_url: Where a ``meshcat.Visualizer`` connects.
        web_url: What a browser opens.
    """

    def __init__(self, web_port: int | None = None, timeout: float = 30.0) -> None:
        self.web_port = web_port
        self.timeout = timeout
        self.process: subprocess.Popen | None = None
        self.zmq_url = ""
        self.web_url = ""

    def __enter__(self) -> MeshcatServer:
        command = [
            sys.executable,
            "-u",
            "-m",
            "mobile_pointer.views.server",
            "--parent",
            str(os.getpid()),
        ]
        if self.web_port is not None:
            port = free_port(self.web_port)
            if port != self.web_port:
                LOG.warning("port %d is in use; serving on %d", self.web_port, port)
            command += ["--web-port", str(port)]
        self.process = subprocess.Popen(
            command, stdout=subprocess.PIPE, bufsize=0, start_new_session=True
        )
        assert self.process.stdout is not None  # stdout=PIPE
        try:
            urls = self._read_urls(self.process.stdout.fileno())
        except BaseException:
            self.stop()
            raise
        self.zmq_url, self.web_url = urls["zmq_url"], urls["web_url"]
        return self

    def _read_urls(self, fd: int) -> dict[str, str]:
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
    parser.add_argument("--web-port", type=int, default=None)
    parser.add_argument(
        "--parent",
        type=int,
        default=None,
        help="exit when this process is no longer our parent",
    )
    arguments = parser.parse_args()
    sys.exit(_serve(arguments.web_port, arguments.parent))
