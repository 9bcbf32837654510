"""Look at a meshcat page in headless Chromium (Debian's, never a download).

Used by the browser tests and by ``tools/screenshot.py``. Needs the test
extra (``pip install -e .[test]``: Playwright for Python) and Debian's
``chromium`` at ``/usr/bin/chromium``; nothing is downloaded.

The meshcat page exposes a global ``viewer``: its ``scene_tree`` holds the
objects, ``viewer.animator`` the recording. three.js is y-up, meshcat z-up:
the viewer rotates its whole scene, so world poses are read relative to
``viewer.scene``.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

import numpy as np

__all__ = [
    "CHROMIUM",
    "CHROMIUM_ARGS",
    "Chromium",
    "MeshcatPage",
    "chromium",
    "chromium_missing",
    "open_page",
    "require_chromium",
]

CHROMIUM = os.environ.get("MOBILE_POINTER_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--no-first-run",
    "--disable-quic",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)

_JS_FIND = """
window.__mpNode = (path) => {
  let node = viewer.scene_tree;
  for (const part of path.split('/').filter(p => p.length)) {
    node = node.children[part];
    if (node === undefined) return null;
  }
  return node;
};
true;
"""
_JS_READY = """
(paths) => {
  if (typeof viewer === 'undefined' || !viewer.scene_tree) return false;
  for (const p of paths) {
    const node = window.__mpNode(p);
    if (!node || !node.object) return false;
  }
  return true;
}
"""
_JS_SCRUB = """
(t) => {
  // What a user does: move the "time" slider of the Animations folder. No
  // Play first: the page must scrub as it was loaded.
  const scrubber = viewer.animator.time_scrubber;
  if (scrubber === null) throw new Error('the page has no animation slider');
  scrubber.setValue(t);
  viewer.render();
  return scrubber.getValue();
}
"""
_JS_POSES = """
(paths) => {
  viewer.scene.updateMatrixWorld(true);
  const inverse = new MeshCat.THREE.Matrix4().copy(viewer.scene.matrixWorld).invert();
  const out = {};
  for (const p of paths) {
    const node = window.__mpNode(p);
    out[p] = node ? Array.from(inverse.clone().multiply(node.object.matrixWorld)
                                      .elements) : null;
  }
  return out;
}
"""
_JS_PROJECT = """
(path) => {
  viewer.scene.updateMatrixWorld(true);
  const node = window.__mpNode(path);
  const v = new MeshCat.THREE.Vector3();
  node.object.getWorldPosition(v);
  const view = v.clone().applyMatrix4(viewer.camera.matrixWorldInverse);
  v.project(viewer.camera);
  return [v.x, v.y, -view.z, viewer.camera.near, viewer.camera.far];
}
"""
_JS_GEOMETRY = """
(path) => {
  const object = window.__mpNode(path).object;
  const g = object.geometry;
  const position = g.attributes ? g.attributes.position : undefined;
  return {
    type: g.type,
    vertices: position ? position.count : null,
    height: g.parameters && g.parameters.height !== undefined
      ? g.parameters.height : null,
  };
}
"""
_JS_AXIS_ENDS = """
(path) => {
  // A three.js cylinder's axis is its local y, from -height/2 to +height/2.
  viewer.scene.updateMatrixWorld(true);
  const inverse = new MeshCat.THREE.Matrix4().copy(viewer.scene.matrixWorld).invert();
  const object = window.__mpNode(path).object;
  const toWorld = inverse.clone().multiply(object.matrixWorld);
  const half = object.geometry.parameters.height / 2;
  return [-half, half].map(
    y => new MeshCat.THREE.Vector3(0, y, 0).applyMatrix4(toWorld).toArray());
}
"""
_JS_TREE = """
() => {
  const out = [];
  const walk = (node, prefix) => {
    for (const [name, child] of Object.entries(node.children)) {
      out.push(prefix + '/' + name);
      walk(child, prefix + '/' + name);
    }
  };
  walk(viewer.scene_tree, '');
  return out;
}
"""


def chromium_missing() -> str | None:
    """Why the browser cannot run here (None if it can)."""
    if not Path(CHROMIUM).exists():
        return f"{CHROMIUM} not found: apt-get install chromium"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "Playwright for Python missing: pip install -e '.[test]'"
    return None


class MeshcatPage:
    """A loaded meshcat page (wraps a Playwright page).

    Attributes:
        errors: Uncaught page errors, from before the page loaded on.
        requests: URLs of every request the page made, from before it loaded.
    """

    def __init__(self, page) -> None:
        self.page = page
        self.errors: list[str] = []
        self.requests: list[str] = []
        page.on("pageerror", lambda exc: self.errors.append(str(exc)))
        page.on("request", lambda request: self.requests.append(request.url))

    def wait_for(self, paths: Sequence[str], timeout_s: float = 30.0) -> None:
        """Wait until every node in ``paths`` (``/meshcat/...``) exists."""
        self.page.wait_for_function(
            _JS_READY, arg=list(paths), timeout=timeout_s * 1000.0
        )

    def scene_paths(self) -> list[str]:
        """Every node path of the scene tree."""
        return self.page.evaluate(_JS_TREE)

    def scrub(self, t: float) -> float:
        """Set the recording's time slider to t [s]; the slider's value."""
        return float(self.page.evaluate(_JS_SCRUB, float(t)))

    def poses(self, paths: Sequence[str]) -> dict[str, np.ndarray | None]:
        """World poses (4 x 4, meshcat's z-up world) of the nodes ``paths``."""
        raw = self.page.evaluate(_JS_POSES, list(paths))
        return {
            p: None if m is None else np.array(m).reshape(4, 4, order="F")
            for p, m in raw.items()
        }

    def geometry(self, path: str) -> dict:
        """Of the three.js object at ``path`` (``.../<object>``): its geometry's
        ``type``, number of ``vertices`` and cylinder ``height`` (or None)."""
        return self.page.evaluate(_JS_GEOMETRY, path)

    def axis_ends(self, path: str) -> np.ndarray:
        """Both ends of the axis of the cylinder at ``path`` (``.../<object>``),
        in meshcat's world, shape (2, 3) [m]."""
        return np.array(self.page.evaluate(_JS_AXIS_ENDS, path))

    def project(self, path: str) -> tuple[float, float, float, float, float]:
        """Where the camera projects the origin of node ``path``.

        Returns:
            Normalised device x and y (-1..1, y up), the distance in front of
            the camera [m] and the camera's near and far planes [m].
        """
        x, y, depth, near, far = self.page.evaluate(_JS_PROJECT, path)
        return x, y, depth, near, far

    def set_visible(self, path: str, visible: bool) -> None:
        """Show or hide node ``path`` (and its children)."""
        self.page.evaluate(
            "([p, v]) => { window.__mpNode(p).object.visible = v; }", [path, visible]
        )

    def screenshot(self, path: Path | None = None) -> bytes:
        """PNG of the page (after a render)."""
        self.page.evaluate("() => viewer.render()")
        return self.page.screenshot(path=None if path is None else str(path))


class Chromium:
    """A running headless Chromium (wraps a Playwright browser)."""

    def __init__(self, browser) -> None:
        self.browser = browser

    @contextmanager
    def open_page(
        self, url: str, width: int = 960, height: int = 640
    ) -> Iterator[MeshcatPage]:
        """Open ``url`` in a new page; close the page on exit."""
        page = self.browser.new_page(viewport={"width": width, "height": height})
        try:
            page.add_init_script(_JS_FIND)
            wrapped = MeshcatPage(page)
            page.goto(url)
            page.evaluate(_JS_FIND)
            yield wrapped
        finally:
            page.close()


@contextmanager
def chromium() -> Iterator[Chromium]:
    """Start headless Chromium; stop it on exit."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(
            executable_path=CHROMIUM, args=list(CHROMIUM_ARGS)
        )
        try:
            yield Chromium(browser)
        finally:
            browser.close()


@contextmanager
def open_page(url: str, width: int = 960, height: int = 640) -> Iterator[MeshcatPage]:
    """Start Chromium and open ``url`` (one-off use); close both on exit."""
    with chromium() as browser, browser.open_page(url, width, height) as page:
        yield page


def require_chromium() -> None:
    """At a browser test module's top: fail if chromium is missing.

    Skipping instead needs ``MOBILE_POINTER_ALLOW_SKIP=1``: a browser test
    never disappears silently.
    """
    import pytest

    missing = chromium_missing()
    if not missing:
        return
    if os.environ.get("MOBILE_POINTER_ALLOW_SKIP") != "1":
        pytest.fail(
            f"browser tests cannot run: {missing} "
            "(MOBILE_POINTER_ALLOW_SKIP=1 lets them skip)",
            pytrace=False,
        )
    pytest.skip(f"browser tests skipped: {missing}", allow_module_level=True)
