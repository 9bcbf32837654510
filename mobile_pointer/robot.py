"""The robot model: one URDF, read by Pinocchio and yourdfpy.

:func:`load_robot` builds the Pinocchio model (and its visual geometry) and
the yourdfpy URDF from the same file, checks that the file describes the
5-DoF pan/tilt mobile manipulator this package expects, and reads every
physical parameter the rest of the code needs (Table 2 of the paper) into a
:class:`RobotParameters`. Nothing else in the package holds a physical
constant.

Configurations are ``q = (x, y, heading, pan, tilt)``; see
:mod:`mobile_pointer.configuration` for Pinocchio's 7-vector.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin
import yourdfpy

from .configuration import CONFIGURATION_NAMES, to_pinocchio
from .dynamics import (
    DYNAMICS_METHODS,
    AnalyticArmDynamics,
    PinocchioArmDynamics,
    validate_state,
)
from .errors import InvalidInputError, ModelAssumptionError, RobotDescriptionError

__all__ = [
    "ARM_JOINTS",
    "CONFIGURATION_NAMES",
    "PLATFORM_JOINTS",
    "JointLimits",
    "Robot",
    "RobotParameters",
    "default_urdf_path",
    "load_robot",
]

#: Prescribed platform joints.
PLATFORM_JOINTS = ("platform_x", "platform_y", "platform_heading")
#: Actuated arm joints (pan = theta_2, tilt = theta_3 of the paper).
ARM_JOINTS = ("pan", "tilt")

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
_WHEELS = ("wheel_left", "wheel_right")
_GEOMETRY_TOL = 1e-12  # [m] or [-]: exact layout checks on URDF numbers


@dataclass(frozen=True)
class JointLimits:
    """Limits of one arm joint, read from its URDF ``<limit>`` tag.

    Attributes:
        lower: Lower position limit [rad] (``-inf`` for a continuous joint).
        upper: Upper position limit [rad] (``+inf`` for a continuous joint).
        velocity: Maximum speed [rad/s].
        effort: Maximum torque [N m].
    """

    lower: float
    upper: float
    velocity: float
    effort: float


@dataclass(frozen=True)
class RobotParameters:
    """Physical parameters of the robot (Table 2 and our documented choices).

    All values come from the URDF (see ``robot_description/README.md``).

    Attributes:
        platform_mass: M_plat [kg].
        platform_yaw_inertia: I_plat, about the vertical through the platform
            centre of mass [kg m^2].
        pan_link_mass: M_1 [kg].
        pan_link_yaw_inertia: I_1, about the pan axis [kg m^2].
        arm_mass: M_2 [kg].
        arm_transverse_inertia: I_2, about both transverse axes through the
            arm's centre of mass [kg m^2].
        arm_axial_inertia: About the arm axis [kg m^2] (neglected by the paper).
        arm_com_distance: C, pivot to the arm's centre of mass [m].
        arm_length: l, pivot to the arm tip (D-H frame 5) [m].
        pivot_height: Height of the pan/tilt pivot above the platform
            reference point [m].
        track: b, distance between the two drive-wheel centres [m].
        wheel_radius: R_w [m].
        gravity: g, magnitude of the model's gravity [m/s^2].
    """

    platform_mass: float
    platform_yaw_inertia: float
    pan_link_mass: float
    pan_link_yaw_inertia: float
    arm_mass: float
    arm_transverse_inertia: float
    arm_axial_inertia: float
    arm_com_distance: float
    arm_length: float
    pivot_height: float
    track: float
    wheel_radius: float
    gravity: float

    @staticmethod
    def unit(name: str) -> str:
        """SI unit of the parameter called ``name``."""
        if name.endswith("mass"):
            return "kg"
        if name.endswith("inertia"):
            return "kg m^2"
        return "m/s^2" if name == "gravity" else "m"

    def as_dict(self) -> dict[str, float]:
        """Return the parameters as a plain ``{name: value}`` dictionary."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def default_urdf_path() -> Path:
    """Return the path of the package's URDF.

    A wheel carries ``robot_description/`` inside the package; a source
    checkout keeps it at the repository root.
    """
    here = Path(__file__).resolve().parent
    for candidate in (here / "robot_description", here.parent / "robot_description"):
        urdf = candidate / "mobile_pointer.urdf"
        if urdf.is_file():
            return urdf
    return here.parent / "robot_description" / "mobile_pointer.urdf"


class Robot:
    """The mobile manipulator, as read from one URDF file.

    Attributes:
        urdf_path: The file the robot was read from.
        urdf: The yourdfpy view of the file (structure, visuals, limits).
        model: Pinocchio model (nq = 7, nv = 5).
        data: Pinocchio data for :attr:`model`.
        visual_model: Pinocchio visual geometry model.
        parameters: Physical parameters read from the file.
        arm_limits: ``{"pan": JointLimits, "tilt": JointLimits}``.
    """

    def __init__(self, urdf_path: Path) -> None:
        self.urdf_path = Path(urdf_path)
        self.urdf = _load_yourdfpy(self.urdf_path)
        _check_structure(self.urdf)
        self.model = pin.buildModelFromUrdf(str(self.urdf_path))
        self.data = self.model.createData()
        self.visual_model = pin.buildGeomFromUrdf(
            self.model, str(self.urdf_path), pin.GeometryType.VISUAL
        )
        self.tip_frame_id = self.model.getFrameId("arm_tip")
        self.parameters = _read_parameters(self.model, self.urdf)
        self.arm_limits = {name: _joint_limits(self.urdf, name) for name in ARM_JOINTS}
        self._model_assumption_problem = _hand_model_problem(self.model)
        self._arm_dynamics: dict[str, object] = {}

    def __repr__(self) -> str:
        return f"Robot(urdf_path={str(self.urdf_path)!r})"

    @staticmethod
    def pinocchio_configuration(q: np.ndarray) -> np.ndarray:
        """Convert ``(x, y, heading, pan, tilt)`` to Pinocchio's 7-vector.

        Args:
            q: Configuration [m, m, rad, rad, rad], shape (5,).

        Returns:
            ``(x, y, cos heading, sin heading, cos pan, sin pan, tilt)``.
        """
        return to_pinocchio(q)

    def frame_in_world(self, q: np.ndarray, frame: str = "arm_tip") -> np.ndarray:
        """Pose of a URDF frame in the world, by Pinocchio forward kinematics.

        Args:
            q: Configuration ``(x, y, heading, pan, tilt)``, shape (5,).
            frame: Name of a URDF link or joint frame.

        Returns:
            Homogeneous transform, shape (4, 4).

        Raises:
            RobotDescriptionError: If the frame does not exist.
        """
        if not self.model.existFrame(frame):
            names = sorted({f.name for f in self.model.frames})
            raise RobotDescriptionError(frame, f"no such frame; frames are {names}")
        frame_id = self.model.getFrameId(frame)
        pin.framesForwardKinematics(
            self.model, self.data, self.pinocchio_configuration(q)
        )
        return self.data.oMf[frame_id].homogeneous.copy()

    def arm_dynamics(
        self,
        q: np.ndarray,
        v: np.ndarray,
        platform_acceleration: np.ndarray,
        method: str = "pinocchio",
    ) -> tuple[np.ndarray, np.ndarray]:
        """Arm inertia M_M and bias h_M with the platform prescribed (Eq. 14).

        ``M_M @ [pan_acc, tilt_acc] + h_M = [tau_pan, tau_tilt]``.

        Args:
            q: ``(x, y, heading, pan, tilt)`` [m, m, rad, rad, rad].
            v: Its time derivative [m/s, m/s, rad/s, rad/s, rad/s].
            platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)`` in the
                world [m/s^2, m/s^2, rad/s^2].
            method: ``"pinocchio"`` (CRBA and RNEA) or ``"analytic"`` (the
                hand-derived Eqs. 16-17, corrected).

        Returns:
            ``(M_M, h_M)``, shapes (2, 2) [kg m^2] and (2,) [N m].

        Raises:
            InvalidInputError: For a wrong shape, a non-finite entry or an
                unknown method.
            NonholonomicConstraintError: With ``"analytic"``, if the platform
                slides sideways.
            ModelAssumptionError: With ``"analytic"``, if the URDF's mass
                layout is not the one the hand-derived model assumes.
        """
        q, v, platform_acceleration = validate_state(q, v, platform_acceleration)
        return self.arm_dynamics_function(method)(q, v, platform_acceleration)

    def arm_dynamics_function(self, method: str = "pinocchio"):
        """The (cached) unchecked evaluator behind :meth:`arm_dynamics`.

        Args:
            method: One of ``DYNAMICS_METHODS``.

        Returns:
            A callable ``(q, v, platform_acceleration) -> (M_M, h_M)`` that does
            not validate its inputs (for hot loops).
        """
        if method not in DYNAMICS_METHODS:
            raise InvalidInputError("method", method, f"one of {DYNAMICS_METHODS}")
        if method not in self._arm_dynamics:
            if method == "analytic":
                self.require_hand_model()
                self._arm_dynamics[method] = AnalyticArmDynamics(self.parameters)
            else:
                self._arm_dynamics[method] = PinocchioArmDynamics(self.model)
        return self._arm_dynamics[method]

    def require_hand_model(self) -> None:
        """Raise if the URDF breaks an assumption of the hand-derived model.

        Raises:
            ModelAssumptionError: Naming the element and the assumption.
        """
        if self._model_assumption_problem is not None:
            raise self._model_assumption_problem


