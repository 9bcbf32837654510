"""The meshcat recording and the live view, in a real headless Chromium.

Debian's chromium, driven by Playwright (never a downloaded browser). With
CI=true these tests fail instead of skipping when the browser is missing.
"""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from support.browser import chromium, chromium_missing

from mobile_pointer.simulation import PointingSimulation, resolve_scenario
from mobile_pointer.views.scene import LINK_JOINTS, ROOT, PointingScene

pytestmark = pytest.mark.browser
_MISSING = chromium_missing()
if _MISSING:
    if os.environ.get("CI") == "true":
        pytest.fail(f"browser tests cannot run: {_MISSING}", pytrace=False)
    pytest.skip(f"browser tests skipped: {_MISSING}", allow_module_level=True)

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


def test_scene_holds_robot_target_and_rays(page, robot, recording):
    _, run, scenario = recording
    paths = set(page.scene_paths())
    scene = PointingScene.for_run(robot, scenario.target.position, run)
    for node, *_ in scene.visuals():
        assert f"/meshcat/{node}/<object>" in paths, node
    for node in ("target", "robot/arm/ray", "to_target/line", "path"):
        assert f"{MC}/{node}/<object>" in paths, node


def test_seeking_gives_the_simulated_poses(page, robot, recording):
    """Link poses in the browser = yourdfpy forward kinematics of the run."""
    _, run, _ = recording
    nodes = [f"{MC}/robot/{link}" for link in LINK_JOINTS] + [MC]
    names = ("platform_x", "platform_y", "platform_heading", "pan", "tilt")
    for frame in (0, 3, 13, 60, 150, 249):
        t = frame / FRAME_RATE
        poses = page.seek(t, nodes)
        root = np.linalg.inv(poses[MC])
        robot.urdf.update_cfg(dict(zip(names, run.configuration(t), strict=True)))
        for link in LINK_JOINTS:
            expected = robot.urdf.get_transform(link, "world")
            got = root @ poses[f"{MC}/robot/{link}"]
            np.testing.assert_allclose(got, expected, atol=1e-3, err_msg=f"{link} {t}")


def _orange(image: np.ndarray) -> np.ndarray:
    r, g, b = (image[..., k].astype(int) for k in range(3))
    return (r > 140) & (g > 40) & (g < 150) & (b < 70) & (r - g > 70)


def _png(data: bytes) -> np.ndarray:
    import io

    import matplotlib.image

    return matplotlib.image.imread(io.BytesIO(data), format="png")[..., :3] * 255


def test_screenshot_shows_the_arm_where_the_simulation_puts_it(page):
    """Orange (arm) pixels, centred where the camera projects the arm, and
    gone when the robot is hidden."""
    page.seek(5.0, [])
    image = _png(page.screenshot())
    mask = _orange(image)
    assert mask.sum() > 30
    projected = page.page.evaluate("""() => {
        const node = window.__mpNode('/meshcat/mobile_pointer/robot/arm/barrel');
        const v = new MeshCat.THREE.Vector3();
        node.object.getWorldPosition(v);
        v.project(viewer.camera);
        return [v.x, v.y];
    }""")
    height, width = mask.shape
    column, row = (projected[0] + 1) / 2 * width, (1 - projected[1]) / 2 * height
    rows, columns = np.nonzero(mask)
    assert abs(columns.mean() - column) < 40 and abs(rows.mean() - row) < 40
    page.page.evaluate("""() => {
        window.__mpNode('/meshcat/mobile_pointer/robot').object.visible = false; }""")
    hidden = _orange(_png(page.screenshot()))
    page.page.evaluate("""() => {
        window.__mpNode('/meshcat/mobile_pointer/robot').object.visible = true; }""")
    assert hidden.sum() < 0.1 * mask.sum()


# --- live view ---------------------------------------------------------------


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start_view(tmp_path, port):
    config = tmp_path / "short.toml"
    config.write_text("[simulation]\nduration = 2.0\ngains = 'optimal'\n")
    process = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "mobile_pointer",
            "view",
            "--config",
            str(config),
            "--port",
            str(port),
        ],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    for line in process.stdout:
        if line.startswith("open "):
            return process, line.split()[1]
        if time.monotonic() > deadline:
            break
    process.kill()
    error = process.stderr.read()
    _stop(process)
    pytest.fail(f"no URL from the view: {error}")


def _stop(process):
    process.send_signal(signal.SIGINT)
    try:
        return process.wait(timeout=20)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        process.stdout.close()
        process.stderr.close()


def test_live_view_serves_on_loopback_only_and_leaves_nothing(tmp_path, browser):
    import psutil

    port = _free_port()
    process, url = _start_view(tmp_path, port)
    try:
        assert url == f"http://127.0.0.1:{port}/static/"
        tree = [
            psutil.Process(process.pid),
            *psutil.Process(process.pid).children(recursive=True),
        ]
        listening = [
            c.laddr
            for p in tree
            for c in p.net_connections("inet")
            if c.status == psutil.CONN_LISTEN
        ]
        assert len(listening) >= 2  # web and ZMQ
        assert all(address.ip == "127.0.0.1" for address in listening), listening
        with browser.open_page(url) as live:
            live.wait_for([f"{MC}/robot/arm/barrel/<object>", f"{MC}/target/<object>"])
            assert live.errors == []
        children = [p.pid for p in tree[1:]]
    finally:
        code = _stop(process)
    assert code == 0
    time.sleep(0.5)
    assert not [
        pid
        for pid in children
        if psutil.pid_exists(pid)
        and psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    ]
    with socket.socket() as probe:  # the port is free again
        probe.bind(("127.0.0.1", port))


def test_live_view_moves_to_the_next_port_when_taken(tmp_path):
    port = _free_port()
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", port))
        taken.listen()
        process, url = _start_view(tmp_path, port)
        try:
            assert url.startswith("http://127.0.0.1:")
            assert int(url.split(":")[2].split("/")[0]) > port
        finally:
            assert _stop(process) == 0
