"""Live view: the run played in a browser, from a server on 127.0.0.1 only.

``mobile-pointer view`` simulates the scenario, starts
:class:`~mobile_pointer.views.server.MeshcatServer`, draws the scene, prints
the URL and plays the run in real time (the page replays it to every browser
that connects). Enter replays it; Ctrl-C (or SIGTERM) stops the server and
exits, leaving no process behind.
"""

from __future__ import annotations

import contextlib
import io
import logging
import signal
import sys
from collections.abc import Sequence
from typing import TextIO

from ..robot import Robot
from ..simulation import Run
from ._meshcat import meshcat
from .recording import draw_run
from .server import MeshcatServer

__all__ = ["live_view"]

LOG = logging.getLogger(__name__)


def _connect(zmq_url: str) -> meshcat.Visualizer:
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
        return meshcat.Visualizer(zmq_url=zmq_url)


def live_view(
    robot: Robot,
    target: Sequence[float],
    run: Run,
    frame_rate: float,
    port: int | None = None,
    stdin: TextIO = sys.stdin,
    stdout: TextIO = sys.stdout,
) -> int:
    """Serve ``run`` until interrupted.

    Args:
        robot: The robot.
        target: Target position [m].
        run: The simulated run to play.
        frame_rate: Frames per second of the playback.
        port: Preferred web port; the next free one if it is taken.
        stdin: Where "replay" requests (a line) come from.
        stdout: Where the URL and "replaying" are printed.

    Returns:
        0 once interrupted by Ctrl-C or SIGTERM.
    """
    # Ctrl-C and SIGTERM both end the view (SIGINT explicitly: a background
    # job may inherit it ignored).
    previous = {
        sig: signal.signal(sig, _raise_interrupt)
        for sig in (signal.SIGINT, signal.SIGTERM)
    }
    try:
        with MeshcatServer(port) as server:
            vis = _connect(server.zmq_url)
            try:
                animation = draw_run(vis, robot, target, run, frame_rate)
                vis.set_animation(animation, play=True, repetitions=1)
                print(f"open {server.web_url} in a browser", file=stdout, flush=True)
                print("Enter: replay, Ctrl-C: quit", file=stdout, flush=True)
                while True:
                    if not stdin.readline():  # no terminal: wait for a signal
                        signal.pause()
                    print("replaying", file=stdout, flush=True)
                    vis.set_animation(animation, play=True, repetitions=1)
            finally:
                vis.window.zmq_socket.close(linger=0)
    except KeyboardInterrupt:
        LOG.info("stopped")
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0


def _raise_interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt
