"""meshcat imported once, and the bookkeeping of its command stream.

meshcat's zmq DeprecationWarning is silenced; the server and the offline
page share the rest.

:func:`scene_commands` lists a scene tree's commands in the order meshcat's
server replays them to a page that connects; :class:`Outbox` holds what one
websocket client has not been sent yet, keeping only the latest transform
of each path: a client that stalls gets every node's latest pose when it
reads again, without its backlog growing with the updates it missed.
"""

from __future__ import annotations

import warnings
from collections import deque
from collections.abc import Iterator

with warnings.catch_warnings():  # meshcat imports zmq, which warns on import
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    import meshcat.geometry as mg
    import meshcat.servers.zmqserver as zmqserver
    import umsgpack
    from meshcat.animation import Animation
    from meshcat.servers.tree import SceneTree, find_node, walk

__all__ = [
    "Animation",
    "Outbox",
    "SceneTree",
    "find_node",
    "meshcat",
    "mg",
    "scene_commands",
    "umsgpack",
    "walk",
    "zmqserver",
]

Path = tuple[str, ...]


def scene_commands(
    tree: SceneTree, path: Path = ()
) -> Iterator[tuple[str, Path, bytes]]:
    """``(command, path, packed command)`` of every node, parents first.

    Per node: its object, its properties, its transform (the latest one set),
    its animation; the order of meshcat's ``send_scene``.
    """
    if tree.object is not None:
        yield "set_object", path, tree.object
    for data in tree.properties:
        yield "set_property", path, data
    if tree.transform is not None:
        yield "set_transform", path, tree.transform
    if tree.animation is not None:
        yield "set_animation", path, tree.animation
    for name, child in tree.items():
        yield from scene_commands(child, (*path, name))


class Outbox:
    """One client's unsent meshcat commands, each path's transforms coalesced.

    A ``set_transform`` replaces the unsent transform of its path, in its
    place in the queue, unless a command about that path, a path above it or
    one below it (an object, a property, a delete, the root's animation) was
    queued since: the client then gets both, in order. Every other command is
    kept, in order. What the client ends with is what it would have after
    every command: only intermediate poses of a node are skipped.
    """

    def __init__(self) -> None:
        self._queue: deque[tuple[Path | None, list[bytes]]] = deque()
        self._unsent: dict[Path, list[bytes]] = {}  # path -> its queued transform

    def __len__(self) -> int:
        return len(self._queue)

    def put(self, command: str, path: Path, data: bytes) -> None:
        """Queue ``data``, the packed ``command`` about ``path``."""
        if command == "set_transform":
            entry = self._unsent.get(path)
            if entry is not None:
                entry[0] = data
                return
            entry = [data]
            self._unsent[path] = entry
            self._queue.append((path, entry))
            return
        depth = len(path)
        for key in [
            k for k in self._unsent if k[:depth] == path or path[: len(k)] == k
        ]:
            del self._unsent[key]  # a later transform of key goes after this
        self._queue.append((None, [data]))

    def pop(self) -> bytes | None:
        """The next command to send (None when there is none)."""
        if not self._queue:
            return None
        path, entry = self._queue.popleft()
        if path is not None and self._unsent.get(path) is entry:
            del self._unsent[path]
        return entry[0]

    def clear(self) -> None:
        """Forget every unsent command."""
        self._queue.clear()
        self._unsent.clear()
