"""The paper's robot: one URDF, read by Pinocchio and yourdfpy.

:class:`PaperRobot` builds the Pinocchio model and visual geometry and the
yourdfpy URDF from one file, checks that it describes the 5-DoF pan/tilt
mobile manipulator of the paper, and reads every physical parameter and
limit. Nothing else in the package holds a physical constant.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin

from ..errors import RobotDescriptionError
from ..values import ARM_JOINTS, Joints
from .base import Robot
from .configuration import to_pinocchio
from .parameters import (
    GEOMETRY_TOLERANCE,
    hand_model_problem,
    joint_limits,
    read_parameters,
    require_limit_tag,
)

if TYPE_CHECKING:
    import yourdfpy

__all__ = ["PaperRobot", "default_urdf_path"]

# (joint, URDF type, axis in its parent frame). The kinematics of this package
# (pointing IK, D-H chain, hand-derived dynamics) is written for this layout.
_EXPECTED_JOINTS = (
    ("platform_x", "prismatic", (1.0, 0.0, 0.0)),
    ("platform_y", "prismatic", (0.0, 1.0, 0.0)),
    ("platform_heading", "continuous", (0.0, 0.0, 1.0)),
    ("pan", "continuous", (0.0, 0.0, 1.0)),
    ("tilt", "revolute", (0.0, -1.0, 0.0)),
)
_EXPECTED_LINKS = ("world", "platform", "pan_link", "arm", "arm_tip")


def default_urdf_path() -> Path:
    """Return the path of the package's URDF.

    A wheel carries ``robot_description/`` inside the package; a source
    checkout keeps it at the repository root.
    """
    package = Path(__file__).resolve().parents[1]
    for candidate in (package, package.parent):
        urdf = candidate / "robot_description" / "mobile_pointer.urdf"
        if urdf.is_file():
            return urdf
    return package.parent / "robot_description" / "mobile_pointer.urdf"


class PaperRobot(Robot):
    """The paper's mobile manipulator, as read from one URDF file.

    Its pan and tilt axes meet at a pivot above the platform's reference
    point, so the pointing IK has the closed form of Eq. 6 and the
    hand-derived model of Eqs. 14-17 applies.

    Args:
        urdf_path: A URDF laid out like ``robot_description/mobile_pointer.urdf``.

    Attributes:
        urdf: The yourdfpy view of the file (structure, visuals, limits).
        parameters: Physical parameters read from the file.
        pivot_height: The pivot above the platform's reference point [m].

    Raises:
        RobotDescriptionError: If the file is missing or unreadable, or a
            link or joint is missing or of the wrong type or axis.
    """

    closed_form_pointing = True

    def __init__(self, urdf_path: Path) -> None:
        self.urdf_path = Path(urdf_path)
        self.urdf = _load_yourdfpy(self.urdf_path)
        _check_structure(self.urdf)
        for name in ARM_JOINTS:
            require_limit_tag(self.urdf, name)
        try:  # Pinocchio and coal raise bare ValueErrors naming no element
            self.model, self.visual_model = pin.buildModelsFromUrdf(
                str(self.urdf_path), geometry_types=[pin.GeometryType.VISUAL]
            )
        except (ValueError, RuntimeError) as exc:
            raise RobotDescriptionError(
                str(self.urdf_path), f"Pinocchio cannot build it: {exc}"
            ) from None
        self.name = "paper"
        self.arm_joints = Joints(*ARM_JOINTS)  # the URDF names them so
        self.arm_limits = Joints(*(joint_limits(self.model, n) for n in ARM_JOINTS))
        self.data = self.model.createData()
        self.parameters = read_parameters(self.model, self.urdf)
        self.pivot_height = self.parameters.pivot_height
        self.wheel_radius = self.parameters.wheel_radius
        self.track = self.parameters.track
        self.wheel_speed_limit = None
        self.pointing_frame = "arm_tip"
        self.pointing_axis = np.array([1.0, 0.0, 0.0])
        self._model_assumption_problem: RobotDescriptionError | None = (
            hand_model_problem(self.model)
        )

    def __repr__(self) -> str:
        return f"PaperRobot(urdf_path={str(self.urdf_path)!r})"

    def to_pinocchio(
        self, q: Sequence[float] | np.ndarray, out: np.ndarray | None = None
    ) -> np.ndarray:
        """``(x, y, heading, pan, tilt)`` as this model's configuration.

        Args:
            q: Configuration, 5 numbers [m, m, rad, rad, rad].
            out: Optional array of shape (nq,) to write into.
        """
        return to_pinocchio(q, out)

    def require_hand_model(self) -> None:
        """Raise if the URDF breaks an assumption of the hand-derived model."""
        if self._model_assumption_problem is not None:
            raise self._model_assumption_problem


def _load_yourdfpy(path: Path) -> yourdfpy.URDF:
    if not path.is_file():
        raise RobotDescriptionError(str(path), "URDF file not found")
    # yourdfpy recovers silently from broken XML: parse strictly first, and
    # name missing elements before its own, less specific, errors.
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError as exc:
        raise RobotDescriptionError(str(path), f"not well-formed XML: {exc}") from None
    for tag, expected in (
        ("link", _EXPECTED_LINKS),
        ("joint", [j[0] for j in _EXPECTED_JOINTS]),
    ):
        present = sorted(e.get("name", "") for e in root.iter(tag))
        for name in expected:
            if name not in present:
                raise RobotDescriptionError(
                    f"{tag} '{name}'", f"missing in {path}; {tag}s are {present}"
                )
    import yourdfpy

    try:
        return yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    except Exception as exc:  # yourdfpy raises many types on bad URDF
        raise RobotDescriptionError(str(path), f"cannot read URDF: {exc}") from exc


def _check_structure(urdf: yourdfpy.URDF) -> None:
    for name, joint_type, axis in _EXPECTED_JOINTS:
        joint = urdf.joint_map[name]
        if joint.type != joint_type:
            raise RobotDescriptionError(
                f"joint '{name}'", f"type is '{joint.type}', expected '{joint_type}'"
            )
        if not np.allclose(joint.axis, axis, rtol=0.0, atol=GEOMETRY_TOLERANCE):
            raise RobotDescriptionError(
                f"joint '{name}'", f"axis is {list(joint.axis)}, expected {list(axis)}"
            )
        origin = np.eye(4) if joint.origin is None else joint.origin
        if not np.allclose(
            origin[:3, :3], np.eye(3), rtol=0.0, atol=GEOMETRY_TOLERANCE
        ):
            raise RobotDescriptionError(f"joint '{name}'", "origin must not rotate")
        offset = origin[:3, 3]
        allowed = np.array([0.0, 0.0, offset[2]]) if name == "pan" else np.zeros(3)
        if not np.allclose(offset, allowed, rtol=0.0, atol=GEOMETRY_TOLERANCE):
            where = (
                "straight above the platform reference point"
                if name == "pan"
                else (
                    "at its parent's origin (the pan and tilt axes meet at the pivot)"
                    if name == "tilt"
                    else "at its parent's origin"
                )
            )
            raise RobotDescriptionError(
                f"joint '{name}'", f"origin xyz {list(offset)} must be {where}"
            )