def load_robot(urdf_path: str | Path | None = None) -> Robot:
    """Load the mobile manipulator.

    Args:
        urdf_path: URDF file to read; the package's own robot by default.

    Returns:
        The robot, with Pinocchio and yourdfpy models of the same file.

    Raises:
        RobotDescriptionError: If the file is missing or unreadable, or a
            link or joint is missing or of the wrong type or axis.
    """
    return Robot(Path(urdf_path) if urdf_path is not None else default_urdf_path())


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
        if not np.allclose(joint.axis, axis, rtol=0.0, atol=_GEOMETRY_TOL):
            raise RobotDescriptionError(
                f"joint '{name}'", f"axis is {list(joint.axis)}, expected {list(axis)}"
            )
        origin = np.eye(4) if joint.origin is None else joint.origin
        if not np.allclose(origin[:3, :3], np.eye(3), rtol=0.0, atol=_GEOMETRY_TOL):
            raise RobotDescriptionError(f"joint '{name}'", "origin must not rotate")
        offset = origin[:3, 3]
        allowed = np.array([0.0, 0.0, offset[2]]) if name == "pan" else np.zeros(3)
        if not np.allclose(offset, allowed, rtol=0.0, atol=_GEOMETRY_TOL):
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


def _joint_id(model: pin.Model, name: str) -> int:
    return int(model.getJointId(name))


def _read_parameters(model: pin.Model, urdf: yourdfpy.URDF) -> RobotParameters:
    platform = model.inertias[_joint_id(model, "platform_heading")]
    pan_link = model.inertias[_joint_id(model, "pan")]
    arm = model.inertias[_joint_id(model, "tilt")]
    tip = model.frames[model.getFrameId("arm_tip")]
    if tip.parentJoint != _joint_id(model, "tilt"):
        raise RobotDescriptionError("link 'arm_tip'", "must be fixed to link 'arm'")
    tip_offset = tip.placement.translation
    if not (tip_offset[0] > 0 and np.allclose(tip_offset[1:], 0.0, atol=_GEOMETRY_TOL)):
        raise RobotDescriptionError(
            "link 'arm_tip'", f"must lie on the arm's +x axis, found {list(tip_offset)}"
        )
    wheel_radius, track = _wheel_geometry(urdf)
    return RobotParameters(
        platform_mass=float(platform.mass),
        platform_yaw_inertia=float(platform.inertia[2, 2]),
        pan_link_mass=float(pan_link.mass),
        pan_link_yaw_inertia=float(pan_link.inertia[2, 2]),
        arm_mass=float(arm.mass),
        arm_transverse_inertia=float(arm.inertia[1, 1]),
        arm_axial_inertia=float(arm.inertia[0, 0]),
        arm_com_distance=float(arm.lever[0]),
        arm_length=float(tip_offset[0]),
        pivot_height=float(
            model.jointPlacements[_joint_id(model, "pan")].translation[2]
        ),
        track=track,
        wheel_radius=wheel_radius,
        gravity=float(np.linalg.norm(model.gravity.linear)),
    )


