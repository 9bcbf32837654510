"""meshcat, imported once with the zmq DeprecationWarning it raises silenced."""

from __future__ import annotations

import warnings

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
    "SceneTree",
    "find_node",
    "meshcat",
    "mg",
    "umsgpack",
    "walk",
    "zmqserver",
]
