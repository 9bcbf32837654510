"""The meshcat recording and the live view, in a real headless Chromium.

Debian's chromium, driven by Playwright (never a downloaded browser). These
tests run wherever the browser exists and fail where it does not, unless
MOBILE_POINTER_ALLOW_SKIP=1 lets them skip.
"""

from __future__ import annotations

import io
import queue
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from support.browser import chromium, require_chromium

import mobile_pointer as mp
from mobile_pointer.robot import default_urdf_path
from mobile_pointer.robot.spec import example_robot_data_share
from mobile_pointer.scenario import resolve_scenario
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.views.scene import LINK_JOINTS, ROOT

pytestmark = pytest.mark.browser
require_chromium()

MC = f"/meshcat/{ROOT}"
FRAME_RATE = 25.0


@pytest.fixture(scope="module")
def recording(robot, tmp_path_factory):
    """The default 10-s run of the paper's scenario, recorded."""
    from mobile_pointer.views import write_recording

    scenario = resolve_scenario({})
    run = PointingSimulation(robot, scenario).run("optimal")
    path = tmp_path_factory.mktemp("page") / "animation.html"
    write_recording(path, robot, scenario.target.position, run, FRAME_RATE)
    return path, run, scenario


@pytest.fixture(scope="module")
def browser():
    with chromium() as running:
        yield running


@pytest.fixture(scope="module")
def page(browser, recording):
    path, _, _ = recording
    with browser.open_page(path.as_uri()) as loaded:
        loaded.wait_for([f"{MC}/robot/arm/barrel/<object>", f"{MC}/path/<object>"])
        yield loaded


def test_recording_is_small_and_self_contained(recording):
    path, _, _ = recording
    text = path.read_text()
    assert path.stat().st_size <= 3 * 1024 * 1024
    # The only address in the page is the XHTML namespace, used by three.js.
    assert set(re.findall(r"(?:https?|wss?)://[A-Za-z0-9.-]+", text)) == {
        "http://www.w3.org"
    }


def test_page_loads_without_errors_or_network(page):
    assert page.errors == []
    assert page.requests[0].startswith("file://")  # the recorder saw the load
    assert all(u.startswith(("file://", "data:")) for u in page.requests), page.requests


_GEOMETRY = {
    "box": "BoxGeometry",
    "cylinder": "CylinderGeometry",
    "sphere": "SphereGeometry",
}


def _urdf_visual_nodes() -> dict[str, str]:
    """Scene node -> three.js geometry of every URDF visual, read from the
    URDF text: a link's visuals go under the nearest link above it that is
    not fixed to its parent, named ``<link>_<visual>`` if the link is not
    that one; visuals of the root link under ``world``."""
    root = ET.parse(default_urdf_path()).getroot()
    joint_to = {j.find("child").get("link"): j for j in root.iter("joint")}
    out = {}
    for link in root.iter("link"):
        name = holder = link.get("name")
        while holder in joint_to and joint_to[holder].get("type") == "fixed":
            holder = joint_to[holder].find("parent").get("link")
        for k, visual in enumerate(link.findall("visual")):
            label = visual.get("name") or f"visual_{k}"
            if holder not in joint_to:
                node = f"{MC}/world/{label}"
            else:
                node = f"{MC}/robot/{holder}/" + (
                    label if holder == name else f"{name}_{label}"
                )
            shape = next(iter(visual.find("geometry")))
            out[node] = _GEOMETRY[shape.tag]
    return out


def test_scene_holds_the_urdf_visuals_target_and_rays(page):
    expected = _urdf_visual_nodes()
    assert len(expected) == 9  # body, 2 wheels, 2 casters, turret, yoke, barrel, lens
    paths = set(page.scene_paths())
    for node, geometry in expected.items():
        assert f"{node}/<object>" in paths, node
        drawn = page.page.evaluate(
            "(p) => window.__mpNode(p).object.geometry.type", f"{node}/<object>"
        )
        assert drawn == geometry, node
    for node in ("target", "robot/arm/ray", "to_target/line", "path"):
        assert f"{MC}/{node}/<object>" in paths, node


