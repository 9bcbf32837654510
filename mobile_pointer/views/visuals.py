"""A robot's visual model as meshcat objects: shapes, meshes, colours, nodes.

Pinocchio's visual model of the URDF is drawn as it is: boxes, cylinders
and spheres as meshcat primitives, meshes as the files the URDF names (STL,
Collada or OBJ, inlined in the page), scaled by ``meshScale`` and coloured
by ``meshColor`` (the URDF material, or Pinocchio's grey). Collision
geometry is never drawn.

Every visual hangs under the node of the link its joint moves: one animated
node per moving joint (``platform_heading``, pan, tilt), named after that
joint's child link (the paper: ``platform``, ``pan_link``, ``arm``; TIAGo:
``base_footprint``, ``head_1_link``, ``head_2_link``). Visuals of a link held
to it (by a fixed joint, or a joint locked at the config's posture) are
named ``<their link>_<visual>``, ``<visual>`` being the URDF visual's name
or ``visual_<k>`` (k counts the link's visuals from 0).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import RobotDescriptionError
from ..robot import Robot
from ._meshcat import mg

__all__ = [
    "MESH_FORMATS",
    "Y_TO_X",
    "Y_TO_Z",
    "animated_links",
    "material",
    "translation",
    "visual_objects",
]

# meshcat cylinders are along their local y axis, coal's along z.
Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1.0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]])
Y_TO_X = np.array([[0, 1.0, 0, 0], [-1.0, 0, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]])
#: Mesh file suffix -> the meshcat geometry that inlines it.
MESH_FORMATS = {
    ".stl": mg.StlMeshGeometry,
    ".dae": mg.DaeMeshGeometry,
    ".obj": mg.ObjMeshGeometry,
}
#: The three moving joints of every robot's model (after the two carriages).
_MOVING = slice(3, 6)


def material(rgba: Sequence[float], **kwargs: Any) -> mg.MeshLambertMaterial:
    """A Lambert material of colour ``rgba`` (0..1), transparent if a < 1."""
    r, g, b, a = (float(c) for c in rgba)
    color = (round(r * 255) << 16) | (round(g * 255) << 8) | round(b * 255)
    if a < 1.0:
        kwargs.update(transparent=True, opacity=a)
    return mg.MeshLambertMaterial(color=color, **kwargs)


def translation(x: float, y: float, z: float) -> np.ndarray:
    """Homogeneous transform of a pure translation [m]."""
    matrix = np.eye(4)
    matrix[:3, 3] = (x, y, z)
    return matrix


def animated_links(robot: Robot) -> dict[str, int]:
    """Animated link node -> the Pinocchio joint (id) whose frame it follows.

    The link is the joint's child in the URDF; the planar base's heading
    joint of a :class:`~mobile_pointer.robot.head.HeadRobot` (added in front
    of the URDF) moves the URDF's root link, its ``base_link``.
    """
    out = {}
    for jid in range(_MOVING.start, _MOVING.stop):
        joint = robot.model.names[jid]
        if joint in robot.urdf.joint_map:
            link = robot.urdf.joint_map[joint].child
        else:
            link = robot.spec.base_link  # type: ignore[attr-defined]
        out[link] = jid
    return out


def visual_objects(
    robot: Robot, root: str
) -> list[tuple[str, mg.Geometry, np.ndarray, Sequence[float]]]:
    """``(node, geometry, placement in the node frame, rgba)`` per visual.

    Args:
        robot: The robot (Pinocchio model, visual model, yourdfpy URDF).
        root: The scene's root node.

    Raises:
        RobotDescriptionError: For a visual on a platform carriage, a shape
            other than a box, cylinder, sphere or mesh file, or a mesh file
            that is missing or of another format than STL, Collada or OBJ.
    """
    link_of_joint = {jid: link for link, jid in animated_links(robot).items()}
    counters: dict[str, int] = {}
    meshes: dict[str, mg.Geometry] = {}
    out = []
    for obj in robot.visual_model.geometryObjects:
        frame = robot.model.frames[obj.parentFrame].name
        index = counters.get(frame, 0)
        counters[frame] = index + 1
        visuals = (
            robot.urdf.link_map[frame].visuals if frame in robot.urdf.link_map else []
        )
        names = [v.name for v in visuals]
        name = (names[index] if index < len(names) else None) or f"visual_{index}"
        where = f"link '{frame}' visual '{name}'"
        if obj.parentJoint == 0:
            node = f"{root}/world/{name}"
        elif obj.parentJoint in link_of_joint:
            link = link_of_joint[obj.parentJoint]
            node = f"{root}/robot/{link}/" + (
                name if frame == link else f"{frame}_{name}"
            )
        else:
            held = ", ".join(["world", *link_of_joint.values()])
            raise RobotDescriptionError(
                where, f"not drawn: visuals belong on {held} or links fixed to them"
            )
        try:
            shape, correction = _shape(obj, meshes)
        except (ValueError, OSError) as exc:
            raise RobotDescriptionError(where, str(exc)) from None
        out.append((node, shape, obj.placement.homogeneous @ correction, obj.meshColor))
    return out


def _shape(obj: Any, meshes: dict[str, mg.Geometry]) -> tuple[mg.Geometry, np.ndarray]:
    """The meshcat geometry of a visual, and its correction in the visual's frame."""
    geometry = obj.geometry
    kind = type(geometry).__name__
    if kind == "Box":
        return mg.Box((2.0 * np.asarray(geometry.halfSide)).tolist()), np.eye(4)
    if kind == "Cylinder":
        return (
            mg.Cylinder(2.0 * float(geometry.halfLength), float(geometry.radius)),
            Y_TO_Z,
        )
    if kind == "Sphere":
        return mg.Sphere(float(geometry.radius)), np.eye(4)
    path = Path(obj.meshPath)
    if kind.startswith("BVHModel") and path.suffix.lower() in MESH_FORMATS:
        key = str(path)
        if key not in meshes:
            meshes[key] = MESH_FORMATS[path.suffix.lower()].from_file(key)
        return meshes[key], np.diag([*np.asarray(obj.meshScale, dtype=float), 1.0])
    raise ValueError(
        f"unsupported visual geometry {kind} {path.name!r} (boxes, cylinders, "
        f"spheres and {', '.join(MESH_FORMATS)} meshes only)"
    )