def _wheel_geometry(urdf: yourdfpy.URDF) -> tuple[float, float]:
    """Return (R_w, b) from the drive-wheel visuals of link ``platform``."""
    visuals = {v.name: v for v in urdf.link_map["platform"].visuals}
    centres, radii = [], []
    for name in _WHEELS:
        visual = visuals.get(name)
        if visual is None or visual.geometry.cylinder is None:
            raise RobotDescriptionError(
                f"link 'platform' visual '{name}'",
                "missing or not a cylinder (R_w and b are read from it)",
            )
        origin = np.eye(4) if visual.origin is None else visual.origin
        if not np.allclose(np.abs(origin[:3, 2]), [0.0, 1.0, 0.0], atol=1e-9):
            raise RobotDescriptionError(
                f"link 'platform' visual '{name}'", "wheel axis must be along y"
            )
        centres.append(origin[:3, 3])
        radii.append(float(visual.geometry.cylinder.radius))
    left, right = centres
    symmetric = (
        abs(left[0]) <= _GEOMETRY_TOL
        and abs(right[0]) <= _GEOMETRY_TOL
        and (abs(left[1] + right[1]) <= _GEOMETRY_TOL and left[1] > 0)
    )
    if not symmetric or abs(radii[0] - radii[1]) > _GEOMETRY_TOL:
        raise RobotDescriptionError(
            "link 'platform' wheels",
            "wheel_left/wheel_right must be equal and at (0, +-b/2): the platform "
            "reference point is the axle midpoint",
        )
    return radii[0], float(left[1] - right[1])


def _joint_limits(urdf: yourdfpy.URDF, name: str) -> JointLimits:
    joint = urdf.joint_map[name]
    limit = joint.limit
    if limit is None or limit.effort is None or limit.velocity is None:
        raise RobotDescriptionError(
            f"joint '{name}'", "needs effort and velocity limits"
        )
    continuous = joint.type == "continuous"
    return JointLimits(
        lower=-math.inf if continuous else float(limit.lower),
        upper=math.inf if continuous else float(limit.upper),
        velocity=float(limit.velocity),
        effort=float(limit.effort),
    )


def _hand_model_problem(model: pin.Model) -> ModelAssumptionError | None:
    """Check the mass layout the hand-derived model (Eqs. 10-17) assumes."""
    checks = (
        (
            "platform_heading",
            "link 'platform'",
            (0, 1),
            "centre of mass on the vertical through the reference point",
        ),
        ("pan", "link 'pan_link'", (0, 1), "centre of mass on the pan axis"),
        ("tilt", "link 'arm'", (1, 2), "centre of mass on the arm axis"),
    )
    for joint, element, axes, what in checks:
        lever = model.inertias[_joint_id(model, joint)].lever
        if not np.allclose(lever[list(axes)], 0.0, atol=_GEOMETRY_TOL):
            return ModelAssumptionError(
                element, f"needs its {what}; lever {list(lever)}"
            )
    arm_inertia = model.inertias[_joint_id(model, "tilt")].inertia
    off_diagonal = arm_inertia - np.diag(np.diag(arm_inertia))
    if not np.allclose(off_diagonal, 0.0, atol=1e-15) or not math.isclose(
        arm_inertia[1, 1], arm_inertia[2, 2], rel_tol=1e-12
    ):
        return ModelAssumptionError(
            "link 'arm'",
            "needs a symmetric cross-section: diagonal inertia, iyy == izz",
        )
    return None
