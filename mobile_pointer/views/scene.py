"""meshcat scene of a run: the robot, the target and the pointing rays.

The robot's geometry is Pinocchio's visual model of the URDF
(:mod:`~mobile_pointer.views.visuals`: primitives and the real meshes, with
their URDF colours), so the picture is the model. Node names are stable
(tests and users rely on them); in the browser they sit under ``/meshcat/``:

========================================  =====================================
``mobile_pointer/robot/<link>``           link moved by the heading, pan or tilt
                                          joint (the paper: platform, pan_link,
                                          arm), animated by Pinocchio's FK
``mobile_pointer/robot/<link>/<visual>``  URDF visual, e.g. ``platform/wheel_left``
``mobile_pointer/robot/arm/ray``          the paper's arm direction (red), 3 m
``mobile_pointer/camera_ray``             other robots: the pointing frame, x
                                          along the pointing axis, scaled to
                                          the target's distance; its child
                                          ``line`` (red) ends at the target
``mobile_pointer/to_target``              pivot (pan joint) frame, x towards
                                          the target, animated; its child
                                          ``line`` (green) reaches the target
``mobile_pointer/target``                 the target (magenta sphere), animated
                                          when it moves
``mobile_pointer/target_path``            the target's path (when it moves)
``mobile_pointer/path``                   the platform's path (dark line)
``mobile_pointer/ground``                 a grid on the ground (grey lines)
``mobile_pointer/camera_frustum``         camera on only
                                          (:mod:`~.perception_scene`): the
                                          camera frame (z: the optical axis,
                                          x: image right, y: image down) at
                                          the pointing frame's origin, scaled
                                          by 0.3 times the distance to the
                                          target; its child ``lines``
                                          (yellow) is the pyramid whose base,
                                          at depth 1 before the scale, spans
                                          the image's half-angles
``mobile_pointer/target_estimate``        camera on only: the IK's target at
                                          the last tick (translucent cyan
                                          sphere, 1.5 times the target's
                                          radius), the truth for the oracle;
                                          scale 1e-6 while the target is lost
========================================  =====================================

On a rolling base (``[platform.attitude]``: ``Run.base_pose``) the robot's
nodes, the rays and the pivot are carried by the base's pose: the forward
kinematics run with the base at the origin (the arm's joints as on a level
base) and the result is moved by the world-from-base transform at that time.

Poses are world poses relative to the ``mobile_pointer`` node. meshcat
0.3.2's camera always looks at the viewer's origin, so that node is shifted
(animated) to put the point the camera looks at there, and the camera
(animated too) follows the robot with the target in view
(:mod:`~mobile_pointer.views.camera`), its far plane beyond the target
(which may be far away: 141 m in the paper's scenario).

The paper's robot with its fixed target keeps its original look: a green
line 2 % longer than the farthest distance to the target. With a moving
target, or a real robot, the green line is scaled (``scale`` animated) to
end at the target. The angle between the red ray and the green line is the
pointing error (Eq. 26 drives it to zero).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

from ..robot import PaperRobot, Robot
from ..simulation import Run
from ._meshcat import Animation, meshcat, mg
from .camera import follow, ground_grid, three_position
from .perception_scene import PerceptionOverlay
from .visuals import Y_TO_X, animated_links, material, translation, visual_objects

__all__ = ["LINK_JOINTS", "ROOT", "PointingScene"]

ROOT = "mobile_pointer"
#: The paper robot's animated link nodes -> the joint whose frame they follow.
LINK_JOINTS = {"platform": "platform_heading", "pan_link": "pan", "arm": "tilt"}
RAY_LENGTH = 3.0  # [m] beyond the paper's arm tip
#: Colour of the target sphere (magenta: no other object has it).
TARGET_RGBA = (0.9, 0.1, 0.9, 1.0)
RAY_RGBA = (0.9, 0.1, 0.1, 1.0)
TARGET_NODE = f"{ROOT}/target"
TO_TARGET = f"{ROOT}/to_target"
CAMERA_RAY = f"{ROOT}/camera_ray"
CAMERA = "/Cameras/default/rotated/<object>"
_HEADING, _TILT = 3, 5  # joint ids: the base's and the head's (tilt) frames
Target = Sequence[float] | Callable[[float], np.ndarray]


class PointingScene:
    """Draws a run of the robot into a meshcat visualizer.

    Args:
        robot: The robot (Pinocchio model and visual model).
        target: Target position in the world [m], or ``t -> position``.
        path_xy: Platform path to draw, shape (N, 2) [m].
        target_path: The target's positions over the run, shape (M, 3) [m]
            (default: its position at t = 0 only).
    """

    def __init__(
        self,
        robot: Robot,
        target: Target,
        path_xy: np.ndarray,
        target_path: np.ndarray | None = None,
    ) -> None:
        self.robot = robot
        if callable(target):
            self.target_at: Callable[[float], np.ndarray] = target
        else:
            fixed = np.asarray(target, dtype=float)
            self.target_at = lambda t: fixed
        self.target = np.asarray(self.target_at(0.0), dtype=float)
        self.path_xy = np.asarray(path_xy, dtype=float)
        self.target_path = (
            self.target[None, :]
            if target_path is None
            else np.asarray(target_path, dtype=float).reshape(-1, 3)
        )
        self.moving = bool(np.ptp(self.target_path, axis=0).max() > 0.0)
        self.paper = isinstance(robot, PaperRobot)
        self.scaled_line = self.moving or not self.paper
        self.model = pin.Model(robot.model)
        self.data = self.model.createData()
        self._q = np.zeros(self.model.nq)
        self._joint_ids = animated_links(robot)
        self._pan_id = 4  # (x, y, heading, pan, tilt): the pan joint
        self._frame_id = self.model.getFrameId(robot.pointing_frame)
        self.farthest = _farthest(self.target_path, self.path_xy)
        #: Radius of the target sphere [m]: about 1/140 of its farthest
        #: distance (visible from the path), from 0.1 m to 1 m (the paper's).
        self.target_radius = float(np.clip(self.farthest / 140.0, 0.1, 1.0))
        #: The camera's frustum and the estimate (``for_run``, camera on).
        self.overlay: PerceptionOverlay | None = None
        #: ``t ->`` the base's world-from-base transform on a rolling base
        #: (``for_run``: ``Run.base_pose``); None: the base is level.
        self.base_pose: Callable[[float], np.ndarray] | None = None

    @classmethod
    def for_run(cls, robot: Robot, target: Target, run: Run) -> PointingScene:
        """The scene of a simulation run (its platform and target paths drawn).

        The run's own target (``run.target``, ``target_x/y/z``) wins over
        ``target`` when the run has one.
        """
        c = run.columns
        path = np.column_stack([c["x"], c["y"]])
        if run.target is None:
            scene = cls(robot, target, path)
        else:
            if "target_x" in c:
                points = np.column_stack([c[f"target_{a}"] for a in "xyz"])
            else:
                points = np.array([run.target(float(t)) for t in c["t"]])
            scene = cls(robot, run.target, path, points)
        scene.overlay = PerceptionOverlay.for_run(robot, run, scene.target_radius)
        scene.base_pose = run.base_pose
        return scene

    def visuals(self) -> list[tuple[str, mg.Geometry, np.ndarray, Sequence[float]]]:
        """``(node, geometry, placement in the node frame, rgba)`` per visual.

        Raises:
            RobotDescriptionError: See :func:`~.visuals.visual_objects`.
        """
        return visual_objects(self.robot, ROOT)

    def draw(self, vis: meshcat.Visualizer) -> None:
        """Create every object of the scene (static parts included)."""
        for node, shape, placement, rgba in self.visuals():
            vis[node].set_object(shape, material(rgba))
            vis[node].set_transform(placement)
        if isinstance(self.robot, PaperRobot):
            tip = self.robot.parameters.arm_length
            ray = vis[f"{ROOT}/robot/arm/ray"]
            ray.set_object(mg.Cylinder(RAY_LENGTH, 0.008), material(RAY_RGBA))
            ray.set_transform(translation(tip + 0.5 * RAY_LENGTH, 0, 0) @ Y_TO_X)
        else:
            ray = vis[f"{CAMERA_RAY}/line"]
            ray.set_object(mg.Cylinder(1.0, 0.006), material(RAY_RGBA))
            ray.set_transform(translation(0.5, 0, 0) @ Y_TO_X)
        reach = 1.0  # [m] scaled to the target's distance, or the paper's look:
        if not self.scaled_line:
            reach = 1.02 * (
                np.linalg.norm(self.target[:2] - self.path_xy, axis=1).max()
                + abs(self.target[2])
            )
        line = vis[f"{TO_TARGET}/line"]
        line.set_object(mg.Cylinder(reach, 0.005), material((0.1, 0.7, 0.2, 0.8)))
        line.set_transform(translation(0.5 * reach, 0, 0) @ Y_TO_X)
        vis[TARGET_NODE].set_object(
            mg.Sphere(self.target_radius), material(TARGET_RGBA)
        )
        vis[TARGET_NODE].set_transform(translation(*self.target))
        points = np.column_stack([self.path_xy, np.full(len(self.path_xy), 0.005)])
        vis[f"{ROOT}/path"].set_object(_polyline(points, 0x333333))
        if self.moving:
            vis[f"{ROOT}/target_path"].set_object(_polyline(self.target_path, 0xB040B0))
        ground = np.vstack([self.path_xy, self.target_path[:, :2]])
        vis[f"{ROOT}/ground"].set_object(ground_grid(ground))
        if self.overlay is not None:
            self.overlay.draw(vis)
        for fixed in ("/Grid", "/Axes"):  # the world slides under them
            vis[fixed].set_property("visible", False)

    def poses(self, q: np.ndarray, t: float = 0.0) -> dict[str, np.ndarray]:
        """World poses of the animated nodes at configuration q and time t.

        Scaled nodes (the lines that end at the target) carry their scale in
        the columns of the rotation part.
        """
        base = self._kinematics(q, t)
        out = {
            f"{ROOT}/robot/{link}": _carried(base, self.data.oMi[jid].homogeneous)
            for link, jid in self._joint_ids.items()
        }
        target = np.asarray(self.target_at(t), dtype=float)
        pivot = _carried(base, self.data.oMi[self._pan_id].homogeneous)[:3, 3]
        out[TO_TARGET] = _look_along(pivot, target - pivot)
        if self.scaled_line:
            out[TO_TARGET][:3, 0] *= np.linalg.norm(target - pivot)
        if not self.paper:
            frame = pin.updateFramePlacement(self.model, self.data, self._frame_id)
            placed = _carried(base, frame.homogeneous)
            axis = placed[:3, :3] @ self.robot.pointing_axis
            pose = _look_along(placed[:3, 3], axis)
            pose[:3, 0] *= np.linalg.norm(target - placed[:3, 3])
            out[CAMERA_RAY] = pose
        if self.moving:
            out[TARGET_NODE] = translation(*target)
        if self.overlay is not None:
            out.update(self.overlay.poses(q, target, t))
        return out

    def show(self, vis: meshcat.Visualizer, q: np.ndarray, t: float = 0.0) -> None:
        """Put the animated nodes and the camera at configuration q and time t."""
        for node, pose in self.poses(q, t).items():
            vis[node].set_transform(pose)
        centre, eye = self.camera([q], [t])
        vis[ROOT].set_transform(translation(*-centre[0]))
        vis[CAMERA].set_property("position", three_position(eye[0], centre[0]))
        self._set_far(vis, eye, [t])

    def camera(
        self,
        qs: Sequence[np.ndarray],
        times: Sequence[float] | np.ndarray,
        smooth: int = 1,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The point the camera looks at and its position at each (q, t) [m].

        :func:`~.camera.follow` of the base, the head and the target.
        """
        anchors = np.empty((len(times), 3, 3))
        for k, (q, t) in enumerate(zip(qs, times, strict=True)):
            base = self._kinematics(q, float(t))
            anchors[k, 0] = _carried(base, self.data.oMi[_HEADING].homogeneous)[:3, 3]
            anchors[k, 1] = _carried(base, self.data.oMi[_TILT].homogeneous)[:3, 3]
            anchors[k, 2] = self.target_at(float(t))
        return follow(anchors[:, 0], anchors[:, 1], anchors[:, 2], smooth)

    def _kinematics(self, q: np.ndarray, t: float) -> np.ndarray | None:
        """Forward kinematics at q; the base's pose to carry them by, if any.

        Level base: the FK at q itself (world poses), None returned. Rolling
        base: the FK with the base at the origin (x = y = heading = 0, the
        arm at q's pan and tilt) and ``base_pose(t)`` to move them by.
        """
        if self.base_pose is None:
            pin.forwardKinematics(
                self.model, self.data, self.robot.to_pinocchio(q, self._q)
            )
            return None
        local = np.array([0.0, 0.0, 0.0, q[3], q[4]])
        pin.forwardKinematics(
            self.model, self.data, self.robot.to_pinocchio(local, self._q)
        )
        return np.asarray(self.base_pose(t), dtype=float)

    def _set_far(
        self,
        vis: meshcat.Visualizer,
        eyes: np.ndarray,
        times: Sequence[float] | np.ndarray,
    ) -> None:
        """The far plane beyond the target from every camera position."""
        targets = np.array([self.target_at(float(t)) for t in times])
        reach = float(np.linalg.norm(targets - eyes, axis=1).max())
        vis[CAMERA].set_property("far", 2.0 * reach + 10.0)

    def animation(
        self,
        vis: meshcat.Visualizer,
        configuration: Callable[[float], np.ndarray],
        times: np.ndarray,
        frame_rate: float,
    ) -> Animation:
        """An animation with one frame per entry of ``times`` (k / frame_rate).

        The lines that end at the target get a ``scale`` track (meshcat's
        keyframes hold position and rotation only).
        """
        animation = Animation(default_framerate=frame_rate)
        scaled = {CAMERA_RAY} | ({TO_TARGET} if self.scaled_line else set())
        scaled |= self.overlay.scaled if self.overlay is not None else set()
        qs = [configuration(float(t)) for t in times]
        centres, eyes = self.camera(qs, times, smooth=max(1, round(frame_rate / 2)))
        self._set_far(vis, eyes, times)
        for frame, t in enumerate(times):
            with animation.at_frame(vis, frame) as keys:
                keys[ROOT].set_transform(translation(*-centres[frame]))
                position = three_position(eyes[frame], centres[frame])
                keys[CAMERA].set_property("position", "vector3", position)
                for node, pose in self.poses(qs[frame], float(t)).items():
                    if node in scaled:
                        scale = np.linalg.norm(pose[:3, :3], axis=0)
                        pose = pose.copy()
                        pose[:3, :3] /= scale
                        keys[node].set_property("scale", "vector3", scale.tolist())
                    keys[node].set_transform(pose)
        return animation


def _farthest(points: np.ndarray, path_xy: np.ndarray) -> float:
    """About the largest distance from a point to the ground path [m].

    The farthest corner of the path's bounding box from each point: memory
    and time linear in the samples (a run of an hour at 100 Hz is fine), at
    most the box's diagonal over the exact pairwise value.
    """
    low, high = path_xy.min(axis=0), path_xy.max(axis=0)
    corners = np.array(
        [[low[0], low[1]], [low[0], high[1]], [high[0], low[1]], [high[0], high[1]]]
    )
    farthest = 0.0
    for corner in corners:
        gaps = points - [corner[0], corner[1], 0.0]
        farthest = max(farthest, float(np.sqrt(np.max(np.sum(gaps * gaps, axis=1)))))
    return farthest


def _carried(base: np.ndarray | None, placement: np.ndarray) -> np.ndarray:
    """A placement of the FK in the world: as it is (None), or moved by base."""
    return placement.copy() if base is None else base @ placement


def _polyline(points: np.ndarray, color: int) -> mg.Line:
    return mg.Line(
        mg.PointsGeometry(np.asarray(points).T.astype(np.float32)),
        mg.LineBasicMaterial(color=color),
    )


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
