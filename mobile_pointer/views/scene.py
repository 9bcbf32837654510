"""meshcat scene of a run: the robot, the target and the pointing rays.

The robot's geometry is Pinocchio's visual model of the URDF (boxes,
cylinders, spheres with their URDF colours), so the picture is the model.
Node names are stable (tests and users rely on them); in the browser they sit
under ``/meshcat/``:

========================================  =====================================
``mobile_pointer/robot/<link>``           link frame (platform, pan_link, arm),
                                          animated
``mobile_pointer/robot/<link>/<visual>``  URDF visual, e.g. ``platform/wheel_left``
``mobile_pointer/robot/arm/ray``          the arm's pointing direction (red), 3 m
``mobile_pointer/to_target``              pivot frame, x towards the target,
                                          animated; its child ``line`` (green)
                                          reaches the target
``mobile_pointer/target``                 the target (magenta sphere, 1 m radius)
``mobile_pointer/path``                   the platform's path (dark line)
========================================  =====================================

Poses are world poses relative to the ``mobile_pointer`` node. meshcat
0.3.2's camera always looks at the viewer's origin, so that node is shifted
to put the middle of the platform's path there, and the camera is placed
behind the path, looking towards the target, with its far plane beyond the
target (which is typically far away: 141 m in the paper's scenario).

The angle between ``ray`` and ``to_target/line`` is the pointing error.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from ..errors import RobotDescriptionError
from ..robot import Robot, to_pinocchio
from ..simulation import Run
from ._meshcat import Animation, meshcat, mg

__all__ = ["LINK_JOINTS", "ROOT", "PointingScene"]

ROOT = "mobile_pointer"
#: Animated link node -> the Pinocchio joint whose frame it follows.
LINK_JOINTS = {"platform": "platform_heading", "pan_link": "pan", "arm": "tilt"}
RAY_LENGTH = 3.0  # [m] beyond the arm tip
#: Colour of the target sphere (magenta: no other object has it).
TARGET_RGBA = (0.9, 0.1, 0.9, 1.0)
# meshcat cylinders are along their local y axis, coal's along z.
_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1.0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]])
_Y_TO_X = np.array([[0, 1.0, 0, 0], [-1.0, 0, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]])


def _material(rgba: Sequence[float], **kwargs: Any) -> mg.MeshLambertMaterial:
    r, g, b, a = (float(c) for c in rgba)
    color = (round(r * 255) << 16) | (round(g * 255) << 8) | round(b * 255)
    if a < 1.0:
        kwargs.update(transparent=True, opacity=a)
    return mg.MeshLambertMaterial(color=color, **kwargs)


def _translation(x: float, y: float, z: float) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, 3] = (x, y, z)
    return matrix


class PointingScene:
    """Draws a run of the robot into a meshcat visualizer.

    Args:
        robot: The robot (Pinocchio model and visual model).
        target: Target position in the world [m].
        path_xy: Platform path to draw, shape (N, 2) [m].
    """

    def __init__(
        self, robot: Robot, target: Sequence[float], path_xy: np.ndarray
    ) -> None:
        self.robot = robot
        self.target = np.asarray(target, dtype=float)
        self.path_xy = np.asarray(path_xy, dtype=float)
        self.model = pin.Model(robot.model)
        self.data = self.model.createData()
        self._q = np.zeros(self.model.nq)
        self._joint_ids = {
            link: self.model.getJointId(j) for link, j in LINK_JOINTS.items()
        }
        self._pan_id = self.model.getJointId("pan")

    @classmethod
    def for_run(cls, robot: Robot, target: Sequence[float], run: Run) -> PointingScene:
        """The scene of a simulation run (its platform path drawn)."""
        return cls(robot, target, np.column_stack([run.columns["x"], run.columns["y"]]))

    def visuals(self) -> list[tuple[str, mg.Geometry, np.ndarray, Sequence[float]]]:
        """``(node, geometry, placement in the node frame, rgba)`` per visual.

        Visuals of a link fixed to an animated link (``arm_tip`` to ``arm``)
        go under that link's node, named ``<their link>_<visual>``; visuals of
        ``world`` under ``mobile_pointer/world``.

        Raises:
            RobotDescriptionError: For a visual on a platform carriage, or a
                shape other than a box, cylinder or sphere.
        """
        link_of_joint = {jid: link for link, jid in self._joint_ids.items()}
        counters: dict[str, int] = {}
        out = []
        for obj in self.robot.visual_model.geometryObjects:
            frame = self.model.frames[obj.parentFrame].name
            index = counters.get(frame, 0)
            counters[frame] = index + 1
            names = [v.name for v in self.robot.urdf.link_map[frame].visuals]
            name = (names[index] if index < len(names) else None) or f"visual_{index}"
            if obj.parentJoint == 0:
                node = f"{ROOT}/world/{name}"
            elif obj.parentJoint in link_of_joint:
                link = link_of_joint[obj.parentJoint]
                label = name if frame == link else f"{frame}_{name}"
                node = f"{ROOT}/robot/{link}/{label}"
            else:
                raise RobotDescriptionError(
                    f"link '{frame}' visual '{name}'",
                    "not drawn: visuals belong on world, platform, pan_link, arm "
                    "or links fixed to them",
                )
            try:
                shape, correction = self._shape(obj.geometry)
            except ValueError as exc:
                raise RobotDescriptionError(
                    f"link '{frame}' visual '{name}'", str(exc)
                ) from None
            out.append(
                (node, shape, obj.placement.homogeneous @ correction, obj.meshColor)
            )
        return out

    @staticmethod
    def _shape(geometry: Any) -> tuple[mg.Geometry, np.ndarray]:
        kind = type(geometry).__name__
        if kind == "Box":
            return mg.Box((2.0 * np.asarray(geometry.halfSide)).tolist()), np.eye(4)
        if kind == "Cylinder":
            return (
                mg.Cylinder(2.0 * float(geometry.halfLength), float(geometry.radius)),
                _Y_TO_Z,
            )
        if kind == "Sphere":
            return mg.Sphere(float(geometry.radius)), np.eye(4)
        raise ValueError(
            f"unsupported visual geometry {kind} (boxes, cylinders, spheres only)"
        )

    def draw(self, vis: meshcat.Visualizer) -> None:
        """Create every object of the scene (static parts included)."""
        for node, shape, placement, rgba in self.visuals():
            vis[node].set_object(shape, _material(rgba))
            vis[node].set_transform(placement)
        tip = self.robot.parameters.arm_length
        ray = vis[f"{ROOT}/robot/arm/ray"]
        ray.set_object(mg.Cylinder(RAY_LENGTH, 0.008), _material((0.9, 0.1, 0.1, 1.0)))
        ray.set_transform(_translation(tip + 0.5 * RAY_LENGTH, 0, 0) @ _Y_TO_X)
        reach = 1.02 * (
            np.linalg.norm(self.target[:2] - self.path_xy, axis=1).max()
            + abs(self.target[2])
        )
        line = vis[f"{ROOT}/to_target/line"]
        line.set_object(mg.Cylinder(reach, 0.005), _material((0.1, 0.7, 0.2, 0.8)))
        line.set_transform(_translation(0.5 * reach, 0, 0) @ _Y_TO_X)
        vis[f"{ROOT}/target"].set_object(mg.Sphere(1.0), _material(TARGET_RGBA))
        vis[f"{ROOT}/target"].set_transform(_translation(*self.target))
        points = np.column_stack([self.path_xy, np.full(len(self.path_xy), 0.005)])
        vis[f"{ROOT}/path"].set_object(
            mg.Line(
                mg.PointsGeometry(points.T.astype(np.float32)),
                mg.LineBasicMaterial(color=0x333333),
            )
        )
        self._place_camera(vis)

    def _place_camera(self, vis: meshcat.Visualizer) -> None:
        """Frame the path, the robot and the target.

        The path's centre goes to the viewer's origin (where meshcat's camera
        looks), the camera behind the path, away from the target, and its far
        plane (meshcat's default: 100 m) beyond the target.
        """
        low, high = self.path_xy.min(axis=0), self.path_xy.max(axis=0)
        centre = 0.5 * (low + high)
        vis[ROOT].set_transform(_translation(-centre[0], -centre[1], 0.0))
        radius = 0.5 * float(np.linalg.norm(high - low)) + 0.5
        towards = self.target[:2] - centre
        distance = float(np.linalg.norm(towards))
        ahead = towards / distance if distance > 1e-9 else np.array([0.0, 1.0])
        side = np.array([ahead[1], -ahead[0]])
        x, y = radius * (-1.15 * ahead + 0.45 * side)
        z = 0.4 * radius
        camera = vis["/Cameras/default/rotated/<object>"]
        camera.set_property("position", [x, z, -y])  # three.js is y-up
        reach = float(np.linalg.norm(self.target - [*centre, 0.0]))
        camera.set_property("far", 2.0 * (reach + 2.0 * radius))
        vis["/Axes"].set_property("visible", False)  # the viewer's origin is not ours

    def poses(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """World poses of the animated nodes at configuration q."""
        pin.forwardKinematics(self.model, self.data, to_pinocchio(q, self._q))
        out = {
            f"{ROOT}/robot/{link}": self.data.oMi[jid].homogeneous.copy()
            for link, jid in self._joint_ids.items()
        }
        pivot = self.data.oMi[self._pan_id].translation
        direction = self.target - pivot
        out[f"{ROOT}/to_target"] = _look_along(pivot, direction)
        return out

    def show(self, vis: meshcat.Visualizer, q: np.ndarray) -> None:
        """Put the animated nodes at configuration q."""
        for node, pose in self.poses(q).items():
            vis[node].set_transform(pose)

    def animation(
        self,
        vis: meshcat.Visualizer,
        configuration: Callable[[float], np.ndarray],
        times: np.ndarray,
        frame_rate: float,
    ) -> Animation:
        """An animation with one frame per entry of ``times`` (k / frame_rate)."""
        animation = Animation(default_framerate=frame_rate)
        for frame, t in enumerate(times):
            with animation.at_frame(vis, frame) as target:
                for node, pose in self.poses(configuration(t)).items():
                    target[node].set_transform(pose)
        return animation


def _look_along(origin: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Pose at ``origin`` whose x axis is ``direction`` (z as close to up)."""
    x = direction / np.linalg.norm(direction)
    up = np.array([0.0, 0.0, 1.0])
    y = np.cross(up, x)
    y = y / np.linalg.norm(y) if np.linalg.norm(y) > 1e-9 else np.array([0.0, 1.0, 0.0])
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, y, np.cross(x, y)])
    pose[:3, 3] = origin
    return pose
