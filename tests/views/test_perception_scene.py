"""The camera in animation.html (issue 24): its frustum and the estimated target.

In headless Chromium, against what does not come from the scene code: the
frustum's half-angles from the ``[camera]`` keys (atan of half the image
over the focal length), its optical axis from yourdfpy's forward kinematics
of the URDF, the target's pixel error (the CSV's ``pixel_error``) recomputed
from the frustum's pose in the browser, and the estimate at the CSV's
``target_est_x/y/z``. Without the camera, neither node exists.
"""

from __future__ import annotations

import copy
import io

import numpy as np
import pytest
from support.browser import chromium, require_chromium

import mobile_pointer as mp
from mobile_pointer.views import write_recording

pytestmark = pytest.mark.browser
require_chromium()

MC = "/meshcat/mobile_pointer"
FRUSTUM = f"{MC}/camera_frustum"
ESTIMATE = f"{MC}/target_estimate"
FRAME_RATE = 25.0
WIDTH, HEIGHT, FOCAL = 640, 480, 400.0
#: The walker of examples/perception_walker.toml, 2 s, a 400-px lens.
WALKER = {
    "simulation": {"duration": 2.0, "gains": "optimal"},
    "controller": {"rate": 300.0},
    "target": {"kind": "velocity", "position": [5.0, 3.0, 2.0]},
    "arm": {"initial_position": [0.5404195002705842, 0.2598143905440296]},
    "camera": {
        "rate": 30.0,
        "latency": 0.033,
        "pixel_noise": 1.0,
        "depth_noise": 0.001,
        "focal_length": FOCAL,
        "image_size": [WIDTH, HEIGHT],
        "seed": 1,
    },
    "estimator": {"kind": "constant_velocity"},
}
WALKER["target"]["velocity"] = [-0.3, 0.2, 0.0]


def _record(folder, camera: bool):
    data = copy.deepcopy(WALKER)
    if not camera:
        del data["camera"], data["estimator"]
    scenario = mp.load_scenario(data)
    run = mp.simulate(scenario=scenario)
    path = folder / "animation.html"
    write_recording(path, run.robot, scenario.target.position, run, FRAME_RATE)
    return path, run


@pytest.fixture(scope="module")
def browser():
    with chromium() as running:
        yield running


@pytest.fixture(scope="module")
def seen(tmp_path_factory, browser):
    path, run = _record(tmp_path_factory.mktemp("camera"), camera=True)
    with browser.open_page(path.as_uri()) as page:
        page.wait_for([f"{FRUSTUM}/lines/<object>", f"{ESTIMATE}/<object>"])
        yield run, page


def _vertices(page, path: str) -> np.ndarray:
    flat = page.page.evaluate(
        "(p) => Array.from(window.__mpNode(p).object.geometry"
        ".attributes.position.array)",
        path,
    )
    return np.array(flat).reshape(-1, 3)


def _row(run, t: float) -> int:
    k = int(np.argmin(np.abs(run.columns["t"] - t)))
    assert run.columns["t"][k] == pytest.approx(t, abs=1e-9)
    return k


def test_frustum_spans_the_image_half_angles(seen):
    _, page = seen
    assert page.errors == []
    ends = _vertices(page, f"{FRUSTUM}/lines/<object>")
    assert ends.shape == (16, 3)  # 8 edges: 4 from the apex, 4 round the base
    base = ends[ends[:, 2] > 0.5]
    np.testing.assert_allclose(np.abs(base[:, 0] / base[:, 2]), WIDTH / 2 / FOCAL)
    np.testing.assert_allclose(np.abs(base[:, 1] / base[:, 2]), HEIGHT / 2 / FOCAL)
    assert np.count_nonzero(np.all(ends == 0.0, axis=1)) == 4  # the apex


