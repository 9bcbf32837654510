"""A meshcat window without a server: build a scene, export a static page.

``meshcat.Visualizer()`` always starts meshcat's ZMQ/web server (which, in
meshcat 0.3.2, listens on every network interface) just to answer
``static_html()``. :class:`OfflineWindow` keeps the scene tree in process,
with the same bookkeeping as the server (last ``set_object`` per path wins,
``delete`` prunes, one animation per node) and writes a page like meshcat's:
the meshcat JavaScript bundle and the msgpack-packed commands, inlined. The
page needs no network and no server. Unlike meshcat's page, it applies the
commands synchronously, in order, and then schedules the recording's clips
(paused) so that its time slider scrubs before Play was ever pressed.
"""

from __future__ import annotations

import base64
from pathlib import Path
from typing import Any

from ._meshcat import SceneTree, find_node, meshcat, scene_commands, umsgpack
from ._meshcat import zmqserver as _server

__all__ = ["OfflineWindow", "offline_visualizer"]

_BUNDLE = Path(_server.VIEWER_ROOT) / "main.min.js"
_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title></head>
<body>
<div id="meshcat-pane"></div>
<script>
{bundle}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
function mpCommand(base64) {{
  viewer.handle_command_bytearray(Uint8Array.from(atob(base64), c => c.charCodeAt(0)));
}}
{commands}
// meshcat's player moves only clips that have played once: schedule every
// clip, paused at t = 0, so the time slider works before Play is pressed.
viewer.animator.actions.forEach(action => action.play());
viewer.animator.seek(0);
</script>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
</style>
</body>
</html>
"""


class OfflineWindow:
    """Stands in for ``meshcat.visualizer.ViewerWindow``; no sockets."""

    web_url = None
    zmq_url = None
    server_proc = None

    def __init__(self, title: str = "mobile-pointer") -> None:
        self.title = title
        self.tree = SceneTree()

    def send(self, command: Any) -> None:
        """Record one viewer command (set_object, set_transform, ...)."""
        data = command.lower()
        kind = data["type"]
        path = [part for part in data["path"].split("/") if part]
        packed = umsgpack.packb(data)
        if kind == "delete":
            if not path:
                self.tree = SceneTree()
                return
            parent = find_node(self.tree, path[:-1])
            if path[-1] in parent:
                del parent[path[-1]]
            return
        node = find_node(self.tree, path)
        if kind == "set_object":
            node.object = packed
            node.properties = []
        elif kind == "set_transform":
            node.transform = packed
        elif kind == "set_property":
            node.properties.append(packed)
        elif kind == "set_animation":
            node.animation = packed
        else:
            raise ValueError(f"unsupported meshcat command {kind!r}")

    def commands(self) -> list[bytes]:
        """Packed commands in the order the server replays them."""
        return [data for _, _, data in scene_commands(self.tree)]

    def get_scene(self) -> str:
        """The self-contained HTML page (what ``Visualizer.static_html`` returns)."""
        commands = "".join(
            f'mpCommand("{base64.b64encode(c).decode("ascii")}");\n'
            for c in self.commands()
        )
        return _PAGE.format(
            title=self.title,
            bundle=_BUNDLE.read_text(encoding="utf-8"),
            commands=commands,
        )

    def wait(self) -> str:
        """Nothing to wait for."""
        return "ok"


def offline_visualizer(title: str = "mobile-pointer") -> meshcat.Visualizer:
    """A ``meshcat.Visualizer`` drawing into an :class:`OfflineWindow`."""
    return meshcat.Visualizer(window=OfflineWindow(title))