def test_time_slider_scrubs_before_play_to_the_simulated_poses(page, robot, recording):
    """Move the Animations time slider, Play never pressed: the link poses in
    the browser are yourdfpy's forward kinematics of the run."""
    _, run, _ = recording
    assert page.page.evaluate("() => viewer.animator.playing") is False
    nodes = [f"{MC}/robot/{link}" for link in LINK_JOINTS] + [MC]
    names = ("platform_x", "platform_y", "platform_heading", "pan", "tilt")
    for frame in (60, 3, 13, 0, 150, 249):
        t = frame / FRAME_RATE
        assert page.scrub(t) == pytest.approx(t, abs=1e-9)
        poses = page.poses(nodes)
        root = np.linalg.inv(poses[MC])
        robot.urdf.update_cfg(dict(zip(names, run.configuration(t), strict=True)))
        for link in LINK_JOINTS:
            expected = robot.urdf.get_transform(link, "world")
            got = root @ poses[f"{MC}/robot/{link}"]
            # three.js keeps keyframes in float32: ~4e-7 here.
            np.testing.assert_allclose(got, expected, atol=1e-5, err_msg=f"{link} {t}")
    assert page.page.evaluate("() => viewer.animator.playing") is False


def _png(data: bytes) -> np.ndarray:
    import matplotlib.image

    return matplotlib.image.imread(io.BytesIO(data), format="png")[..., :3] * 255


