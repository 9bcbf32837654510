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
from typing import TYPE_CHECKING
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin

from ..errors import ModelAssumptionError, RobotDescriptionError
from ..values import Joints
from .base import Robot
from .parameters import joint_limits
from .spec import RobotSpec, load_spec

if TYPE_CHECKING:
    import yourdfpy

__all__ = ["MAX_PAN_TILT", "HeadRobot", "load_head_robot"]

#: Largest angle between the pan axis and the vertical [rad] (30 degrees): a
#: head pans about the near vertical (the IK starts from the target's azimuth).
MAX_PAN_TILT = math.radians(30.0)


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
        self.urdf = _read_urdf(self.urdf_path)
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
            self._require_moving(full, getattr(spec, key), f"{where}: {key}")
        for joint in spec.posture:
            self._require_moving(full, joint, f"{where}: posture.{joint}")
        if not full.existFrame(spec.pointing_frame):
            raise RobotDescriptionError(
                f"{where}: pointing_frame", f"no frame '{spec.pointing_frame}'"
            )
        self._check_chain(full, where)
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

    def _require_moving(self, full: pin.Model, joint: str, key: str) -> None:
        """``joint`` is one of the URDF's moving joints (fixed ones are frames)."""
        if full.existJointName(joint):
            return
        urdf_joint = self.urdf.joint_map.get(joint)
        if urdf_joint is not None:
            raise RobotDescriptionError(
                key, f"'{joint}' is a {urdf_joint.type} joint, not a moving one"
            )
        movable = sorted(n for n in full.names[1:])
        raise RobotDescriptionError(key, f"no joint '{joint}'; joints are {movable}")

    def _check_chain(self, full: pin.Model, where: str) -> None:
        """Tilt rides on pan, and the pointing frame on tilt."""
        pan = full.getJointId(self.spec.pan_joint)
        tilt = full.getJointId(self.spec.tilt_joint)
        if pan not in _ancestors(full, tilt):
            raise RobotDescriptionError(
                f"{where}: tilt_joint",
                f"'{self.spec.tilt_joint}' must be moved by the pan joint "
                f"'{self.spec.pan_joint}' (a joint below it in the URDF's tree)",
            )
        frame = full.frames[full.getFrameId(self.spec.pointing_frame)]
        if tilt not in (frame.parentJoint, *_ancestors(full, frame.parentJoint)):
            raise RobotDescriptionError(
                f"{where}: pointing_frame",
                f"'{self.spec.pointing_frame}' must be moved by the tilt joint "
                f"'{self.spec.tilt_joint}' (on a link below it)",
            )

    def _check_axes(self, full: pin.Model, posture: np.ndarray, where: str) -> None:
        """Both joints revolute (any axis), pan near the vertical, tilt across it."""
        data = full.createData()
        pin.forwardKinematics(full, data, posture)
        axes = []
        for key in ("pan_joint", "tilt_joint"):
            joint = getattr(self.spec, key)
            jid = full.getJointId(joint)
            subspace = np.asarray(data.joints[jid].S).reshape(6, -1)  # (v; w) x nv
            linear, angular = subspace[:3, :], subspace[3:, :]
            if subspace.shape[1] != 1 or np.linalg.norm(linear) > 1e-12:
                raise RobotDescriptionError(
                    f"{where}: {key}",
                    f"'{joint}' must be revolute (one axis of rotation), got "
                    f"{full.joints[jid].shortname()}",
                )
            axis = data.oMi[jid].rotation @ angular[:, 0]
            axes.append(axis / np.linalg.norm(axis))
        pan, tilt = axes
        if abs(pan[2]) < math.cos(MAX_PAN_TILT):
            raise RobotDescriptionError(
                f"{where}: pan_joint",
                f"'{self.spec.pan_joint}' turns about {np.round(pan, 3).tolist()}, "
                f"more than {math.degrees(MAX_PAN_TILT):g} degrees from the "
                "vertical: a pan joint turns about the (near) vertical",
            )
        if np.linalg.norm(np.cross(pan, tilt)) < 1e-6:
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
            self._require_moving(full, joint, f"{where}: wheels")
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


def _ancestors(model: pin.Model, joint: int) -> list[int]:
    """The joints above ``joint`` in the model's tree, nearest first."""
    out = []
    while joint > 0:
        joint = model.parents[joint]
        out.append(joint)
    return out


def _read_urdf(path: Path) -> yourdfpy.URDF:
    """Yourdfpy's view of a URDF, read strictly (it forgives broken XML)."""
    try:
        root = ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError, ValueError) as exc:
        raise RobotDescriptionError(str(path), f"not a URDF (XML): {exc}") from None
    if root.tag != "robot":
        raise RobotDescriptionError(
            str(path), f"not a URDF: its root element is <{root.tag}>, not <robot>"
        )
    import yourdfpy

    try:
        return yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False)
    except Exception as exc:  # yourdfpy raises many types on a bad URDF
        raise RobotDescriptionError(str(path), f"cannot read the URDF: {exc}") from None


def load_head_robot(name_or_path: str | Path) -> HeadRobot:
    """A robot from a shipped config name or a TOML config file."""
    return HeadRobot(load_spec(name_or_path))
