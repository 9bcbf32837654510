"""Wrong models: a controller's scaled copy and a plant with a payload.

Both return a new ``pinocchio.Model``; the robot's own model is untouched.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from ..values import ARM_JOINTS

__all__ = ["scaled_arm_model", "with_payload"]


def scaled_arm_model(
    model: pin.Model,
    mass_scale: Sequence[float],
    inertia_scale: Sequence[float],
    joints: Sequence[str] = ARM_JOINTS,
) -> pin.Model:
    """A copy with the pan and tilt links' masses and inertias scaled.

    The centres of mass stay where they are; ``mass_scale`` multiplies each
    link's mass, ``inertia_scale`` its rotational inertia about its centre of
    mass.

    Args:
        model: The robot's model.
        mass_scale: Pan and tilt mass factors.
        inertia_scale: Pan and tilt rotational-inertia factors.
        joints: The pan and tilt joints' names in the model
            (``robot.arm_joints``).

    Returns:
        The scaled copy.
    """
    scaled = pin.Model(model)
    for k, joint in enumerate(joints):
        jid = scaled.getJointId(joint)
        body = scaled.inertias[jid]
        scaled.inertias[jid] = pin.Inertia(
            body.mass * mass_scale[k],
            np.array(body.lever),
            np.array(body.inertia) * inertia_scale[k],
        )
    return scaled


def with_payload(
    model: pin.Model,
    mass: float,
    distance: float,
    tilt_joint: str = "tilt",
    direction: Sequence[float] | np.ndarray = (1.0, 0.0, 0.0),
) -> pin.Model:
    """A copy with a point mass on the arm (the tilt joint's body).

    Args:
        model: The robot's model.
        mass: Payload [kg] (0 returns an unchanged copy).
        distance: From the tilt joint's origin along ``direction`` [m].
        tilt_joint: The tilt joint's name in the model.
        direction: Unit vector in the tilt joint's frame: the pointing axis
            (the paper robot's arm is the tilt frame's x).

    Returns:
        The copy.
    """
    loaded = pin.Model(model)
    if mass > 0.0:
        jid = loaded.getJointId(tilt_joint)
        lever = distance * np.asarray(direction, dtype=float)
        point = pin.Inertia(mass, lever, np.zeros((3, 3)))
        loaded.inertias[jid] = loaded.inertias[jid] + point
    return loaded
