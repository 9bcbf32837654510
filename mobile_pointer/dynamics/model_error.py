"""Wrong models: a controller's scaled copy and a plant with a payload.

Both return a new ``pinocchio.Model``; the robot's own model is untouched.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

__all__ = ["scaled_arm_model", "with_payload"]


def scaled_arm_model(
    model: pin.Model,
    mass_scale: Sequence[float],
    inertia_scale: Sequence[float],
) -> pin.Model:
    """A copy with the pan and tilt links' masses and inertias scaled.

    The centres of mass stay where they are; ``mass_scale`` multiplies each
    link's mass, ``inertia_scale`` its rotational inertia about its centre of
    mass.

    Args:
        model: The robot's model (joints named ``"pan"`` and ``"tilt"``).
        mass_scale: Pan and tilt mass factors.
        inertia_scale: Pan and tilt rotational-inertia factors.

    Returns:
        The scaled copy.
    """
    scaled = pin.Model(model)
    for k, joint in enumerate(("pan", "tilt")):
        jid = scaled.getJointId(joint)
        body = scaled.inertias[jid]
        scaled.inertias[jid] = pin.Inertia(
            body.mass * mass_scale[k],
            np.array(body.lever),
            np.array(body.inertia) * inertia_scale[k],
        )
    return scaled


def with_payload(model: pin.Model, mass: float, distance: float) -> pin.Model:
    """A copy with a point mass on the arm (the tilt link).

    Args:
        model: The robot's model.
        mass: Payload [kg] (0 returns an unchanged copy).
        distance: From the tilt axis along the arm (the tilt frame's x) [m].

    Returns:
        The copy.
    """
    loaded = pin.Model(model)
    if mass > 0.0:
        jid = loaded.getJointId("tilt")
        point = pin.Inertia(mass, np.array([distance, 0.0, 0.0]), np.zeros((3, 3)))
        loaded.inertias[jid] = loaded.inertias[jid] + point
    return loaded
