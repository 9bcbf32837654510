"""Physical parameters and joint limits, read from the URDF.

The single source of the numbers the rest of the package needs (Table 2 of
the paper and our documented choices; see ``robot_description/README.md``):
masses, inertias and joint limits from Pinocchio's model of the URDF, the
wheel geometry (R_w, b) from yourdfpy's view of the same file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..errors import ModelAssumptionError, RobotDescriptionError

if TYPE_CHECKING:
    import yourdfpy

__all__ = [
    "GEOMETRY_TOLERANCE",
    "JointLimits",
    "RobotParameters",
    "hand_model_problem",
    "joint_limits",
    "read_parameters",
    "require_limit_tag",
]

_WHEELS = ("wheel_left", "wheel_right")
#: Exact layout checks on URDF numbers [m] or [-].
GEOMETRY_TOLERANCE = 1e-12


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
        if name.endswith(("mass", "inertia")):
            return "kg" if name.endswith("mass") else "kg m^2"
        return "m/s^2" if name == "gravity" else "m"

    def as_dict(self) -> dict[str, float]:
        """Return the parameters as a plain ``{name: value}`` dictionary."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _joint_id(model: pin.Model, name: str) -> int:
    return int(model.getJointId(name))


def read_parameters(model: pin.Model, urdf: yourdfpy.URDF) -> RobotParameters:
    """Every physical parameter the package needs, from the URDF's models.

    Args:
        model: Pinocchio model of the URDF (masses, inertias, placements).
        urdf: yourdfpy view of the same file (wheel visuals).

    Returns:
        The parameters.

    Raises:
        RobotDescriptionError: If the arm tip or the wheels are misplaced.
    """
    platform = model.inertias[_joint_id(model, "platform_heading")]
    pan_link = model.inertias[_joint_id(model, "pan")]
    arm = model.inertias[_joint_id(model, "tilt")]
    tip = model.frames[model.getFrameId("arm_tip")]
    if tip.parentJoint != _joint_id(model, "tilt"):
        raise RobotDescriptionError("link 'arm_tip'", "must be fixed to link 'arm'")
    tip_offset = tip.placement.translation
    if not (
        tip_offset[0] > 0 and np.allclose(tip_offset[1:], 0.0, atol=GEOMETRY_TOLERANCE)
    ):
        raise RobotDescriptionError(
            "link 'arm_tip'", f"must lie on the arm's +x axis, found {list(tip_offset)}"
        )
    for link, body in (("platform", platform), ("pan_link", pan_link), ("arm", arm)):
        _require_physical(link, body)
    if not arm.lever[0] > 0.0:
        raise RobotDescriptionError(
            "link 'arm'",
            f"centre of mass C = {arm.lever[0]} m must be > 0 (out along the arm)",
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


def _require_physical(link: str, body: pin.Inertia) -> None:
    """A rigid body with positive mass and non-negative principal inertias.

    A zero principal inertia is allowed: the paper's thin arm has none about
    its axis.
    """
    if not (math.isfinite(body.mass) and body.mass > 0.0):
        raise RobotDescriptionError(
            f"link '{link}'",
            f"mass = {body.mass} kg; expected a finite mass > 0 "
            "(urdfdom drops an <inertial> it cannot parse, e.g. one with nan)",
        )
    moments = np.linalg.eigvalsh(body.inertia)
    if not (np.all(np.isfinite(moments)) and moments.min() >= -1e-15):
        raise RobotDescriptionError(
            f"link '{link}'",
            f"principal inertias {moments.tolist()} kg m^2; expected finite "
            "values >= 0",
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
        radius = float(visual.geometry.cylinder.radius)
        if not (math.isfinite(radius) and radius > 0.0):
            raise RobotDescriptionError(
                f"link 'platform' visual '{name}'",
                f"radius {radius} m; expected R_w > 0",
            )
        radii.append(radius)
    left, right = centres
    symmetric = (
        abs(left[0]) <= GEOMETRY_TOLERANCE
        and abs(right[0]) <= GEOMETRY_TOLERANCE
        and (abs(left[1] + right[1]) <= GEOMETRY_TOLERANCE and left[1] > 0)
    )
    if not symmetric or abs(radii[0] - radii[1]) > GEOMETRY_TOLERANCE:
        raise RobotDescriptionError(
            "link 'platform' wheels",
            "wheel_left/wheel_right must be equal and at (0, +-b/2): the platform "
            "reference point is the axle midpoint",
        )
    return radii[0], float(left[1] - right[1])


def require_limit_tag(urdf: yourdfpy.URDF, name: str) -> None:
    """Name a joint whose ``<limit>`` lacks effort or velocity.

    urdfdom (under Pinocchio) refuses such a file without saying where, so
    this runs first, on yourdfpy's parse.

    Raises:
        RobotDescriptionError: If the effort or velocity attribute is missing.
    """
    limit = urdf.joint_map[name].limit
    if limit is None or limit.effort is None or limit.velocity is None:
        raise RobotDescriptionError(
            f"joint '{name}'", "needs effort and velocity limits"
        )


def joint_limits(model: pin.Model, name: str) -> JointLimits:
    """Limits of joint ``name``, read from the Pinocchio model.

    Args:
        model: Pinocchio model of the URDF (``effortLimit``, ``velocityLimit``,
            position limits).
        name: Joint name.

    Returns:
        The limits; a continuous joint has infinite position limits.

    Raises:
        RobotDescriptionError: If the effort or velocity limit is not finite
            and positive, or the position limits are inverted.
    """
    joint = model.joints[_joint_id(model, name)]
    continuous = joint.nq == 2  # (cos, sin): unbounded revolute
    limits = JointLimits(
        lower=-math.inf if continuous else float(model.lowerPositionLimit[joint.idx_q]),
        upper=math.inf if continuous else float(model.upperPositionLimit[joint.idx_q]),
        velocity=float(model.velocityLimit[joint.idx_v]),
        effort=float(model.effortLimit[joint.idx_v]),
    )
    if not (0.0 < limits.velocity < math.inf and 0.0 < limits.effort < math.inf):
        raise RobotDescriptionError(
            f"joint '{name}'",
            f"velocity {limits.velocity} and effort {limits.effort} limits must be "
            "finite and > 0",
        )
    if not continuous and not limits.lower < limits.upper:
        raise RobotDescriptionError(
            f"joint '{name}'",
            f"lower limit {limits.lower} rad must be below the "
            f"upper limit {limits.upper} rad",
        )
    return limits


def hand_model_problem(model: pin.Model) -> ModelAssumptionError | None:
    """Check the mass layout the hand-derived arm model (Eqs. 14-17) assumes.

    The platform's own mass layout does not enter the arm's equations, so it
    is not checked here (it matters for the platform reactions, which come
    from Pinocchio for any layout).
    """
    checks = (
        ("pan", "link 'pan_link'", (0, 1), "centre of mass on the pan axis"),
        ("tilt", "link 'arm'", (1, 2), "centre of mass on the arm axis"),
    )
    for joint, element, axes, what in checks:
        lever = model.inertias[_joint_id(model, joint)].lever
        if not np.allclose(lever[list(axes)], 0.0, atol=GEOMETRY_TOLERANCE):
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
