"""A real robot's pan/tilt head on a prescribed planar base (TIAGo, PR2, yours).

The URDF is read by Pinocchio with its visual meshes; every joint but the
head's two is held at the config's posture (``pinocchio.buildReducedModel``),
and the result is put on three prescribed joints ``platform_x``,
``platform_y``, ``platform_heading`` (``pinocchio.appendModel``), so the
model has the paper robot's layout: v = (x', y', heading', pan', tilt').
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
import yourdfpy

from ..errors import ModelAssumptionError, RobotDescriptionError
from ..values import Joints
from .base import Robot
from .parameters import joint_limits
from .spec import RobotSpec, load_spec

__all__ = ["HeadRobot", "load_head_robot"]


def _base_model() -> tuple[pin.Model, int]:
    """Three massless prescribed joints and a frame on the last one."""
    base = pin.Model()
    parent = 0
    for name, joint in (
        ("platform_x", pin.JointModelPX()),
        ("platform_y", pin.JointModelPY()),
        ("platform_heading", pin.JointModelRUBZ()),
    ):
        parent = base.addJoint(parent, joint, pin.SE3.Identity(), name)
        base.appendBodyToJoint(parent, pin.Inertia.Zero(), pin.SE3.Identity())
    frame = base.addFrame(
        pin.Frame("platform", parent, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME)
    )
    return base, frame


class HeadRobot(Robot):
    """A pan/tilt head on a wheeled base, built from a :class:`RobotSpec`.

    Args:
        spec: The robot's config.

    Raises:
        RobotDescriptionError: Naming a joint or frame that does not exist, a
            tilt axis parallel to the pan axis, or unreadable wheels.
    """

    def __init__(self, spec: RobotSpec) -> None:
        self.spec = spec
        self.name = spec.name
        self.urdf_path = Path(spec.urdf)
        self.urdf = yourdfpy.URDF.load(
            str(spec.urdf), build_scene_graph=False, load_meshes=False
        )
        try:
            full, visual = pin.buildModelsFromUrdf(
                str(spec.urdf),
                package_dirs=list(spec.package_dirs),
                geometry_types=[pin.GeometryType.VISUAL],
            )
        except (ValueError, RuntimeError) as exc:
            raise RobotDescriptionError(
                str(spec.urdf), f"Pinocchio cannot build it: {exc}"
            ) from None
        where = spec.source or spec.name
        for key in ("pan_joint", "tilt_joint"):
            joint = getattr(spec, key)
            if not full.existJointName(joint):
                movable = sorted(n for n in full.names[1:])
                raise RobotDescriptionError(
                    f"{where}: {key}", f"no joint '{joint}'; joints are {movable}"
                )
        for joint in spec.posture:
            if not full.existJointName(joint):
                raise RobotDescriptionError(
                    f"{where}: posture.{joint}", "no such joint"
                )
        if not full.existFrame(spec.pointing_frame):
            raise RobotDescriptionError(
                f"{where}: pointing_frame", f"no frame '{spec.pointing_frame}'"
            )
        root = full.frames[1].name if full.nframes > 1 else ""
        if spec.base_link != root:
            raise RobotDescriptionError(
                f"{where}: base_link",
                f"'{spec.base_link}' must be the URDF's root link '{root}'",
            )
        posture = pin.neutral(full)
        for joint, value in spec.posture.items():
            posture[full.joints[full.getJointId(joint)].idx_q] = value
        self._check_axes(full, posture, where)
        self.wheel_radius, self.track = self._wheels(full, posture, where)
        self.wheel_speed_limit = (
            min(
                float(full.velocityLimit[full.joints[full.getJointId(w)].idx_v])
                for w in spec.wheels
            )
            if spec.wheels
            else None
        )
        keep = {spec.pan_joint, spec.tilt_joint}
        locked = [j for j in range(1, full.njoints) if full.names[j] not in keep]
        reduced, (reduced_visual,) = pin.buildReducedModel(
            full, [visual], locked, posture
        )
        base, frame = _base_model()
        self.model, self.visual_model = pin.appendModel(
            base,
            reduced,
            pin.GeometryModel(),
            reduced_visual,
            frame,
            pin.SE3.Identity(),
        )
        self.data = self.model.createData()
        names = list(self.model.names)
        if names[4:] != [spec.pan_joint, spec.tilt_joint]:
            raise RobotDescriptionError(
                f"{where}: tilt_joint",
                f"'{spec.tilt_joint}' must be a child of the pan joint",
            )
        self.arm_joints = Joints(spec.pan_joint, spec.tilt_joint)
        self.arm_limits = Joints(
            joint_limits(self.model, spec.pan_joint),
            joint_limits(self.model, spec.tilt_joint),
        )
        self.pointing_frame = spec.pointing_frame
        self.pointing_axis = np.array(spec.pointing_axis)
        self._pan_continuous = self.model.joints[4].nq == 2

    def __repr__(self) -> str:
        return f"HeadRobot(name={self.name!r}, urdf={str(self.urdf_path)!r})"

    def to_pinocchio(
        self, q: Sequence[float] | np.ndarray, out: np.ndarray | None = None
    ) -> np.ndarray:
        """``(x, y, heading, pan, tilt)`` as this model's configuration."""
        qp = np.empty(self.model.nq) if out is None else out
        qp[0] = q[0]
        qp[1] = q[1]
        qp[2] = math.cos(q[2])
        qp[3] = math.sin(q[2])
        if self._pan_continuous:
            qp[4] = math.cos(q[3])
            qp[5] = math.sin(q[3])
            qp[6] = q[4]
        else:
            qp[4] = q[3]
            qp[5] = q[4]
        return qp

    def require_hand_model(self) -> None:
        """A real head is never the paper's: always raises.

        Raises:
            ModelAssumptionError: The hand-derived model is the paper robot's.
        """
        raise ModelAssumptionError(
            self.name, "the hand-derived model (Eqs. 14-17) is the paper robot's only"
        )

    def _check_axes(self, full: pin.Model, posture: np.ndarray, where: str) -> None:
        data = full.createData()
        pin.forwardKinematics(full, data, posture)
        axes = []
        for joint in (self.spec.pan_joint, self.spec.tilt_joint):
            jid = full.getJointId(joint)
            motion = full.joints[jid].shortname()
            local = {"X": 0, "Y": 1, "Z": 2}.get(motion[-1])
            if not motion.startswith("JointModelR") or local is None:
                raise RobotDescriptionError(
                    f"{where}: {joint}", f"a revolute joint is needed, got {motion}"
                )
            axes.append(data.oMi[jid].rotation[:, local])
        if np.linalg.norm(np.cross(*axes)) < 1e-6:
            raise RobotDescriptionError(
                f"{where}: tilt_joint",
                f"'{self.spec.tilt_joint}' turns about the pan axis's direction",
            )

    def _wheels(
        self, full: pin.Model, posture: np.ndarray, where: str
    ) -> tuple[float, float]:
        spec = self.spec
        if spec.wheel_radius is not None and spec.track is not None:
            return spec.wheel_radius, spec.track
        data = full.createData()
        pin.forwardKinematics(full, data, posture)
        centres, radii = [], []
        for joint in spec.wheels:
            if not full.existJointName(joint):
                raise RobotDescriptionError(f"{where}: wheels", f"no joint '{joint}'")
            centres.append(data.oMi[full.getJointId(joint)].translation)
            child = self.urdf.joint_map[joint].child
            cylinders = [
                c.geometry.cylinder.radius
                for c in self.urdf.link_map[child].collisions
                + self.urdf.link_map[child].visuals
                if c.geometry.cylinder is not None
            ]
            if not cylinders:
                raise RobotDescriptionError(
                    f"{where}: wheels",
                    f"link '{child}' has no cylinder; give wheel_radius",
                )
            radii.append(float(cylinders[0]))
        track = float(abs(centres[0][1] - centres[1][1]))
        return spec.wheel_radius or radii[0], spec.track or track


def load_head_robot(name_or_path: str | Path) -> HeadRobot:
    """A robot from a shipped config name or a TOML config file."""
    return HeadRobot(load_spec(name_or_path))