@pytest.mark.parametrize("t", [0.0, 0.6, 1.2, 2.0])
def test_frustum_is_the_camera_and_the_estimate_the_csvs(seen, t):
    """The frustum's z is the URDF's pointing axis; the target seen through
    its pose lands at the CSV's pixel error; the estimate sits at the CSV's,
    or has shrunk to nothing while lost (t = 0: no detection yet)."""
    run, page = seen
    robot = run.robot
    page.scrub(t)
    poses = page.poses([MC, FRUSTUM, ESTIMATE])
    root = np.linalg.inv(poses[MC])
    frustum = root @ poses[FRUSTUM]
    scale = np.linalg.norm(frustum[:3, :3], axis=0)
    rotation = frustum[:3, :3] / scale
    np.testing.assert_allclose(scale, scale[0], rtol=1e-6)
    names = ("platform_x", "platform_y", "platform_heading", "pan", "tilt")
    robot.urdf.update_cfg(dict(zip(names, run.configuration(t), strict=True)))
    frame = robot.urdf.get_transform(robot.pointing_frame, "world")
    axis = frame[:3, :3] @ np.asarray(robot.pointing_axis, dtype=float)
    np.testing.assert_allclose(rotation[:, 2], axis, atol=1e-5)
    np.testing.assert_allclose(frustum[:3, 3], frame[:3, 3], atol=1e-5)
    assert rotation[2, 1] < 0.0  # image down points down in the world
    k = _row(run, t)
    c = run.columns
    target = np.array([c[f"target_{a}"][k] for a in "xyz"])
    x, y, z = rotation.T @ (target - frustum[:3, 3])
    assert z > 0.0
    assert FOCAL * np.hypot(x / z, y / z) == pytest.approx(
        c["pixel_error"][k], abs=2e-3
    )
    estimate = root @ poses[ESTIMATE]
    size = np.linalg.norm(estimate[:3, :3], axis=0)
    if c["target_lost"][k]:  # before the first detection (33 ms late)
        np.testing.assert_allclose(size, 1e-6, rtol=1e-3)
        return
    np.testing.assert_allclose(size, 1.0, rtol=1e-6)
    expected = [c[f"target_est_{a}"][k] for a in "xyz"]
    np.testing.assert_allclose(estimate[:3, 3], expected, atol=1e-5)


def _png(data: bytes) -> np.ndarray:
    import matplotlib.image

    return matplotlib.image.imread(io.BytesIO(data), format="png")[..., :3] * 255


def _yellow(image: np.ndarray) -> np.ndarray:
    r, g, b = (image[..., k].astype(int) for k in range(3))
    return (r > 170) & (g > 150) & (b < 110) & (r - b > 100)


def _cyan(image: np.ndarray) -> np.ndarray:
    r, g, b = (image[..., k].astype(int) for k in range(3))
    return (r < 120) & (g > 150) & (b > 170) & (g - r > 60)


def test_screenshot_shows_the_frustum_and_the_estimate(seen):
    _, page = seen
    page.scrub(1.0)
    image = _png(page.screenshot())
    lines = _yellow(image)
    assert lines.sum() > 200
    x, y, *_ = page.project(ESTIMATE)
    column = round((x + 1) / 2 * image.shape[1])
    row = round((1 - y) / 2 * image.shape[0])
    assert _cyan(image[row - 8 : row + 9, column - 8 : column + 9]).sum() >= 5
    page.set_visible(FRUSTUM, False)
    page.set_visible(ESTIMATE, False)
    hidden = _png(page.screenshot())
    page.set_visible(FRUSTUM, True)
    page.set_visible(ESTIMATE, True)
    assert _yellow(hidden).sum() < 0.05 * lines.sum()
    assert _cyan(hidden[row - 8 : row + 9, column - 8 : column + 9]).sum() == 0


def test_no_camera_no_frustum_and_no_estimate(tmp_path, browser):
    path, run = _record(tmp_path, camera=False)
    assert run.perception is None
    with browser.open_page(path.as_uri()) as page:
        page.wait_for([f"{MC}/path/<object>", f"{MC}/target/<object>"])
        paths = page.scene_paths()
        assert f"{MC}/to_target/line/<object>" in paths
        assert not [p for p in paths if "frustum" in p or "estimate" in p]


def test_live_view_shows_the_frustum_and_the_estimate(tmp_path, browser):
    """``mobile-pointer view`` draws the scene with the same code: both nodes
    reach the browser, the frustum's 16 segment ends included."""
    from test_browser import _free_port, _View

    config = (
        "[controller]\nrate = 300.0\n"
        '[target]\nkind = "velocity"\nposition = [5.0, 3.0, 2.0]\n'
        "velocity = [-0.3, 0.2, 0.0]\n"
        f"[arm]\ninitial_position = {WALKER['arm']['initial_position']}\n"
        "[camera]\nrate = 30.0\npixel_noise = 1.0\ndepth_noise = 0.001\n"
        '[estimator]\nkind = "constant_velocity"\n'
    )
    view = _View(tmp_path, _free_port(), config)
    try:
        with browser.open_page(view.url) as live:
            live.wait_for(
                [f"{FRUSTUM}/lines/<object>", f"{ESTIMATE}/<object>"], timeout_s=60.0
            )
            assert live.errors == []
            assert _vertices(live, f"{FRUSTUM}/lines/<object>").shape == (16, 3)
    finally:
        assert view.stop() == 0