def _channels(image: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r, g, b = (image[..., k].astype(int) for k in range(3))
    return r, g, b


def _orange(image: np.ndarray) -> np.ndarray:
    r, g, b = _channels(image)
    return (r > 140) & (g > 40) & (g < 150) & (b < 70) & (r - g > 70)


def _magenta(image: np.ndarray) -> np.ndarray:
    r, g, b = _channels(image)
    return (r > 110) & (b > 110) & (g < 90) & (abs(r - b) < 60)


def _pixel(page, node: str, shape: tuple[int, ...]) -> tuple[float, float]:
    x, y, *_ = page.project(node)
    height, width = shape[:2]
    return (x + 1) / 2 * width, (1 - y) / 2 * height


def test_screenshot_shows_the_target_where_the_camera_projects_it(page):
    """The target (141 m away) is in front of the camera, inside its far
    plane and on screen, and its colour is at the projected pixel; gone when
    the target is hidden."""
    page.scrub(5.0)
    x, y, depth, near, far = page.project(f"{MC}/target")
    assert abs(x) < 0.9 and abs(y) < 0.9, (x, y)
    assert near < depth < far, (near, depth, far)
    image = _png(page.screenshot())
    column, row = _pixel(page, f"{MC}/target", image.shape)
    c, r = round(column), round(row)
    window = _magenta(image[r - 2 : r + 3, c - 2 : c + 3])
    assert window.sum() >= 9, window  # a 1-m sphere at 141 m: ~6 px across
    assert _magenta(image).sum() < 400  # and nothing else is magenta
    page.set_visible(f"{MC}/target", False)
    hidden = _png(page.screenshot())
    page.set_visible(f"{MC}/target", True)
    assert _magenta(hidden[r - 2 : r + 3, c - 2 : c + 3]).sum() == 0


def test_screenshot_shows_the_arm_where_the_simulation_puts_it(page):
    """Orange (arm) pixels, centred where the camera projects the arm, and
    gone when the robot is hidden."""
    page.scrub(5.0)
    image = _png(page.screenshot())
    mask = _orange(image)
    assert mask.sum() > 30
    column, row = _pixel(page, f"{MC}/robot/arm/barrel", image.shape)
    rows, columns = np.nonzero(mask)
    assert abs(columns.mean() - column) < 40 and abs(rows.mean() - row) < 40
    page.set_visible(f"{MC}/robot", False)
    hidden = _orange(_png(page.screenshot()))
    page.set_visible(f"{MC}/robot", True)
    assert hidden.sum() < 0.1 * mask.sum()


# --- live view ---------------------------------------------------------------

_RAW_LOGS = ("opened:", "closed:", "WebSocketHandler", "object at 0x", "GET /")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _port_of(url: str) -> int:
    return int(url.split(":")[2].split("/")[0])


class _View:
    """``mobile-pointer view`` in a subprocess; its output read by threads,
    so every wait has a deadline whatever the process prints (or not)."""

    def __init__(self, tmp_path, port: int, scenario: str = "") -> None:
        config = tmp_path / "short.toml"
        config.write_text(
            f"{scenario}[simulation]\nduration = 2.0\ngains = 'optimal'\n"
        )
        self.process = subprocess.Popen(
            [
                *(sys.executable, "-m", "mobile_pointer", "view"),
                *("--config", str(config), "--port", str(port)),
            ],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        self.lines: queue.Queue[str | None] = queue.Queue()
        self.stdout: list[str] = []
        self.stderr: list[str] = []
        self.readers = [
            threading.Thread(target=self._read, args=(stream, kept, tee), daemon=True)
            for stream, kept, tee in (
                (self.process.stdout, self.stdout, True),
                (self.process.stderr, self.stderr, False),
            )
        ]
        for reader in self.readers:
            reader.start()
        try:
            self.url = self.wait_for("open ", 60.0).split()[1]
        except BaseException:
            self.stop()
            raise

    def _read(self, stream, kept: list[str], tee: bool) -> None:
        for line in stream:
            kept.append(line)
            if tee:
                self.lines.put(line)
        if tee:
            self.lines.put(None)

    def wait_for(self, prefix: str, timeout: float) -> str:
        """The next stdout line starting with ``prefix``, within ``timeout`` s."""
        deadline = time.monotonic() + timeout
        while (remaining := deadline - time.monotonic()) > 0:
            try:
                line = self.lines.get(timeout=remaining)
            except queue.Empty:
                break
            if line is None:
                break
            if line.startswith(prefix):
                return line
        pytest.fail(f"no {prefix!r} line from the view: {''.join(self.stderr)}")

    def stop(self) -> int:
        """Ctrl-C; the exit code (the process is killed after 20 s)."""
        process = self.process
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
        try:
            return process.wait(timeout=20)
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
            for reader in self.readers:
                reader.join(timeout=5)
            for stream in (process.stdin, process.stdout, process.stderr):
                stream.close()


def _wait_until(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"{what} after {timeout} s")
        time.sleep(0.05)


def _port_is_free(port: int) -> bool:
    """Nothing listens on ``port`` (TIME-WAIT leftovers allowed, as for any
    server that sets SO_REUSEADDR)."""
    with socket.socket() as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(("127.0.0.1", port))
            probe.listen()
        except OSError:
            return False
        return True


def test_live_view_serves_on_loopback_only_and_leaves_nothing(tmp_path, browser):
    import psutil

    private = Path(tempfile.gettempdir()).glob("mobile-pointer-view-*")
    before = set(private)
    port = _free_port()
    view = _View(tmp_path, port)
    try:
        assert view.url == f"http://127.0.0.1:{port}/static/"
        made = set(Path(tempfile.gettempdir()).glob("mobile-pointer-view-*")) - before
        assert len(made) == 1 and (next(iter(made)).stat().st_mode & 0o077) == 0
        tree = [
            psutil.Process(view.process.pid),
            *psutil.Process(view.process.pid).children(recursive=True),
        ]
        listening = [
            c.laddr
            for p in tree
            for c in p.net_connections("inet")
            if c.status == psutil.CONN_LISTEN
        ]
        # the web page only: the scene's ZMQ commands use a socket file
        assert [(a.ip, a.port) for a in listening] == [("127.0.0.1", port)]
        with browser.open_page(view.url) as live:
            live.wait_for([f"{MC}/robot/arm/barrel/<object>", f"{MC}/target/<object>"])
            assert live.errors == []
        children = [p.pid for p in tree[1:]]
    finally:
        code = view.stop()
    assert code == 0

    def gone() -> bool:
        return not [
            pid
            for pid in children
            if psutil.pid_exists(pid)
            and psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
        ]

    _wait_until(gone, 10.0, "server processes still running")
    assert _port_is_free(port)
    assert not any(folder.exists() for folder in made)  # its socket folder too


def test_live_view_moves_to_the_next_port_when_taken(tmp_path):
    port = _free_port()
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", port))
        taken.listen()
        view = _View(tmp_path, port)
        try:
            assert view.url.startswith("http://127.0.0.1:")
            assert _port_of(view.url) > port
        finally:
            assert view.stop() == 0


def test_live_view_prints_no_server_logs_and_says_when_it_replays(tmp_path, browser):
    view = _View(tmp_path, _free_port())
    try:
        with browser.open_page(view.url) as live:
            live.wait_for([f"{MC}/robot/arm/barrel/<object>"])
            missing = view.url.replace("/static/", "/favicon.ico")
            with pytest.raises(urllib.error.HTTPError, match="404"):
                urllib.request.urlopen(missing, timeout=10)
            view.process.stdin.write("\n")
            view.process.stdin.flush()
            view.wait_for("replaying", 30.0)
    finally:
        assert view.stop() == 0
    printed = "".join(view.stdout + view.stderr)
    for raw in _RAW_LOGS:
        assert raw not in printed, printed


def test_restarted_view_gets_its_port_back_after_a_page_load(tmp_path, browser):
    """Stopping the server with a page open leaves its side of the connection
    in TIME-WAIT; the next view on that port must still get it."""
    import psutil

    port = _free_port()
    view = _View(tmp_path, port)
    try:
        assert _port_of(view.url) == port
        with browser.open_page(view.url) as live:
            live.wait_for([f"{MC}/robot/arm/barrel/<object>"])
            assert view.stop() == 0  # the server closes first
    finally:
        view.stop()
    waiting = [
        c
        for c in psutil.net_connections("tcp4")
        if c.laddr and c.laddr.port == port and c.status == psutil.CONN_TIME_WAIT
    ]
    assert waiting, "the test needs a TIME-WAIT connection on the port"
    again = _View(tmp_path, port)
    try:
        assert _port_of(again.url) == port
    finally:
        assert again.stop() == 0


def test_live_view_draws_a_real_robots_meshes_and_camera_ray(tmp_path, browser):
    """TIAGo live: its head's meshes (as many vertices as the STL files have
    triangles, times 3) and the camera ray reach the browser."""
    import struct

    view = _View(tmp_path, _free_port(), '[robot]\nconfig = "tiago"\n')
    head = {
        "head_1_link/visual_0": "head_1.stl",
        "head_2_link/visual_0": "head_2.stl",
    }
    try:
        with browser.open_page(view.url) as live:
            nodes = [f"{MC}/robot/{node}/<object>" for node in head]
            live.wait_for([*nodes, f"{MC}/camera_ray/line/<object>"], timeout_s=60.0)
            assert live.errors == []
            drawn = [live.geometry(node)["vertices"] for node in nodes]
    finally:
        assert view.stop() == 0
    root = ET.parse(mp.load_robot("tiago").urdf_path).getroot()
    files = {
        Path(mesh.get("filename")).name: mesh.get("filename")
        for mesh in root.iter("mesh")
    }
    share = example_robot_data_share()
    for vertices, name in zip(drawn, head.values(), strict=True):
        data = (share / files[name].removeprefix("package://")).read_bytes()
        assert vertices == 3 * struct.unpack("<I", data[80:84])[0], name
