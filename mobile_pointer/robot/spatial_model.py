"""A robot's head on a free-flying base: the model for a base moving in 3-D.

:attr:`Robot.model <mobile_pointer.robot.Robot.model>` puts the head on
three planar joints (x, y, heading). :func:`free_flyer_model` puts the same
pan and tilt subtree (joints, placements from the base frame, inertias,
frames) on one free-flyer joint instead, so that any rigid motion of the
base, rolling and pitching included, can be imposed on it. Its base body is
massless: the model holds the arm only.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..errors import RobotDescriptionError
from .configuration import PLATFORM_JOINTS

__all__ = ["ARM_JOINT_IDS", "BASE_JOINT", "free_flyer_model"]

#: Name of the free-flyer joint of :func:`free_flyer_model`.
BASE_JOINT = "base"
#: Joint ids of pan and tilt in a robot's planar model.
ARM_JOINT_IDS = (4, 5)
_HEADING_JOINT = 3  # its frame is the base frame


def free_flyer_model(planar: pin.Model) -> pin.Model:
    """The arm of a robot's planar model, carried by a free-flyer joint.

    The free-flyer's frame is the planar model's heading-joint frame (the
    base frame: origin at the platform's reference point, x forward, z up).
    Joints 2 and 3 are the planar model's pan and tilt with the same joint
    models, placements, inertias, limits and armature, and every frame
    carried by the heading, pan or tilt joint is copied (inertia not added
    twice). Velocity layout: ``v = (base linear, base angular, pan', tilt')``,
    nv = 8; gravity as in the planar model.

    Args:
        planar: A robot's model: joints ``platform_x``, ``platform_y``,
            ``platform_heading`` at the identity, then pan and tilt in a
            chain (``Robot.model``).

    Returns:
        The new model; its free-flyer body has no mass.

    Raises:
        RobotDescriptionError: If ``planar`` is not laid out so.
    """
    _check_layout(planar)
    model = pin.Model()
    model.name = f"{planar.name}_free_flyer"
    model.gravity = pin.Motion(planar.gravity.vector.copy())
    base = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), BASE_JOINT)
    model.appendBodyToJoint(base, pin.Inertia.Zero(), pin.SE3.Identity())
    new_id = {_HEADING_JOINT: base}
    armature = np.zeros(6 + 2)
    for old in ARM_JOINT_IDS:
        joint = planar.joints[old]
        q, v = slice(joint.idx_q, joint.idx_q + joint.nq), joint.idx_v
        new_id[old] = model.addJoint(
            new_id[planar.parents[old]],
            joint,
            planar.jointPlacements[old],
            planar.names[old],
            planar.effortLimit[v : v + 1],
            planar.velocityLimit[v : v + 1],
            planar.lowerPositionLimit[q],
            planar.upperPositionLimit[q],
        )
        model.appendBodyToJoint(new_id[old], planar.inertias[old], pin.SE3.Identity())
        armature[model.joints[new_id[old]].idx_v] = planar.armature[v]
    model.armature = armature
    _copy_frames(planar, model, new_id)
    return model


def _check_layout(planar: pin.Model) -> None:
    names = tuple(planar.names)
    if names[1:4] != PLATFORM_JOINTS or planar.njoints != 6 or planar.nv != 5:
        raise RobotDescriptionError(
            planar.name,
            f"a robot's model is {PLATFORM_JOINTS} then pan and tilt; got {names[1:]}",
        )
    for j in range(1, 4):
        if not planar.jointPlacements[j].isIdentity(1e-12):
            raise RobotDescriptionError(
                planar.names[j], "a platform joint must sit at its parent's origin"
            )
    for j in ARM_JOINT_IDS:
        joint = planar.joints[j]
        if planar.parents[j] != j - 1 or joint.nv != 1 or joint.nq not in (1, 2):
            raise RobotDescriptionError(
                planar.names[j],
                "pan and tilt must be one-coordinate joints in a chain on the base",
            )


def _copy_frames(planar: pin.Model, model: pin.Model, new_id: dict[int, int]) -> None:
    """Copy the frames carried by the base, pan and tilt joints."""
    new_frame: dict[int, int] = {}
    for index, frame in enumerate(planar.frames):
        if frame.parentJoint not in new_id or model.existFrame(frame.name, frame.type):
            continue
        copy = pin.Frame(
            frame.name,
            new_id[frame.parentJoint],
            new_frame.get(frame.parentFrame, 0),
            frame.placement,
            frame.type,
            frame.inertia,
        )
        new_frame[index] = model.addFrame(copy, False)  # bodies already hold it
